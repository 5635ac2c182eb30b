// The results of a run, written atomically into one directory: metrics.json, series.csv,
// view_targets.csv, config.yaml (the run config as loaded), report.html (report.hpp),
// final_map.ply (labeled mesh), map.vmap (the map itself, mapping/map_file.hpp), render.png (the
// map from a fixed viewpoint, frontiers green and unseen space black, like the paper's figs. 8-9)
// and completeness.svg (free-space completeness and surface coverage over iterations, fig. 7).
// Throws std::runtime_error naming the file when something cannot be written.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/controller/plot_svg.hpp"
#include "vantage/controller/report.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {

// One scalar figure of metrics.json: its key and its value as text (numbers in round-trip
// precision; `text` marks strings, which are unquoted here).
struct MetricField {
  const char* key;
  std::string value;
  bool text = false;
};
// Every figure of metrics.json in file order, except coverage_by_object (a mapping).
std::vector<MetricField> metric_fields(const Metrics& m);
std::string metrics_json(const Metrics& m);
std::string series_csv(const std::vector<SeriesRow>& rows);
// view_targets.csv: each view target the run selected, with the camera's view of it.
std::string view_targets_csv(const std::vector<ViewTargetRow>& rows);

// Free-space completeness and surface coverage over mapping iterations (one run).
std::string completeness_svg(const std::vector<SeriesRow>& rows, const std::string& title);
// unobserved.ply: a binary point cloud of the samples (position, outward normal, object index).
std::string unobserved_ply(const std::vector<sim::SurfaceSample>& samples);
// Zeroes the figures that measure the machine rather than the run (wall times, memory), which
// differ between two otherwise bit-identical stepped runs.
void clear_machine_figures(Metrics& m);
// The process's peak resident memory so far (MiB, getrusage's ru_maxrss): over the whole process,
// so in an experiment it is the largest of the runs so far.
double peak_resident_memory_mib();
// The JSON object of one progress row (--jsonl).
std::string row_json(const SeriesRow& row);

// Renders the labeled mesh from a high corner of `bounds`, looking at its centre, with the
// ceiling cut away (triangles in the top 5 % of the bounds are skipped).
void write_map_render(const std::filesystem::path& path, const mapping::LabeledMesh& mesh,
                      const Aabb& bounds, int width_px = 960, int height_px = 720);

// metrics.json is removed first and written last: present, it vouches that every file in `dir`
// is this run's and complete, report.html (built from the others, report.hpp) included. Each
// file is written atomically (file_io.hpp).
void write_results(const std::filesystem::path& dir, const RunOutcome& outcome);

// results/<name>-<UTC date>-<UTC time>/, the default results folder of a command.
std::filesystem::path timestamped_results_dir(const std::string& name);

}  // namespace vantage::controller
