#include "vantage/controller/report.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <random>
#include <sstream>

#include "report_fixture.hpp"
#include "vantage/common/file_io.hpp"
#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/results.hpp"
#include "webdriver.hpp"

namespace vantage::controller {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / (name + "_" + std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(dir);
  return dir;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// report_command's error for `dir`, checked to be one line.
std::string report_error(const fs::path& dir) {
  std::ostringstream out, err;
  EXPECT_EQ(report_command(dir, out, err), 2);
  const std::string e = err.str();
  EXPECT_EQ(occurrences(e, "\n"), 1u) << e;
  EXPECT_TRUE(out.str().empty());
  return e;
}

TEST(ReportTest, Base64IsRfc4648) {
  EXPECT_EQ(base64_encoded(""), "");
  EXPECT_EQ(base64_encoded("f"), "Zg==");
  EXPECT_EQ(base64_encoded("fo"), "Zm8=");
  EXPECT_EQ(base64_encoded("foo"), "Zm9v");
  EXPECT_EQ(base64_encoded("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encoded("foobar"), "Zm9vYmFy");
  std::mt19937 rng(3);
  for (int n = 0; n < 70; ++n) {
    std::string bytes(static_cast<std::size_t>(n), '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    EXPECT_EQ(testing::base64_decoded(base64_encoded(bytes)), bytes) << n;
  }
}

// Every figure of metrics.json has its row, the viewer gets three.js, OrbitControls, its script
// and the run's PLY files as they are on disk; the object has its toggle; the plots are inline.
TEST(ReportTest, RunReportHoldsEveryFigureThePlotsTheConfigAndTheFiles) {
  const fs::path dir = fresh_dir("vantage_report_objects");
  testing::write_synthetic_object_run(dir);
  write_run_report(dir);
  const std::string html = read_file(dir / "report.html");
  for (const MetricField& f : metric_fields(Metrics{}))
    EXPECT_EQ(occurrences(html, "data-key=\"" + std::string(f.key) + "\""), 1u) << f.key;
  EXPECT_NE(html.find("data-key=\"coverage_by_object.floor\""), std::string::npos);
  // Names are escaped: the page's markup is not broken by a scene's object names.
  EXPECT_NE(html.find("box &quot;b&quot; &lt;1&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<1>"), std::string::npos);
  EXPECT_NE(html.find("id=\"toggle-object-7\""), std::string::npos);
  EXPECT_NE(html.find("<table id=\"objects\">"), std::string::npos);
  EXPECT_NE(html.find("valuation: combined-chdet-camdist"), std::string::npos);
  // Completeness twice, frontier, view targets, planning success, update time, the §7.3 score.
  EXPECT_EQ(occurrences(html, "<svg "), 7u);
  EXPECT_EQ(read_file(dir / "report/three.min.js"), read_file(three_js_dir() / "three.min.js"));
  EXPECT_EQ(read_file(dir / "report/OrbitControls.js"),
            read_file(three_js_dir() / "examples/js/controls/OrbitControls.js"));
  EXPECT_NE(read_file(dir / "report/viewer.js").find("VANTAGE_REPORT_DATA"), std::string::npos);
  const std::string data = read_file(dir / "report/data.js");
  for (const char* f : {"final_map.ply", "unobserved.ply", "objects/object_7.ply"}) {
    const std::string entry = "\"" + std::string(f) + "\": \"" + base64_encoded(read_file(dir / f));
    EXPECT_NE(data.find(entry), std::string::npos) << f;
  }
  EXPECT_NE(data.find("\"path_m\": [0.5,-0.5,1.2,"), std::string::npos);
  EXPECT_NE(data.find("\"views\": [[0.5,-0.5,1.2,1,0,0,0,0,0,0.40000000000000002]]"),
            std::string::npos);
  // Rebuilding gives the same bytes.
  write_run_report(dir);
  EXPECT_EQ(read_file(dir / "report.html"), html);
  EXPECT_EQ(read_file(dir / "report/data.js"), data);
}

// A reduced closed loop's results hold its report, the config it ran with and its view targets.
TEST(ReportTest, WriteResultsEndsWithTheReport) {
  const fs::path dir = fresh_dir("vantage_report_run");
  const RunConfig config =
      load_run_config("tests/controller/data/reduced_simenv1.yaml", {"limits.max_iterations=40"});
  const RunOutcome outcome = run_closed_loop(config);
  write_results(dir, outcome);
  ASSERT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "report/data.js"));
  const std::string yaml = read_file(dir / "config.yaml");
  EXPECT_EQ(yaml.rfind("# tests/controller/data/reduced_simenv1.yaml --set "
                       "limits.max_iterations=40\n",
                       0),
            0u)
      << yaml;
  EXPECT_EQ(YAML::Load(yaml)["limits"]["max_iterations"].as<int>(), 40);
  ASSERT_FALSE(outcome.view_target_rows.empty());
  const std::string csv = read_file(dir / "view_targets.csv");
  EXPECT_EQ(occurrences(csv, "\n"), outcome.view_target_rows.size() + 1);
  std::uint64_t last = 0;
  for (const ViewTargetRow& r : outcome.view_target_rows) {
    EXPECT_GT(r.view_targets, last);
    last = r.view_targets;
    // The camera looks toward its target (the optical axis is the pose's z).
    const Vec3 to_target = (r.target_W - r.T_W_C.translation()).normalized();
    EXPECT_GT(to_target.dot(r.T_W_C.linear().col(2)), 0.5);
  }
  EXPECT_LE(last, outcome.metrics.view_targets);

  // Without three.js the report fails, after metrics.json: the run's results are kept.
  const fs::path no_three = fresh_dir("vantage_report_run_no_three");
  ::setenv("VANTAGE_THREE_JS_DIR", "/nonexistent/three", 1);
  try {
    write_results(no_three, outcome);
    ADD_FAILURE() << "no error without three.js";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("report.html: /nonexistent/three/three.min.js", 0), 0u)
        << e.what();
  }
  ::unsetenv("VANTAGE_THREE_JS_DIR");
  EXPECT_EQ(read_file(no_three / "metrics.json"), read_file(dir / "metrics.json"));
  EXPECT_FALSE(fs::exists(no_three / "report.html"));
}

TEST(ReportTest, BadFilesAreOneLineErrorsNamingThem) {
  const fs::path dir = fresh_dir("vantage_report_bad");
  fs::create_directories(dir);
  EXPECT_NE(report_error(dir).find(dir.string() + ": expected a results folder"),
            std::string::npos);

  testing::write_synthetic_object_run(dir);
  const std::string metrics = read_file(dir / "metrics.json");
  write_file_atomically(dir / "metrics.json", metrics.substr(0, metrics.size() / 2));
  EXPECT_NE(report_error(dir).find((dir / "metrics.json").string() + ": line "), std::string::npos);
  write_file_atomically(dir / "metrics.json", metrics);

  const std::string series = read_file(dir / "series.csv");
  write_file_atomically(dir / "series.csv", series + "1,2,3\n");
  EXPECT_NE(report_error(dir).find((dir / "series.csv").string() +
                                   ": line 5: expected 21 fields, found 3"),
            std::string::npos);
  std::string bad = series;
  bad.replace(bad.find("\n1,") + 1, 1, "x");
  write_file_atomically(dir / "series.csv", bad);
  EXPECT_NE(report_error(dir).find((dir / "series.csv").string() +
                                   ": line 2: iteration: expected a number, got 'x'"),
            std::string::npos);
  write_file_atomically(dir / "series.csv", series);

  write_file_atomically(dir / "objects.json", "{\"objects\": 3}");
  EXPECT_NE(
      report_error(dir).find((dir / "objects.json").string() + ": expected an array \"objects\""),
      std::string::npos);
  fs::remove(dir / "objects.json");

  ::setenv("VANTAGE_THREE_JS_DIR", "/nonexistent/three", 1);
  const std::string missing = report_error(dir);
  ::unsetenv("VANTAGE_THREE_JS_DIR");
  EXPECT_NE(missing.find("/nonexistent/three/three.min.js: not found"), std::string::npos);
  EXPECT_NE(missing.find("libjs-three"), std::string::npos);

  std::ostringstream out, err;
  EXPECT_EQ(report_command(dir, out, err), 0) << err.str();
  EXPECT_EQ(out.str(), (dir / "report.html").string() + "\n");
}

// An experiment's report: table.md's tables, and a row per run that links the run's report
// where the run wrote one.
TEST(ReportTest, ExperimentReportLinksEachRunsReport) {
  const fs::path dir = fresh_dir("vantage_report_experiment");
  testing::write_synthetic_object_run(dir / "runs" / "objects-s1");
  fs::create_directories(dir / "runs" / "failed-s1");
  write_file_atomically(dir / "runs.csv",
                        "run,group,status,error,surface_coverage,terminated_because\n"
                        "objects-s1,objects,done,,0.8123456789,objects complete\n"
                        "failed-s1,objects,failed,\"bad, worse\",0,\n");
  write_file_atomically(dir / "table.md",
                        "# suite: map completion\n\nthe command\n##\n| Algorithm | Coverage |\n"
                        "|---|---:|\n| DISTANCE-TO-CAM | 0.99 |\n");
  std::ostringstream out, err;
  ASSERT_EQ(report_command(dir, out, err), 0) << err.str();
  EXPECT_TRUE(fs::exists(dir / "runs/objects-s1/report.html"));
  const std::string html = read_file(dir / "report.html");
  EXPECT_NE(html.find("<a href=\"runs/objects-s1/report.html\">objects-s1</a>"), std::string::npos);
  EXPECT_NE(html.find("<tr data-run=\"failed-s1\"><td>failed-s1</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>0.812346</td>"), std::string::npos);
  EXPECT_NE(html.find("<h2>suite: map completion</h2>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>DISTANCE-TO-CAM</td><td>0.99</td></tr>"), std::string::npos);
  EXPECT_EQ(html.find("---"), std::string::npos);

  EXPECT_EQ(html.find("Paired runs"), std::string::npos);  // one valuation: no pairs

  // Two valuations: the runs that differ only in theirs, the second's figures over the first's.
  write_file_atomically(
      dir / "runs.csv",
      "run,group,status,valuation,distance_traveled_m,runtime_virtual_s,view_targets\n"
      "c-distance-to-cam-s1,d,done,distance-to-cam,100,1000,50\n"
      "c-global-tour-s1,g,done,global-tour,80,900,40\n"
      "c-distance-to-cam-s2,d,done,distance-to-cam,100,1000,50\n"
      "c-global-tour-s2,g,done,global-tour,120,1100,60\n"
      "c-distance-to-cam-s3,d,done,distance-to-cam,100,1000,50\n"
      "c-global-tour-s3,g,done,global-tour,90,800,45\n"
      "c-distance-to-cam-s4,d,done,distance-to-cam,100,1000,50\n"
      "c-global-tour-s4,g,failed,global-tour,1,1,1\n");
  ASSERT_EQ(report_command(dir, out, err), 0) << err.str();
  const std::string paired = read_file(dir / "report.html");
  EXPECT_NE(paired.find("<h2>Paired runs: global-tour over distance-to-cam</h2>"),
            std::string::npos);
  EXPECT_NE(paired.find("<tr><td>c-s1</td><td>100</td><td>80</td><td>0.8</td>"), std::string::npos);
  EXPECT_EQ(paired.find("<td>c-s4</td>"), std::string::npos);  // its global-tour run failed
  EXPECT_NE(paired.find("<tr><td>median of 3</td><td></td><td></td><td>0.9</td><td></td><td>"
                        "</td><td>0.9</td>"),
            std::string::npos);

  write_file_atomically(dir / "runs.csv", "run,group\n\"unterminated,x\n");
  EXPECT_NE(
      report_error(dir).find((dir / "runs.csv").string() + ": line 2: unterminated quoted field"),
      std::string::npos);
}

}  // namespace
}  // namespace vantage::controller
