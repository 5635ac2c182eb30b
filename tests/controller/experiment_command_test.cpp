// `vantage experiment` end to end on the smoke suite (reduced SIMENV1: random-frontier with two
// seeds, distance-to-cam with one).
#include "vantage/controller/experiment_command.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <streambuf>

#include "vantage/common/file_io.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/runtime/stop_signal.hpp"

namespace vantage::controller {
namespace {

const std::filesystem::path kSmoke = "config/experiments/smoke.yaml";

// The smoke suite's first three runs (random-frontier x 2 seeds, distance-to-cam): the CTest test
// experiment_smoke_suite runs all of it through the binary.
std::filesystem::path write_three_run_suite() {
  const std::string config =
      std::filesystem::absolute("config/experiments/smoke_simenv1.yaml").string();
  const auto path = std::filesystem::temp_directory_path() / "vantage_experiment_three_runs.yaml";
  std::ofstream(path) << "name: smoke\npaper_table: table1\nruns:\n  - configs: [" << config
                      << "]\n    valuations: [random-frontier]\n    seeds: [1, 2]\n"
                      << "  - configs: [" << config
                      << "]\n    valuations: [distance-to-cam]\n    seeds: [1]\n";
  return path;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string cell(const std::vector<double>& v) {
  double sum = 0, lo = v[0], hi = v[0];
  for (double x : v) {
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << sum / static_cast<double>(v.size()) << " (" << lo
     << "–" << hi << ")";
  return os.str();
}

TEST(ExperimentCommandTest, SmokeSuiteWritesTableCsvAndPlotMatchingEachRun) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_experiment_command_test";
  std::filesystem::remove_all(dir);
  const std::filesystem::path suite = write_three_run_suite();
  std::ostringstream out, err;
  const int rc = experiment_command({suite, dir, 1}, out, err);
  ASSERT_EQ(rc, 0) << err.str() << out.str();
  EXPECT_EQ(err.str(), "");
  // One progress line per run, then the summary and the report's path.
  const std::vector<std::string> printed = lines_of(out.str());
  ASSERT_EQ(printed.size(), 6u) << out.str();
  EXPECT_EQ(printed[5], "  report: " + (dir / "report.html").string());
  EXPECT_TRUE(std::filesystem::exists(dir / "runs/smoke_simenv1-distance-to-cam-s1/report.html"));
  const std::string report = read_file(dir / "report.html");
  EXPECT_NE(report.find("<a href=\"runs/smoke_simenv1-random-frontier-s2/report.html\">"),
            std::string::npos);
  EXPECT_EQ(printed[1].rfind("[1/3] smoke_simenv1-random-frontier-s1: done (", 0), 0u)
      << printed[1];
  EXPECT_EQ(printed[3].rfind("[3/3] smoke_simenv1-distance-to-cam-s1: done (", 0), 0u)
      << printed[3];

  const std::vector<std::string> csv = lines_of(read_file(dir / "runs.csv"));
  ASSERT_EQ(csv.size(), 4u);  // header + one row per run
  const std::vector<std::string> header = split_csv_line(csv[0]);
  std::map<std::string, std::vector<double>> runtimes, distances;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<std::string> row = split_csv_line(csv[i]);
    ASSERT_EQ(row.size(), header.size()) << csv[i];
    EXPECT_EQ(row[2], "done");
    // Every figure of the run's metrics.json, to the digit.
    const YAML::Node metrics = YAML::LoadFile((dir / "runs" / row[0] / "metrics.json").string());
    std::size_t compared = 0;
    for (std::size_t c = 4; c < header.size(); ++c) {
      const std::string prefix = "coverage_by_object.";
      const YAML::Node value = header[c].starts_with(prefix)
                                   ? metrics["coverage_by_object"][header[c].substr(prefix.size())]
                                   : metrics[header[c]];
      ASSERT_TRUE(value.IsScalar()) << header[c];
      EXPECT_EQ(row[c], value.Scalar()) << row[0] << " " << header[c];
      ++compared;
    }
    EXPECT_EQ(compared, metrics.size() - 1 + metrics["coverage_by_object"].size());
    runtimes[row[1]].push_back(metrics["runtime_virtual_s"].as<double>());
    distances[row[1]].push_back(metrics["distance_traveled_m"].as<double>());
    for (const char* f : {"series.csv", "final_map.ply", "render.png", "completeness.svg"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / "runs" / row[0] / f)) << row[0] << " " << f;
    }
  }

