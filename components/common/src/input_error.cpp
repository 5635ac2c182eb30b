#include "vantage/common/input_error.hpp"

#include <cstdio>

namespace vantage {

std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
    if (out.size() >= kMaxInputErrorChars) {
      out.resize(kMaxInputErrorChars);
      out += "...";
      break;
    }
  }
  return out;
}

}  // namespace vantage
