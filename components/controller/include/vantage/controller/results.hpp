// The results of a run, written atomically into one directory: metrics.json, series.csv,
// final_map.ply (labeled mesh), render.png (the map from a fixed viewpoint, frontiers green and
// unseen space black, like the paper's figs. 8-9) and completeness.svg (free-space completeness
// and surface coverage over iterations, like fig. 7).
// Throws std::runtime_error naming the file when something cannot be written.
#pragma once

#include <filesystem>
#include <string>

#include "vantage/controller/closed_loop.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller {

std::string metrics_json(const Metrics& m);
std::string series_csv(const std::vector<SeriesRow>& rows);
std::string completeness_svg(const std::vector<SeriesRow>& rows, const std::string& title);
// The JSON object of one progress row (--jsonl).
std::string row_json(const SeriesRow& row);

// Renders the labeled mesh from a high corner of `bounds`, looking at its centre, with the
// ceiling cut away (triangles in the top 5 % of the bounds are skipped).
void write_map_render(const std::filesystem::path& path, const mapping::LabeledMesh& mesh,
                      const Aabb& bounds, int width_px = 960, int height_px = 720);

void write_results(const std::filesystem::path& dir, const RunOutcome& outcome);

}  // namespace vantage::controller