  const std::string table = read_file(dir / "table.md");
  ASSERT_EQ(runtimes["random-frontier"].size(), 2u);
  const std::string rf = "| RANDOM-FRONTIER | Vantage, 2 runs | " +
                         cell(runtimes["random-frontier"]) + " | " +
                         cell(distances["random-frontier"]) + " | ";
  EXPECT_NE(table.find(rf), std::string::npos) << rf << "\n" << table;
  ASSERT_EQ(runtimes["distance-to-cam"].size(), 1u);
  std::ostringstream dc;
  dc << std::fixed << std::setprecision(1) << "| DISTANCE-TO-CAM | Vantage, 1 run | "
     << runtimes["distance-to-cam"][0] << " | " << distances["distance-to-cam"][0] << " | ";
  EXPECT_NE(table.find(dc.str()), std::string::npos) << dc.str() << "\n" << table;
  EXPECT_NE(table.find("Made by `vantage experiment " + suite.string()), std::string::npos);

  const std::string svg = read_file(dir / "completeness.svg");
  EXPECT_NE(svg.find(">random-frontier (mean of 2)<"), std::string::npos);
  EXPECT_NE(svg.find(">distance-to-cam<"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Raises SIGINT when the first progress line is written, as a user pressing Ctrl-C would.
class InterruptAfterFirstRun : public std::stringbuf {
 protected:
  int sync() override {
    if (!raised_ && str().find("[1/") != std::string::npos) {
      raised_ = true;
      std::raise(SIGINT);
    }
    return std::stringbuf::sync();
  }

 private:
  bool raised_ = false;
};

TEST(ExperimentCommandTest, InterruptStopsAfterTheRunningRunAndStillWritesTheReport) {
  const auto dir = std::filesystem::temp_directory_path() / "vantage_experiment_interrupt_test";
  std::filesystem::remove_all(dir);
  InterruptAfterFirstRun buffer;
  std::ostream out(&buffer);
  std::ostringstream err;
  const int rc = experiment_command({kSmoke, dir, 1}, out, err);
  runtime::clear_stop_signal();
  runtime::uninstall_stop_signal_handlers();
  EXPECT_EQ(rc, 128 + SIGINT) << err.str() << buffer.str();
  const std::vector<std::string> csv = lines_of(read_file(dir / "runs.csv"));
  ASSERT_EQ(csv.size(), 2u) << buffer.str();
  EXPECT_EQ(csv[1].rfind("smoke_simenv1-random-frontier-s1,random-frontier,done,", 0), 0u);
  const std::string table = read_file(dir / "table.md");
  EXPECT_NE(table.find("| RANDOM-FRONTIER | Vantage, 1 of 2 runs done |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("- smoke_simenv1-distance-to-cam-s1: not started"), std::string::npos)
      << table;
  EXPECT_TRUE(std::filesystem::exists(dir / "completeness.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir / "runs" / "smoke_simenv1-random-frontier-s2"));
  std::filesystem::remove_all(dir);
}

TEST(ExperimentCommandTest, BadSuiteIsOneLineAndExitCodeTwo) {
  std::ostringstream out, err;
  EXPECT_EQ(experiment_command({"/nonexistent/suite.yaml", {}, 1}, out, err), 2);
  const std::string msg = err.str();
  EXPECT_EQ(msg.rfind("vantage experiment: /nonexistent/suite.yaml: cannot open file", 0), 0u)
      << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1);
  std::ostringstream err2;
  EXPECT_EQ(experiment_command({kSmoke, {}, 0}, out, err2), 2);
  EXPECT_NE(err2.str().find("--jobs"), std::string::npos);
}

}  // namespace
}  // namespace vantage::controller
