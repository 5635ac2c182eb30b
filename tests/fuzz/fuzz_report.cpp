// Fuzz target: a results folder as `vantage report DIR` reads it. The input's parts are
// metrics.json, series.csv, view_targets.csv and (the rest) objects.json; an empty part leaves
// that file out. Contract: report.html written, or std::runtime_error with one line naming a
// file of the folder; no yaml-cpp exception escapes. three.js comes from a stand-in folder of
// small files (VANTAGE_THREE_JS_DIR): copying the real one would take most of each input's time.
#include <stdlib.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "fuzz_support.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("vantage_fuzz_report_" + std::to_string(static_cast<long>(::getpid())));
  static const bool three_js = [] {
    const std::filesystem::path three = dir.string() + "_three";
    std::filesystem::create_directories(three / "examples/js/controls");
    write_file_atomically(three / "three.min.js", "var THREE = {};\n");
    write_file_atomically(three / "examples/js/controls/OrbitControls.js", "\n");
    return ::setenv("VANTAGE_THREE_JS_DIR", three.c_str(), 1) == 0;
  }();
  if (!three_js) fuzz::violated("report: cannot set VANTAGE_THREE_JS_DIR");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  fuzz::InputSplitter in(data, size);
  for (const char* name : {"metrics.json", "series.csv", "view_targets.csv", "objects.json"}) {
    const std::vector<std::uint8_t> part =
        std::string_view(name) == "objects.json" ? in.take_rest() : in.take_part();
    if (!part.empty()) write_file_atomically(dir / name, std::string(part.begin(), part.end()));
  }
  try {
    controller::write_run_report(dir);
    if (!std::filesystem::exists(dir / "report.html")) fuzz::violated("report: no report.html");
    fuzz::last_verdict = "accepted";
  } catch (const YAML::Exception& e) {
    fuzz::violated(std::string("report: a yaml-cpp exception escaped: ") + e.what());
  } catch (const std::runtime_error& e) {
    fuzz::check_error_line(e.what(), "report");
    if (std::string_view(e.what()).rfind(dir.string(), 0) != 0)
      fuzz::violated(std::string("report: the error names no file of the folder: ") + e.what());
  } catch (const std::exception& e) {
    fuzz::violated(std::string("report: undocumented exception: ") + e.what());
  }
  return 0;
}
