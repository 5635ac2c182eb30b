#include "fuzz_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "vantage/common/file_io.hpp"

namespace vantage::fuzz {

std::string last_verdict;

void violated(const std::string& what) {
  std::cerr << "fuzz contract violated: " << what << std::endl;
  std::abort();
}

void check_error_line(std::string_view message, std::string_view source) {
  if (message.empty()) violated(std::string(source) + ": empty error message");
  if (message.find('\n') != std::string_view::npos)
    violated(std::string(source) + ": multi-line error message: " + std::string(message));
  last_verdict = "rejected: " + std::string(message);
}

std::filesystem::path scratch_file(std::string_view bytes, std::string_view extension) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("vantage_fuzz_" + std::to_string(::getpid()) + std::string(extension));
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() ||
      std::fclose(f) != 0)
    violated("cannot write the scratch file " + path.string());
  return path;
}

std::uint8_t InputSplitter::take_byte() {
  if (size_ == 0) return 0;
  --size_;
  return *data_++;
}

std::vector<std::uint8_t> InputSplitter::take_part() {
  std::size_t n = take_byte();
  n |= static_cast<std::size_t>(take_byte()) << 8;
  n = std::min(n, size_);
  std::vector<std::uint8_t> part(data_, data_ + n);
  data_ += n;
  size_ -= n;
  return part;
}

std::vector<std::uint8_t> InputSplitter::take_rest() {
  std::vector<std::uint8_t> rest(data_, data_ + size_);
  data_ += size_;
  size_ = 0;
  return rest;
}

std::vector<std::uint8_t> join_parts(const std::vector<std::vector<std::uint8_t>>& parts) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& p = parts[i];
    if (i + 1 < parts.size()) {
      out.push_back(static_cast<std::uint8_t>(p.size() & 0xff));
      out.push_back(static_cast<std::uint8_t>(p.size() >> 8));
    }
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace vantage::fuzz
