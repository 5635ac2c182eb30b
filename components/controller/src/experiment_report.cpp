#include "vantage/controller/experiment_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "vantage/common/file_io.hpp"

namespace vantage::controller {

namespace {

// The paper's tables 1 (SIMENV1, three runs each) and 2 (SIMENV2, one run each), transcribed:
// runtime (s), distance traveled (m), # view targets, planning success (%), avg update time (s).
const std::vector<PaperRow> kTable1 = {
    {"random-frontier",
     {{6508, 663.3, 2685, 45, 1.4}, {3997, 426.7, 1670, 51, 1.0}, {5703, 592.3, 2368, 62, 1.0}}},
    {"distance-to-cam",
     {{795, 89.9, 353, 98, 1.4}, {950, 112.0, 422, 95, 1.0}, {998, 108.6, 418, 12, 1.2}}},
    {"info-gain",
     {{19379, 120.5, 487, 90, 25.6}, {50894, 260.5, 1049, 3, 38.8}, {30740, 193.5, 762, 4, 30.0}}},
    {"traversal-cost",
     {{4127, 89.3, 296, 98, 13.7}, {3200, 74.5, 240, 76, 12.6}, {3641, 83.7, 272, 27, 13.2}}},
    {"info-traversal",
     {{7581, 61.3, 224, 4, 33.6}, {11792, 78.6, 288, 5, 40.7}, {8999, 53.2, 181, 2, 48.3}}},
};
const std::vector<PaperRow> kTable2 = {
    {"random-frontier", {{6138, 638.5, 2550, 38, 1.1}}},
    {"distance-to-cam", {{994, 118.4, 432, 38, 1.1}}},
    {"info-gain", {{42523, 246.1, 975, 16, 27.6}}},
    {"traversal-cost", {{2807, 61.3, 209, 64, 13.2}}},
    {"info-traversal", {{31852, 176.9, 684, 1, 46.4}}},
};
// Tables 3 (SIMENV1) and 4 (SIMENV2): the simulated WAM arm, §7.2.
const std::vector<PaperRow> kTable3 = {
    {"distance-to-cam",
     {{1025, 89.5, 270, 17, 3.7}, {1307, 119.4, 340, 20, 3.8}, {1160, 99.8, 304, 32, 3.7}}},
    {"info-gain",
     {{22628, 175.9, 562, 12, 39.4}, {28464, 192.3, 565, 11, 50.3}, {31820, 228.2, 722, 9, 44.0}}},
};
const std::vector<PaperRow> kTable4 = {
    {"distance-to-cam", {{1002, 92.6, 267, 25, 3.6}}},
    {"info-gain", {{16062, 138.3, 435, 12, 36.8}}},
};

// A table row / plot curve: the runs of one SuiteRun::group.
struct Group {
  std::string label;
  std::string valuation;
  std::size_t planned = 0;             // runs of the suite in this group
  std::vector<const RunRecord*> done;  // its completed runs
  const PaperRow* paper = nullptr;
};

// The suite's groups: those of the paper's valuations first, in the paper's order, then the
// others in suite order; plus, for a paper table, a row per paper valuation the suite lacks.
std::vector<Group> make_groups(const Suite& suite, const std::vector<RunRecord>& records,
                               bool with_missing_paper_rows) {
  std::vector<Group> groups;
  for (const SuiteRun& run : suite.runs) {
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& x) { return x.label == run.group; });
    if (g == groups.end()) {
      groups.push_back(Group{run.group, run.valuation, 0, {}, nullptr});
      g = groups.end() - 1;
    }
    ++g->planned;
  }
  for (const RunRecord& r : records) {
    if (r.status != RunRecordStatus::kDone) continue;
    for (Group& g : groups) {
      if (g.label == r.group) g.done.push_back(&r);
    }
  }
  const std::span<const PaperRow> paper = paper_rows(suite.paper_table);
  auto paper_index = [&](const std::string& valuation) {
    std::size_t i = 0;
    while (i < paper.size() && paper[i].valuation != valuation) ++i;
    return i;
  };
  for (Group& g : groups) {
    const std::size_t i = paper_index(g.valuation);
    if (i < paper.size()) g.paper = &paper[i];
  }
  if (with_missing_paper_rows) {
    for (const PaperRow& p : paper) {
      const bool present =
          std::any_of(groups.begin(), groups.end(), [&](const Group& g) { return g.paper == &p; });
      if (!present)
        groups.push_back(Group{std::string(p.valuation), std::string(p.valuation), 0, {}, &p});
    }
  }
  std::stable_sort(groups.begin(), groups.end(), [&](const Group& a, const Group& b) {
    return paper_index(a.valuation) < paper_index(b.valuation);
  });
  return groups;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// "mean (min–max)" of the figure over the runs, or the one value; `digits` after the point, or
// significant digits when `significant`.
template <class F>
std::string stat_cell(const std::vector<const RunRecord*>& runs, F figure, int digits,
                      bool significant = false, const char* unit = "") {
  if (runs.empty()) return "—";
  double sum = 0.0, lo = INFINITY, hi = -INFINITY;
  for (const RunRecord* r : runs) {
    const double v = figure(r->metrics);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::ostringstream os;
  if (significant) {
    os << std::setprecision(digits);
  } else {
    os << std::fixed << std::setprecision(digits);
  }
  os << sum / static_cast<double>(runs.size()) << unit;
  if (runs.size() > 1) os << " (" << lo << "–" << hi << unit << ")";
  return os.str();
}

// The paper's per-run figures, as printed, joined with " / ".
template <class F>
std::string paper_cell(const PaperRow& row, F figure) {
  std::string out;
  for (const PaperRun& run : row.runs) out += (out.empty() ? "" : " / ") + figure(run);
  return out;
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

const char* to_string(RunRecordStatus status) {
  switch (status) {
    case RunRecordStatus::kDone:
      return "done";
    case RunRecordStatus::kFailed:
      return "failed";
    case RunRecordStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

std::span<const PaperRow> paper_rows(PaperTable table) {
  switch (table) {
    case PaperTable::kTable1:
      return kTable1;
    case PaperTable::kTable2:
      return kTable2;
    case PaperTable::kTable3:
      return kTable3;
    case PaperTable::kTable4:
      return kTable4;
    case PaperTable::kNone:
      break;
  }
  return {};
}

std::string experiment_table_md(const Suite& suite, const std::vector<RunRecord>& records,
                                const std::string& provenance) {
  const bool paper = suite.paper_table != PaperTable::kNone;
  const std::vector<Group> groups = make_groups(suite, records, true);
  std::ostringstream os;
  os << "# " << suite.name << ": map completion";
  if (paper)
    os << " (the paper's table " << std::string_view(to_string(suite.paper_table)).substr(5) << ")";
  os << "\n\n" << provenance << "\n\n";
  os << "| Algorithm | | Runtime (s) | Distance traveled (m) | # View targets | Planning success "
        "| Avg update time (s) | Surface coverage |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& g : groups) {
    std::string label = upper(g.valuation) + g.label.substr(g.valuation.size());
    std::string who = "Vantage, ";
    if (g.planned == 0) {
      who += "not in this suite";
    } else if (g.done.size() == g.planned) {
      who += std::to_string(g.planned) + (g.planned == 1 ? " run" : " runs");
    } else {
      who += std::to_string(g.done.size()) + " of " + std::to_string(g.planned) + " runs done";
    }
    os << "| " << label << " | " << who << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return m.runtime_virtual_s; }, 1)
       << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return m.distance_traveled_m; }, 1)
       << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return static_cast<double>(m.view_targets); }, 0)
       << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return 100.0 * m.planning_success_rate; }, 0, false,
              "%")
       << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return m.avg_update_time_s; }, 3, true)
       << " | "
       << stat_cell(
              g.done, [](const Metrics& m) { return m.surface_coverage; }, 3)
       << " |\n";
    if (g.paper == nullptr) continue;
    const PaperRow& p = *g.paper;
    os << "| | paper, " << (p.runs.size() == 1 ? "1 run" : "runs 1 / 2 / 3") << " | "
       << paper_cell(p, [](const PaperRun& r) { return fixed(r.runtime_s, 0); }) << " | "
       << paper_cell(p, [](const PaperRun& r) { return fixed(r.distance_traveled_m, 1); }) << " | "
       << paper_cell(p, [](const PaperRun& r) { return std::to_string(r.view_targets); }) << " | "
       << paper_cell(p,
                     [](const PaperRun& r) { return std::to_string(r.planning_success_pct) + "%"; })
       << " | " << paper_cell(p, [](const PaperRun& r) { return fixed(r.avg_update_time_s, 1); })
       << " | — |\n";
  }
  os << "\nVantage: mean (min–max) over the completed runs of each row. Runtime is the run's "
        "virtual time (stepped executor: T_map per mapping iteration, view-selection updates "
        "last what they measured, or timing.modeled_update_s when timing.mode is modeled); the "
        "paper's is wall-clock time. Planning success is plans succeeded / plans tried. Surface "
        "coverage is the fraction of the observable scene surface observed (the paper reports "
        "none).\n";
  bool header = false;
  auto not_in_table = [&](const std::string& name, const std::string& why) {
    if (!header) os << "\nNot in the table:\n\n";
    header = true;
    os << "- " << name << ": " << why << "\n";
  };
  for (const SuiteRun& run : suite.runs) {
    auto r = std::find_if(records.begin(), records.end(),
                          [&](const RunRecord& x) { return x.name == run.name; });
    if (r == records.end()) {
      not_in_table(run.name, "not started");
    } else if (r->status != RunRecordStatus::kDone) {
      not_in_table(r->name,
                   std::string(to_string(r->status)) + (r->error.empty() ? "" : ": ") + r->error);
    }
  }
  return os.str();
}

