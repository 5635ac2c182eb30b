#include "vantage/common/file_io.hpp"

#include <png.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vantage {

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp =
      path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
    }
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() &&
              std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    int err = errno;
    if (std::fclose(f) != 0 && ok) {  // a deferred write error (NFS, quota) shows up here
      ok = false;
      err = errno;
    }
    if (!ok) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(err));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path.string() + ": cannot rename into place: " + ec.message());
  }
}

void prepare_output_dir(const std::filesystem::path& dir) {
  const auto fail = [&dir](const std::string& reason) {
    return std::runtime_error(dir.string() + ": cannot write results: " + reason);
  };
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw fail(ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw fail("not a directory");
  // Temporaries of dead writers: their targets were never renamed into place, so they are junk.
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::size_t at = name.rfind(".tmp-");
    if (at == std::string::npos || !entry.is_regular_file()) continue;
    const std::string pid = name.substr(at + 5);
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const long owner = std::stol(pid);
    if (owner == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(owner), 0) == 0 || errno == EPERM) continue;  // still alive
    std::filesystem::remove(entry.path(), ec);
  }
  // A probe file, since permissions alone do not tell (read-only mounts, /proc, quotas).
  const std::filesystem::path probe = dir / ".write-probe";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) throw fail(std::strerror(errno));
  const bool written = std::fputs("vantage\n", f) >= 0 && std::fflush(f) == 0;
  int err = written ? 0 : errno;
  if (std::fclose(f) != 0 && written) err = errno;
  std::filesystem::remove(probe, ec);
  if (err != 0) throw fail(std::strerror(err));
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read: " + std::strerror(errno));
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

namespace {

void png_append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void png_no_flush(png_structp) {}

// Encodes rows with libpng into memory; bit_depth 8 (RGB) or 16 (gray).
std::string encode_png(int width, int height, int color_type, int bit_depth,
                       const std::vector<png_bytep>& rows, const std::string& name) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(name + ": cannot create PNG encoder");
  }
  std::string bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(name + ": PNG encoding failed");
  }
  png_set_write_fn(png, &bytes, png_append, png_no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // our uint16 are little-endian; PNG is big-endian
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

void check_size(const std::filesystem::path& path, int width, int height, std::size_t n) {
  if (width <= 0 || height <= 0 || n != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument(path.string() + ": image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " does not match " + std::to_string(n) +
                                " pixels");
  }
}

}  // namespace

void write_png_rgb8(const std::filesystem::path& path, int width, int height,
                    const std::vector<Rgb8>& pixels) {
  check_size(path, width, height, pixels.size());
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v) {
    rows[v] = const_cast<png_bytep>(pixels[static_cast<std::size_t>(v) * width].data());
  }
  write_file_atomically(path, encode_png(width, height, PNG_COLOR_TYPE_RGB, 8, rows, path));
}

void write_png_gray16(const std::filesystem::path& path, int width, int height,
                      const std::vector<std::uint16_t>& pixels) {
  check_size(path, width, height, pixels.size());
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v) {
    rows[v] = reinterpret_cast<png_bytep>(
        const_cast<std::uint16_t*>(&pixels[static_cast<std::size_t>(v) * width]));
  }
  write_file_atomically(path, encode_png(width, height, PNG_COLOR_TYPE_GRAY, 16, rows, path));
}

std::vector<Rgb8> read_png_rgb8(const std::filesystem::path& path, int& width, int& height) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    throw std::runtime_error(path.string() + ": cannot read PNG: " + image.message);
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<Rgb8> pixels(static_cast<std::size_t>(image.width) * image.height);
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) {
    png_image_free(&image);
    throw std::runtime_error(path.string() + ": cannot decode PNG: " + image.message);
  }
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return pixels;
}

Rgb8 turbo_colormap(double t) {
  // Polynomial approximation of Google's Turbo (Mikhailov 2019), max error < 1 %.
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double r =
      0.13572138 +
      t * (4.61539260 +
           t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g =
      0.09140261 +
      t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b =
      0.10667330 +
      t * (12.64194608 +
           t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto to8 = [](double c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
  };
  return {to8(r), to8(g), to8(b)};
}

}  // namespace vantage
