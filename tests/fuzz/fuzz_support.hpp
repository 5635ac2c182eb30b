// What every fuzz target shares: the contract check and input splitting.
//
// The contract (docs/fuzzing.md): an input is either accepted (a valid object) or rejected with
// the documented exception (or error string) carrying one non-empty line. Any other exception,
// an empty or multi-line message, a crash, a hang or a leak is a finding: contract violations
// abort() with the input's verdict on stderr, so libFuzzer saves the input as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vantage::fuzz {

// The verdict on the last input: "accepted", "rejected: <message>" or "" (Cyclone dropped the
// payload before any of our code saw it). The replay driver prints it beside each input.
extern std::string last_verdict;

// Aborts with "fuzz contract violated: <what>".
[[noreturn]] void violated(const std::string& what);
// A rejection message must be one non-empty line (recorded as the verdict).
void check_error_line(std::string_view message, std::string_view source);

// Runs f() and checks it either returns or throws Error with a one-line message; any other
// exception violates the contract.
template <class Error, class F>
void expect_value_or(F&& f, std::string_view source) {
  try {
    f();
    last_verdict = "accepted";
  } catch (const Error& e) {
    check_error_line(e.what(), source);
  } catch (const std::exception& e) {
    violated(std::string(source) + ": undocumented exception: " + e.what());
  } catch (...) {
    violated(std::string(source) + ": a non-std exception");
  }
}

// Writes `bytes` to this process's scratch file with `extension` (".obj", ...) and returns its
// path: for loaders that read files by name.
std::filesystem::path scratch_file(std::string_view bytes, std::string_view extension);

// Splits one fuzz input into parts: each part but the last is a 2-byte little-endian length and
// that many bytes (fewer when the input ends); the last part is the rest.
class InputSplitter {
 public:
  InputSplitter(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t take_byte();
  std::vector<std::uint8_t> take_part();
  std::vector<std::uint8_t> take_rest();

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};
// The inverse, for seed inputs: parts joined as InputSplitter reads them back.
std::vector<std::uint8_t> join_parts(const std::vector<std::vector<std::uint8_t>>& parts);

}  // namespace vantage::fuzz

// libFuzzer's entry point, defined by each fuzz_<name>.cpp.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