std::string runs_csv(const std::vector<RunRecord>& records) {
  std::vector<std::string> objects;
  for (const RunRecord& r : records) {
    for (const auto& [name, coverage] : r.metrics.coverage_by_object) {
      if (std::find(objects.begin(), objects.end(), name) == objects.end()) {
        objects.push_back(name);
      }
    }
  }
  std::ostringstream os;
  os << "run,group,status,error";
  for (const MetricField& f : metric_fields(Metrics{})) os << ',' << f.key;
  for (const std::string& o : objects) os << ",coverage_by_object." << csv_field(o);
  os << '\n';
  for (const RunRecord& r : records) {
    os << csv_field(r.name) << ',' << csv_field(r.group) << ',' << to_string(r.status) << ','
       << csv_field(r.error);
    for (const MetricField& f : metric_fields(r.metrics)) os << ',' << csv_field(f.value);
    for (const std::string& o : objects) {
      os << ',';
      for (const auto& [name, coverage] : r.metrics.coverage_by_object) {
        if (name == o) os << std::setprecision(17) << coverage;
      }
    }
    os << '\n';
  }
  return os.str();
}

namespace {

// One curve per table row with completed runs: the mean of y_of over its runs at x_of = 0 .. the
// largest any of them reached (at most 501 points). x_of must not decrease along a series. A run
// that has ended keeps its final value; before its first row it has its first value.
std::vector<PlotCurve> mean_curves(const Suite& suite, const std::vector<RunRecord>& records,
                                   double (*x_of)(const SeriesRow&),
                                   double (*y_of)(const SeriesRow&)) {
  constexpr std::size_t kMaxSteps = 500;
  std::vector<PlotCurve> curves;
  for (const Group& g : make_groups(suite, records, false)) {
    std::vector<const RunRecord*> runs;
    double x_max = 0.0;
    for (const RunRecord* r : g.done) {
      if (r->series.empty()) continue;
      runs.push_back(r);
      x_max = std::max(x_max, x_of(r->series.back()));
    }
    if (runs.empty()) continue;
    PlotCurve curve;
    curve.label = g.label;
    if (runs.size() > 1) curve.label += " (mean of " + std::to_string(runs.size()) + ")";
    // Integral x (updates) gets one point per unit while that is under kMaxSteps.
    const auto steps =
        static_cast<std::size_t>(std::clamp(std::ceil(x_max), 1.0, static_cast<double>(kMaxSteps)));
    for (std::size_t i = 0; i <= steps; ++i) {
      const double x = x_max * static_cast<double>(i) / static_cast<double>(steps);
      double sum = 0.0;
      for (const RunRecord* r : runs) {
        // The last row at or before x, else the first row.
        auto it =
            std::upper_bound(r->series.begin(), r->series.end(), x,
                             [x_of](double v, const SeriesRow& row) { return v < x_of(row); });
        if (it != r->series.begin()) --it;
        sum += y_of(*it);
      }
      curve.points_xy.emplace_back(x, sum / static_cast<double>(runs.size()));
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

double updates_of(const SeriesRow& row) {
  return static_cast<double>(row.updates);
}
double distance_of(const SeriesRow& row) {
  return row.distance_traveled_m;
}
double free_space_of(const SeriesRow& row) {
  return row.free_space_completeness;
}
double coverage_of(const SeriesRow& row) {
  return row.surface_coverage;
}

}  // namespace

std::vector<PlotCurve> completeness_curves(const Suite& suite,
                                           const std::vector<RunRecord>& records) {
  return mean_curves(suite, records, updates_of, free_space_of);
}

std::vector<PlotCurve> coverage_distance_curves(const Suite& suite,
                                                const std::vector<RunRecord>& records) {
  return mean_curves(suite, records, distance_of, coverage_of);
}

std::string experiment_completeness_svg(const Suite& suite, const std::vector<RunRecord>& records) {
  return fraction_plot_svg(completeness_curves(suite, records),
                           suite.name + ": free-space completeness (mean over seeds)",
                           "view-selection updates");
}

std::string experiment_coverage_distance_svg(const Suite& suite,
                                             const std::vector<RunRecord>& records) {
  return fraction_plot_svg(coverage_distance_curves(suite, records),
                           suite.name + ": surface coverage over distance (mean over seeds)",
                           "distance traveled (m)");
}

std::optional<std::string> objects_frontier_svg(const Suite& suite,
                                                const std::vector<RunRecord>& records) {
  std::vector<PlotCurve> curves;
  double y_max = 1.0;
  for (const RunRecord& r : records) {
    PlotCurve curve;
    curve.label = r.group;
    for (const SeriesRow& row : r.series) {
      if (row.near_changed_frontier < 0) continue;
      curve.points_xy.emplace_back(static_cast<double>(row.iteration),
                                   static_cast<double>(row.near_changed_frontier));
      y_max = std::max(y_max, static_cast<double>(row.near_changed_frontier));
    }
    if (!curve.points_xy.empty()) curves.push_back(std::move(curve));
  }
  if (curves.empty()) return std::nullopt;
  return fraction_plot_svg(curves,
                           suite.name + ": frontier triangles within 3 cm of likely-changed ones",
                           "mapping iteration", y_max);
}

void write_experiment_report(const std::filesystem::path& dir, const Suite& suite,
                             const std::vector<RunRecord>& records, const std::string& provenance) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "runs.csv", runs_csv(records));
  write_file_atomically(dir / "completeness.svg", experiment_completeness_svg(suite, records));
  write_file_atomically(dir / "coverage_distance.svg",
                        experiment_coverage_distance_svg(suite, records));
  // Object modeling runs (paper §7.3): the score over iterations, one curve per run.
  if (const auto svg = objects_frontier_svg(suite, records))
    write_file_atomically(dir / "objects_frontier.svg", *svg);
  write_file_atomically(dir / "table.md", experiment_table_md(suite, records, provenance));
}

}  // namespace vantage::controller
