// A small object run's results folder for the report's tests, written by the results writers
// without a run: a 2 m floor and a wall (surface), a frontier patch on the wall, unobserved
// points, one object model (id 7, a 0.4 m box on the floor) in objects/, metrics, series, view
// targets and a config.
#pragma once

#include <filesystem>

#include "vantage/common/file_io.hpp"
#include "vantage/controller/results.hpp"
#include "vantage/mapping/mesh.hpp"

namespace vantage::testing {

inline void add_quad(mapping::LabeledMesh& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                     const Eigen::Vector3f& c, const Eigen::Vector3f& d, const Rgb8& color,
                     mapping::TriangleLabel label = mapping::TriangleLabel::kSurface) {
  const auto first = static_cast<std::uint32_t>(mesh.vertices_m.size());
  for (const Eigen::Vector3f& v : {a, b, c, d}) {
    mesh.vertices_m.push_back(v);
    mesh.vertex_colors.push_back(label == mapping::TriangleLabel::kFrontier ? Rgb8{0, 255, 0}
                                                                            : color);
  }
  for (const std::array<std::uint32_t, 3>& t :
       {std::array<std::uint32_t, 3>{first, first + 1, first + 2},
        std::array<std::uint32_t, 3>{first, first + 2, first + 3}}) {
    mesh.triangles.push_back(t);
    const Eigen::Vector3f p0 = mesh.vertices_m[t[0]], p1 = mesh.vertices_m[t[1]],
                          p2 = mesh.vertices_m[t[2]];
    const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
    mesh.info.push_back({(p0 + p1 + p2) / 3.0f, n.normalized(), 0.5f * n.norm(), label});
  }
}

inline void append_mesh(mapping::LabeledMesh& to, const mapping::LabeledMesh& from) {
  const auto offset = static_cast<std::uint32_t>(to.vertices_m.size());
  to.vertices_m.insert(to.vertices_m.end(), from.vertices_m.begin(), from.vertices_m.end());
  to.vertex_colors.insert(to.vertex_colors.end(), from.vertex_colors.begin(),
                          from.vertex_colors.end());
  for (auto t : from.triangles)
    to.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  to.info.insert(to.info.end(), from.info.begin(), from.info.end());
}

inline constexpr int kSyntheticObjectId = 7;

inline void write_synthetic_object_run(const std::filesystem::path& dir) {
  using V = Eigen::Vector3f;
  std::filesystem::create_directories(dir / "objects");
  mapping::LabeledMesh map, box;
  const Rgb8 floor{190, 140, 158}, wall{216, 158, 178}, blue{50, 100, 217};
  add_quad(map, V(-1, -1, 0), V(1, -1, 0), V(1, 1, 0), V(-1, 1, 0), floor);
  // The far wall (x = 1) faces the room, toward the viewer's camera.
  add_quad(map, V(1, 1, 0), V(1, -1, 0), V(1, -1, 1.5f), V(1, 1, 1.5f), wall);
  add_quad(map, V(1, 1, 1.5f), V(1, -1, 1.5f), V(1, -1, 2.2f), V(1, 1, 2.2f), wall,
           mapping::TriangleLabel::kFrontier);
  const float s = 0.2f, h = 0.4f;
  add_quad(box, V(-s, -s, h), V(s, -s, h), V(s, s, h), V(-s, s, h), blue);
  add_quad(box, V(-s, -s, 0), V(s, -s, 0), V(s, -s, h), V(-s, -s, h), blue);
  add_quad(box, V(s, -s, 0), V(s, s, 0), V(s, s, h), V(s, -s, h), blue);
  add_quad(box, V(s, s, 0), V(-s, s, 0), V(-s, s, h), V(s, s, h), blue);
  add_quad(box, V(-s, s, 0), V(-s, -s, 0), V(-s, -s, h), V(-s, s, h), blue);
  // The map holds the object's surface in the scene's colour; the viewer draws the model over it
  // in the report's colour for the object.
  mapping::LabeledMesh box_in_map = box;
  for (Rgb8& c : box_in_map.vertex_colors) c = Rgb8{200, 180, 120};
  append_mesh(map, box_in_map);
  mapping::write_ply(dir / "final_map.ply", map);
  const std::string object_file = "objects/object_" + std::to_string(kSyntheticObjectId) + ".ply";
  mapping::write_ply(dir / object_file, box);
  write_file_atomically(dir / "objects.json",
                        "{\n  \"objects\": [\n    {\"id\": " + std::to_string(kSyntheticObjectId) +
                            ", \"centroid_m\": [0, 0, 0.25], \"bounds_min_m\": [-0.2, -0.2, 0], "
                            "\"bounds_max_m\": [0.2, 0.2, 0.4], \"area_m2\": 0.8, "
                            "\"triangles\": 10, \"frontier_triangles\": 0, \"complete\": true, "
                            "\"mesh\": \"" +
                            object_file + "\"}\n  ],\n  \"removed_regions\": []\n}\n");
  std::vector<sim::SurfaceSample> unobserved(3);
  for (int i = 0; i < 3; ++i) unobserved[i].point_W = Vec3(0.6, -0.6 + 0.3 * i, 0.05);
  write_file_atomically(dir / "unobserved.ply", controller::unobserved_ply(unobserved));

  controller::Metrics m;
  m.config = "synthetic_objects";
  m.scene = "synthetic";
  m.valuation = "combined-chdet-camdist";
  m.executor = "stepped";
  m.iterations = 3;
  m.surface_coverage = 0.8123456789;
  m.free_space_completeness = 0.7;
  m.view_targets = 1;
  m.robot = "free_flyer";
  m.object_modeling = true;
  m.objects_found = 1;
  m.terminated_because = "objects complete";
  m.coverage_by_object = {{"floor", 0.9}, {"box \"b\" <1>", 0.5}};
  std::vector<controller::SeriesRow> series(3);
  for (int i = 0; i < 3; ++i) {
    series[i].iteration = static_cast<std::uint64_t>(i + 1);
    series[i].virtual_time_s = 0.2 * (i + 1);
    series[i].surface_coverage = 0.3 * (i + 1) - 0.1;
    series[i].camera_position_m = Vec3(0.5, -0.5 + 0.3 * i, 1.2);
    series[i].likely_changed_triangles = 10;
    series[i].near_changed_frontier = 2 - i;
  }
  controller::ViewTargetRow view;
  view.iteration = 1;
  view.view_targets = 1;
  view.target_W = Vec3(0, 0, 0.4);
  view.T_W_C.translation() = Vec3(0.5, -0.5, 1.2);
  write_file_atomically(dir / "series.csv", controller::series_csv(series));
  write_file_atomically(dir / "view_targets.csv", controller::view_targets_csv({view}));
  write_file_atomically(dir / "config.yaml", "# synthetic\nvaluation: combined-chdet-camdist\n");
  write_file_atomically(dir / "metrics.json", controller::metrics_json(m));
}

}  // namespace vantage::testing
