// Standalone subscriber for testing without the vantage binary:
//   vantage_telemetry [--topic T]... [--format text|jsonl] [--count N] [--timeout S] [--domain D]
//                     [--cpu C]
// Same behaviour and exit codes as `vantage telemetry` (see telemetry_command.hpp).
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

#include "vantage/telemetry/telemetry_command.hpp"

namespace {

int usage(std::string_view problem) {
  std::cerr << "vantage_telemetry: " << problem
            << "\nusage: vantage_telemetry [--topic T]... [--format text|jsonl] [--count N] "
               "[--timeout S] [--domain D] [--cpu C]\n";
  return vantage::telemetry::kTelemetryExitUsage;
}

bool parse_number(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

}  // namespace

int main(int argc, char** argv) {
  vantage::telemetry::TelemetryCommandOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage("subscribe to Vantage telemetry and print one line per sample");
      return 0;
    }
    if (i + 1 >= argc) return usage("missing value after " + std::string(arg));
    const std::string value = argv[++i];
    double number = 0.0;
    if (arg == "--topic") {
      options.topics.push_back(value);
    } else if (arg == "--format") {
      options.format = value;
    } else if (arg == "--count") {
      if (!parse_number(value, number) || number < 0 ||
          number != static_cast<double>(static_cast<std::uint64_t>(number))) {
        return usage("--count: expected an integer >= 0, got '" + value + "'");
      }
      options.count = static_cast<std::uint64_t>(number);
    } else if (arg == "--timeout") {
      if (!parse_number(value, number))
        return usage("--timeout: expected seconds, got '" + value + "'");
      options.timeout_s = number;
    } else if (arg == "--domain") {
      if (!parse_number(value, number) || number != static_cast<double>(static_cast<int>(number))) {
        return usage("--domain: expected an integer, got '" + value + "'");
      }
      options.domain_id = static_cast<int>(number);
    } else if (arg == "--cpu") {
      if (!parse_number(value, number) || number != static_cast<double>(static_cast<int>(number))) {
        return usage("--cpu: expected an integer, got '" + value + "'");
      }
      options.cpu = static_cast<int>(number);
    } else {
      return usage("unknown option '" + std::string(arg) + "'");
    }
  }
  return vantage::telemetry::telemetry_command(options, std::cout, std::cerr);
}
