// The base of every "bad input" exception (ConfigError, MeshError, MapFileError,
// RobotDescriptionError): its message is one line, whatever the input held. Control characters
// are escaped ("\n", "\x01") and a message longer than kMaxInputErrorChars is cut ("..."), so a
// hostile file cannot break log lines or flood them.
// Thread safety: immutable once built.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vantage {

inline constexpr std::size_t kMaxInputErrorChars = 400;

// `text` as one line: control characters escaped, cut to kMaxInputErrorChars.
std::string one_line(std::string_view text);

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(one_line(what)) {}
  explicit InputError(const char* what) : InputError(std::string(what)) {}
};

}  // namespace vantage
