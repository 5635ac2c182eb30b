// Output files are written atomically: the bytes go to "<path>.tmp-<pid>" in the same directory,
// then rename() replaces the target, so a crash or Ctrl-C never leaves a half-written result.
// Errors throw std::runtime_error naming the path. Thread safety: distinct paths may be written
// from distinct threads.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vantage {

using Rgb8 = std::array<std::uint8_t, 3>;

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);
// Makes `dir` ready to take results before any work is done: creates it, removes temporaries
// left by a writer that was killed (".tmp-<pid>" of a process no longer alive) and writes and
// removes a probe file. Throws std::runtime_error "<dir>: cannot write results: <reason>".
void prepare_output_dir(const std::filesystem::path& dir);
// Reads a whole file; throws std::runtime_error "<path>: cannot read: <reason>".
std::string read_file(const std::filesystem::path& path);

// 8-bit RGB PNG, row-major pixels (width * height entries).
void write_png_rgb8(const std::filesystem::path& path, int width, int height,
                    const std::vector<Rgb8>& pixels);
// 16-bit grayscale PNG (e.g. depth in millimetres, the usual RGB-D convention).
void write_png_gray16(const std::filesystem::path& path, int width, int height,
                      const std::vector<std::uint16_t>& pixels);
// Reads a PNG back as RGB8 (for tests and tools); throws naming the path on failure.
std::vector<Rgb8> read_png_rgb8(const std::filesystem::path& path, int& width, int& height);

// Google's Turbo colormap, t in [0, 1] (clamped).
Rgb8 turbo_colormap(double t);

}  // namespace vantage
