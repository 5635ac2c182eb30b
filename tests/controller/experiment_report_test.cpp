#include "vantage/controller/experiment_report.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "vantage/controller/results.hpp"

namespace vantage::controller {
namespace {

SuiteRun suite_run(const std::string& valuation, std::uint64_t seed) {
  SuiteRun r;
  r.valuation = valuation;
  r.group = valuation;
  r.seed = seed;
  r.name = "c-" + valuation + "-s" + std::to_string(seed);
  return r;
}

// A done run whose figures are `scale` times simple values; its series reaches `final`
// free-space completeness after `updates` updates.
RunRecord record(const SuiteRun& run, double scale, std::uint64_t updates, double final) {
  RunRecord r;
  r.name = run.name;
  r.group = run.group;
  r.metrics.valuation = run.valuation;
  r.metrics.seed = run.seed;
  r.metrics.runtime_virtual_s = 100.0 * scale;
  r.metrics.distance_traveled_m = 10.0 * scale;
  r.metrics.view_targets = static_cast<std::uint64_t>(50 * scale);
  r.metrics.planning_success_rate = 0.5 * scale;
  r.metrics.avg_update_time_s = 0.01 * scale;
  r.metrics.surface_coverage = 0.9;
  r.metrics.terminated_because = "no frontier left, finally";
  r.metrics.coverage_by_object = {{"table", 0.5 * scale}};
  for (std::uint64_t u = 1; u <= updates; ++u) {
    SeriesRow row;
    row.updates = u;
    row.free_space_completeness = final * static_cast<double>(u) / static_cast<double>(updates);
    row.surface_coverage = row.free_space_completeness;
    row.distance_traveled_m = 0.5 * static_cast<double>(u);
    r.series.push_back(row);
  }
  return r;
}

Suite two_valuations(PaperTable table) {
  Suite s;
  s.name = "t";
  s.paper_table = table;
  s.runs = {suite_run("random-frontier", 1), suite_run("distance-to-cam", 1),
            suite_run("distance-to-cam", 2)};
  return s;
}

TEST(ExperimentReportTest, PaperTablesAreTranscribed) {
  const auto t1 = paper_rows(PaperTable::kTable1);
  const auto t2 = paper_rows(PaperTable::kTable2);
  ASSERT_EQ(t1.size(), 5u);
  ASSERT_EQ(t2.size(), 5u);
  EXPECT_TRUE(paper_rows(PaperTable::kNone).empty());
  for (const PaperRow& row : t1) EXPECT_EQ(row.runs.size(), 3u) << row.valuation;
  for (const PaperRow& row : t2) EXPECT_EQ(row.runs.size(), 1u) << row.valuation;
  EXPECT_EQ(t1[1].valuation, "distance-to-cam");
  EXPECT_EQ(t1[1].runs[2].planning_success_pct, 12);
  EXPECT_EQ(t1[2].runs[1].runtime_s, 50894);
  EXPECT_EQ(t2[4].valuation, "info-traversal");
  EXPECT_EQ(t2[4].runs[0].avg_update_time_s, 46.4);
}

TEST(ExperimentReportTest, TableHasMeanAndRangeBesideThePapersRuns) {
  const Suite s = two_valuations(PaperTable::kTable1);
  const std::vector<RunRecord> records = {record(s.runs[0], 1.0, 10, 0.9),
                                          record(s.runs[1], 1.0, 10, 0.9),
                                          record(s.runs[2], 2.0, 20, 0.95)};
  const std::string md = experiment_table_md(s, records, "made by a test");
  EXPECT_NE(md.find("made by a test"), std::string::npos);
  // Paper order: RANDOM-FRONTIER first, then DISTANCE-TO-CAM with mean (min–max) of two seeds.
  const auto rf = md.find(
      "| RANDOM-FRONTIER | Vantage, 1 run | 100.0 | 10.0 | 50 | 50% | "
      "0.01 | 0.900 |");
  const auto dc = md.find(
      "| DISTANCE-TO-CAM | Vantage, 2 runs | 150.0 (100.0–200.0) | "
      "15.0 (10.0–20.0) | 75 (50–100) | 75% (50–100%) | 0.015 (0.01–0.02) "
      "| 0.900 (0.900–0.900) |");
  EXPECT_NE(rf, std::string::npos) << md;
  EXPECT_NE(dc, std::string::npos) << md;
  EXPECT_LT(rf, dc);
  EXPECT_NE(md.find("| | paper, runs 1 / 2 / 3 | 795 / 950 / 998 | 89.9 / 112.0 / 108.6 | "
                    "353 / 422 / 418 | 98% / 95% / 12% | 1.4 / 1.0 / 1.2 | — |"),
            std::string::npos)
      << md;
  // The paper's other valuations are listed, marked as not run.
  EXPECT_NE(md.find("| INFO-GAIN | Vantage, not in this suite | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("| | paper, runs 1 / 2 / 3 | 7581 / 11792 / 8999 |"), std::string::npos);
}

TEST(ExperimentReportTest, TableTwoAndNoPaper) {
  const Suite s2 = two_valuations(PaperTable::kTable2);
  const std::vector<RunRecord> records = {record(s2.runs[1], 1.0, 10, 0.9)};
  const std::string md2 = experiment_table_md(s2, records, "");
  EXPECT_NE(md2.find("| | paper, 1 run | 994 | 118.4 | 432 | 38% | 1.1 | — |"), std::string::npos)
      << md2;
  const std::string none = experiment_table_md(two_valuations(PaperTable::kNone), records, "");
  EXPECT_EQ(none.find("paper,"), std::string::npos) << none;
  EXPECT_EQ(none.find("INFO-GAIN"), std::string::npos) << none;
}

// Tables 3 and 4 (the arm): two valuations each, the paper's runs beside ours; a suite's
// random-frontier runs come after the paper's rows.
TEST(ExperimentReportTest, TablesThreeAndFourAreTheArmsRows) {
  const auto t3 = paper_rows(PaperTable::kTable3);
  const auto t4 = paper_rows(PaperTable::kTable4);
  ASSERT_EQ(t3.size(), 2u);
  ASSERT_EQ(t4.size(), 2u);
  EXPECT_EQ(t3[0].valuation, "distance-to-cam");
  EXPECT_EQ(t3[1].runs[2].runtime_s, 31820);
  EXPECT_EQ(t4[1].runs[0].avg_update_time_s, 36.8);
  const Suite s3 = two_valuations(PaperTable::kTable3);
  const std::vector<RunRecord> records = {record(s3.runs[1], 1.0, 10, 0.9)};
  const std::string md3 = experiment_table_md(s3, records, "");
  EXPECT_NE(md3.find("(the paper's table 3)"), std::string::npos) << md3;
  EXPECT_NE(md3.find("| | paper, runs 1 / 2 / 3 | 1025 / 1307 / 1160 | 89.5 / 119.4 / 99.8 | "
                     "270 / 340 / 304 | 17% / 20% / 32% | 3.7 / 3.8 / 3.7 | — |"),
            std::string::npos)
      << md3;
  const std::string md4 = experiment_table_md(two_valuations(PaperTable::kTable4), records, "");
  EXPECT_NE(md4.find("(the paper's table 4)"), std::string::npos) << md4;
  EXPECT_NE(md4.find("| | paper, 1 run | 1002 | 92.6 | 267 | 25% | 3.6 | — |"), std::string::npos)
      << md4;
}

TEST(ExperimentReportTest, RunsThatDidNotFinishStayOutOfTheMeans) {
  const Suite s = two_valuations(PaperTable::kNone);
  std::vector<RunRecord> records = {record(s.runs[1], 1.0, 10, 0.9),
                                    record(s.runs[2], 3.0, 10, 0.9)};
  records[1].status = RunRecordStatus::kFailed;
  records[1].error = "component 'mapping' failed in step(): boom";
  const std::string md = experiment_table_md(s, records, "");
  EXPECT_NE(md.find("| DISTANCE-TO-CAM | Vantage, 1 of 2 runs done | 100.0 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| RANDOM-FRONTIER | Vantage, 0 of 1 runs done | — |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("- c-distance-to-cam-s2: failed: component 'mapping' failed in step(): boom"),
            std::string::npos)
      << md;
}

TEST(ExperimentReportTest, CsvHasEveryMetricOfEveryRun) {
  const Suite s = two_valuations(PaperTable::kNone);
  std::vector<RunRecord> records = {record(s.runs[0], 1.0, 10, 0.9),
                                    record(s.runs[1], 2.0, 10, 0.9)};
  records[1].status = RunRecordStatus::kInterrupted;
  const std::string csv = runs_csv(records);
  std::istringstream in(csv);
  std::string header, row0, row1, extra;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  EXPECT_FALSE(std::getline(in, extra));
  std::string expected_header = "run,group,status,error";
  for (const MetricField& f : metric_fields(Metrics{})) expected_header += std::string(",") + f.key;
  EXPECT_EQ(header, expected_header + ",coverage_by_object.table");
  std::string expected = "c-distance-to-cam-s1,distance-to-cam,interrupted,";
  for (const MetricField& f : metric_fields(records[1].metrics)) {
    expected += "," + (f.value.find(',') == std::string::npos ? f.value : '"' + f.value + '"');
  }
  EXPECT_EQ(row1, expected + ",1");
  EXPECT_NE(row0.find(",\"no frontier left, finally\","), std::string::npos) << row0;
}

// random-frontier's one run (10 updates) and distance-to-cam's two (10 and 20 updates, ending at
// 0.8 and 1.0).
std::vector<RunRecord> one_and_two_runs(const Suite& s) {
  return {record(s.runs[0], 1.0, 10, 0.9), record(s.runs[1], 1.0, 10, 0.8),
          record(s.runs[2], 1.0, 20, 1.0)};
}

TEST(ExperimentReportTest, CompletenessCurveIsTheMeanOverSeedsHeldAfterARunEnds) {
  const Suite s = two_valuations(PaperTable::kNone);
  const std::vector<RunRecord> records = one_and_two_runs(s);
  const std::vector<PlotCurve> curves = completeness_curves(s, records);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].label, "random-frontier");
  EXPECT_EQ(curves[1].label, "distance-to-cam (mean of 2)");
  const auto& dc = curves[1].points_xy;
  ASSERT_EQ(dc.size(), 21u);  // x = 0 .. 20 updates
  EXPECT_DOUBLE_EQ(dc[10].first, 10.0);
  EXPECT_DOUBLE_EQ(dc[10].second, (0.8 + 0.5) / 2);   // both runs at update 10
  EXPECT_DOUBLE_EQ(dc[20].second, (0.8 + 1.0) / 2);   // the first run holds its last value
  EXPECT_DOUBLE_EQ(dc[0].second, (0.08 + 0.05) / 2);  // before the first row: the first value
  const std::string svg = experiment_completeness_svg(s, records);
  EXPECT_NE(svg.find("distance-to-cam (mean of 2)"), std::string::npos);
  std::size_t polylines = 0;
  for (auto p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1)) {
    ++polylines;
  }
  EXPECT_EQ(polylines, 2u);
}

TEST(ExperimentReportTest, CoverageOverDistanceIsTheMeanOverSeedsAtEqualDistances) {
  const Suite s = two_valuations(PaperTable::kNone);
  const std::vector<RunRecord> records = one_and_two_runs(s);
  const std::vector<PlotCurve> curves = coverage_distance_curves(s, records);
  ASSERT_EQ(curves.size(), 2u);
  const auto& dc = curves[1].points_xy;
  ASSERT_EQ(dc.size(), 11u);  // 0 .. 10 m, the longest run's distance (0.5 m per update)
  EXPECT_DOUBLE_EQ(dc[5].first, 5.0);
  EXPECT_DOUBLE_EQ(dc[5].second, (0.8 + 0.5) / 2);   // both runs at 5 m
  EXPECT_DOUBLE_EQ(dc[10].second, (0.8 + 1.0) / 2);  // the shorter run holds its last value
  EXPECT_DOUBLE_EQ(dc[0].second, (0.08 + 0.05) / 2);
  EXPECT_NE(experiment_coverage_distance_svg(s, records).find("distance traveled (m)"),
            std::string::npos);
}

}  // namespace
}  // namespace vantage::controller
