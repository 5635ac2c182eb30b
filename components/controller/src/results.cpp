#include "vantage/controller/results.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iterator>
#include <sstream>

#include <sys/resource.h>

#include "vantage/common/file_io.hpp"
#include "vantage/common/ray_caster.hpp"
#include "vantage/mapping/map_file.hpp"
#include "vantage/object_modeling/object_segmentation.hpp"

namespace vantage::controller {

std::vector<MetricField> metric_fields(const Metrics& m) {
  auto n = [](const char* key, double v) { return MetricField{key, json_number(v), false}; };
  auto u = [](const char* key, std::uint64_t v) {
    return MetricField{key, std::to_string(v), false};
  };
  auto t = [](const char* key, const std::string& v) { return MetricField{key, v, true}; };
  auto i = [](const char* key, std::int64_t v) {
    return MetricField{key, std::to_string(v), false};
  };
  std::vector<MetricField> fields = {
      t("config", m.config),
      t("scene", m.scene),
      t("valuation", m.valuation),
      t("executor", m.executor),
      u("seed", m.seed),
      u("iterations", m.iterations),
      n("runtime_virtual_s", m.runtime_virtual_s),
      n("runtime_wall_s", m.runtime_wall_s),
      n("distance_traveled_m", m.distance_traveled_m),
      n("distance_traveled_me", m.distance_traveled_me),
      u("view_targets", m.view_targets),
      u("updates", m.updates),
      u("plans_tried", m.plans_tried),
      u("plans_succeeded", m.plans_succeeded),
      u("plans_via_path", m.plans_via_path),
      u("paths_gave_up", m.paths_gave_up),
      u("paths_not_found", m.paths_not_found),
      n("planning_success_rate", m.planning_success_rate),
      n("avg_update_time_s", m.avg_update_time_s),
      n("p99_update_time_s", m.p99_update_time_s),
      n("peak_rss_mib", m.peak_rss_mib),
      n("ground_truth_eval_wall_s", m.ground_truth_eval_wall_s),
      n("ground_truth_eval_fraction", m.ground_truth_eval_fraction),
      n("surface_coverage", m.surface_coverage),
      n("free_space_completeness", m.free_space_completeness),
      u("frontier_triangles_remaining", m.frontier_triangles_remaining),
      u("surface_triangles", m.surface_triangles),
      u("rejected_reachability", m.rejected_reachability),
      u("rejected_collision", m.rejected_collision),
      u("rejected_visibility", m.rejected_visibility),
      u("rejected_measurability", m.rejected_measurability),
      u("targets_seen", m.targets_seen),
      u("targets_unmeasurable", m.targets_unmeasurable),
      u("look_from_here_fallbacks", m.look_from_here_fallbacks),
      u("returns_to_start", m.returns_to_start),
      u("targets_in_queued_view", m.targets_in_queued_view),
      u("view_targets_after_bounds_frontier", m.view_targets_after_bounds_frontier),
      u("valuation_evaluations", m.valuation_evaluations),
      u("valuation_candidates", m.valuation_candidates),
      u("valuation_candidates_scored", m.valuation_candidates_scored),
      t("robot", m.robot),
      n("robot_observable_fraction", m.robot_observable_fraction),
      n("max_camera_tracking_error_m", m.max_camera_tracking_error_m),
      u("collisions", m.collisions),
      u("self_filtered_pixels", m.self_filtered_pixels)};
  // Object modeling (zeros and -1 without it: every run has the same fields, for runs.csv).
  for (MetricField f :
       {MetricField{"object_modeling", m.object_modeling ? "true" : "false", false},
        u("objects_found", m.objects_found), u("removed_regions", m.removed_regions),
        u("likely_changed_triangles", m.likely_changed_triangles),
        i("near_changed_frontier_start", m.near_changed_frontier_start),
        i("near_changed_frontier_peak", m.near_changed_frontier_peak),
        i("near_changed_frontier_end", m.near_changed_frontier_end),
        i("near_changed_frontier_last_iteration", m.near_changed_frontier_last_iteration),
        n("near_changed_frontier_last_time_s", m.near_changed_frontier_last_time_s),
        n("change_detection_ms", m.change_detection_ms), n("change_fusion_ms", m.change_fusion_ms),
        n("segmentation_ms", m.segmentation_ms), n("objects_update_ms", m.objects_update_ms),
        u("object_groups_expected", m.object_groups_expected),
        u("object_groups_found_once", m.object_groups_found_once),
        u("objects_spurious", m.objects_spurious), n("object_precision", m.object_precision),
        n("object_recall", m.object_recall), n("object_model_coverage", m.object_model_coverage)})
    fields.push_back(std::move(f));
  fields.push_back(t("terminated_because", m.terminated_because));
  return fields;
}

void clear_machine_figures(Metrics& m) {
  m.runtime_wall_s = 0.0;
  m.peak_rss_mib = 0.0;
  m.ground_truth_eval_wall_s = 0.0;
  m.ground_truth_eval_fraction = 0.0;
}

double peak_resident_memory_mib() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

std::string metrics_json(const Metrics& m) {
  std::ostringstream os;
  os << "{\n";
  for (const MetricField& f : metric_fields(m)) {
    os << "  \"" << f.key << "\": " << (f.text ? json_quoted(f.value) : f.value) << ",\n";
  }
  std::string by_object = "{";
  for (const auto& [name, coverage] : m.coverage_by_object) {
    by_object +=
        (by_object.size() > 1 ? ", " : "") + json_quoted(name) + ": " + json_number(coverage);
  }
  os << "  \"coverage_by_object\": " << by_object << "}\n}\n";
  return os.str();
}

std::string series_csv(const std::vector<SeriesRow>& rows) {
  std::ostringstream os;
  os << "iteration,virtual_time_s,wall_time_s,surface_coverage,free_space_completeness,"
        "frontier_triangles,distance_traveled_m,distance_traveled_me,view_targets,"
        "planning_success_rate,update_time_s,updates,x_m,y_m,z_m,qw,qx,qy,qz,"
        "likely_changed_triangles,near_changed_frontier\n";
  for (const SeriesRow& r : rows) {
    os << r.iteration << ',' << json_number(r.virtual_time_s) << ',' << json_number(r.wall_time_s)
       << ',' << json_number(r.surface_coverage) << ',' << json_number(r.free_space_completeness)
       << ',' << r.frontier_triangles << ',' << json_number(r.distance_traveled_m) << ','
       << json_number(r.distance_traveled_me) << ',' << r.view_targets << ','
       << json_number(r.planning_success_rate) << ',' << json_number(r.update_time_s) << ','
       << r.updates << ',' << json_number(r.camera_position_m.x()) << ','
       << json_number(r.camera_position_m.y()) << ',' << json_number(r.camera_position_m.z()) << ','
       << json_number(r.camera_orientation.w()) << ',' << json_number(r.camera_orientation.x())
       << ',' << json_number(r.camera_orientation.y()) << ','
       << json_number(r.camera_orientation.z()) << ',' << r.likely_changed_triangles << ','
       << r.near_changed_frontier << '\n';
  }
  return os.str();
}

std::string view_targets_csv(const std::vector<ViewTargetRow>& rows) {
  std::ostringstream os;
  os << "view_target,iteration,virtual_time_s,target_x_m,target_y_m,target_z_m,camera_x_m,"
        "camera_y_m,camera_z_m,qw,qx,qy,qz\n";
  for (const ViewTargetRow& r : rows) {
    const Quat q(r.T_W_C.linear());
    os << r.view_targets << ',' << r.iteration << ',' << json_number(r.virtual_time_s);
    for (int i = 0; i < 3; ++i) os << ',' << json_number(r.target_W[i]);
    for (int i = 0; i < 3; ++i) os << ',' << json_number(r.T_W_C.translation()[i]);
    os << ',' << json_number(q.w()) << ',' << json_number(q.x()) << ',' << json_number(q.y()) << ','
       << json_number(q.z()) << '\n';
  }
  return os.str();
}

std::string row_json(const SeriesRow& r) {
  std::ostringstream os;
  os << "{\"iteration\":" << r.iteration << ",\"virtual_time_s\":" << json_number(r.virtual_time_s)
     << ",\"wall_time_s\":" << json_number(r.wall_time_s)
     << ",\"surface_coverage\":" << json_number(r.surface_coverage)
     << ",\"free_space_completeness\":" << json_number(r.free_space_completeness)
     << ",\"frontier_triangles\":" << r.frontier_triangles
     << ",\"distance_traveled_m\":" << json_number(r.distance_traveled_m)
     << ",\"view_targets\":" << r.view_targets
     << ",\"planning_success_rate\":" << json_number(r.planning_success_rate)
     << ",\"update_time_s\":" << json_number(r.update_time_s) << "}";
  return os.str();
}

std::string completeness_svg(const std::vector<SeriesRow>& rows, const std::string& title) {
  PlotCurve free{"free-space completeness", {}}, surface{"surface coverage", {}};
  for (const SeriesRow& r : rows) {
    const auto x = static_cast<double>(r.iteration);
    free.points_xy.emplace_back(x, r.free_space_completeness);
    surface.points_xy.emplace_back(x, r.surface_coverage);
  }
  return fraction_plot_svg({free, surface}, title, "mapping iteration");
}

void write_map_render(const std::filesystem::path& path, const mapping::LabeledMesh& mesh,
                      const Aabb& bounds, int width_px, int height_px) {
  const double cut_z = bounds.max_m.z() - 0.05 * bounds.size_m().z();
  std::vector<Vec3> vertices;
  vertices.reserve(mesh.vertices_m.size());
  for (const auto& v : mesh.vertices_m) vertices.push_back(v.cast<double>());
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> source;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.info[t].centroid_m.z() > cut_z) continue;
    const auto& tri = mesh.triangles[t];
    triangles.emplace_back(tri[0], tri[1], tri[2]);
    source.push_back(static_cast<std::uint32_t>(t));
  }
  const RayCaster caster(vertices, triangles);
  const Vec3 eye =
      bounds.center_m() +
      0.5 * Vec3(-bounds.size_m().x(), -bounds.size_m().y(), bounds.size_m().z()) * 0.9;
  Isometry3 T_W_C = Isometry3::Identity();
  T_W_C.linear() =
      look_rotation_optical(bounds.center_m() - Vec3(0, 0, 0.2 * bounds.size_m().z()) - eye);
  T_W_C.translation() = eye;
  CameraIntrinsics K;
  K.width_px = width_px;
  K.height_px = height_px;
  K.fx_px = K.fy_px = 0.6 * width_px;
  K.cx_px = (width_px - 1) / 2.0;
  K.cy_px = (height_px - 1) / 2.0;
  ImageHits hits;
  caster.render(T_W_C, K, 100.0, hits);
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  std::vector<Rgb8> pixels(K.pixel_count(), Rgb8{0, 0, 0});
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (hits.primitive[i] == kNoHit) continue;
    const std::uint32_t t = source[hits.primitive[i]];
    const mapping::TriangleInfo& info = mesh.info[t];
    const double shade = 0.35 + 0.65 * std::abs(info.normal.cast<double>().dot(light));
    if (info.label == mapping::TriangleLabel::kFrontier) {
      pixels[i] = {0, static_cast<std::uint8_t>(90 + 165 * shade), 0};
    } else {
      const auto& tri = mesh.triangles[t];
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const Rgb8& vc = mesh.vertex_colors[tri[k]];
        c += Eigen::Vector3d(vc[0], vc[1], vc[2]) / 3.0;
      }
      c *= shade;
      pixels[i] = {static_cast<std::uint8_t>(std::clamp(c.x(), 0.0, 255.0)),
                   static_cast<std::uint8_t>(std::clamp(c.y(), 0.0, 255.0)),
                   static_cast<std::uint8_t>(std::clamp(c.z(), 0.0, 255.0))};
    }
  }
  write_png_rgb8(path, K.width_px, K.height_px, pixels);
}

std::string unobserved_ply(const std::vector<sim::SurfaceSample>& samples) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment vantage: observable ground-truth samples the final map did not observe\n"
         << "comment object: index into the scene's objects (metrics.json coverage_by_object)\n"
         << "element vertex " << samples.size() << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "property float nx\nproperty float ny\nproperty float nz\n"
         << "property int object\nend_header\n";
  std::string out = header.str();
  static_assert(std::endian::native == std::endian::little, "binary PLY is written as-is");
  auto put = [&out](auto value) {
    const char* bytes = reinterpret_cast<const char*>(&value);
    out.append(bytes, sizeof value);
  };
  for (const sim::SurfaceSample& s : samples) {
    for (int i = 0; i < 3; ++i) put(static_cast<float>(s.point_W[i]));
    for (int i = 0; i < 3; ++i) put(static_cast<float>(s.normal_W[i]));
    put(static_cast<std::int32_t>(s.object));
  }
  return out;
}

namespace {

std::string objects_json(const RunOutcome& outcome) {
  std::ostringstream os;
  auto vec = [](const Vec3& v) {
    std::ostringstream o;  // (not "[" + ...: GCC 12 warns falsely on it, -Wrestrict)
    o << '[' << json_number(v.x()) << ", " << json_number(v.y()) << ", " << json_number(v.z())
      << ']';
    return o.str();
  };
  os << "{\n  \"objects\": [";
  const auto& objects = outcome.objects->objects;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const object_modeling::ObjectModel& o = objects[i];
    const object_modeling::MeshRegion& r = o.region;
    os << (i ? "," : "") << "\n    {\"id\": " << o.id << ", \"centroid_m\": " << vec(r.centroid_m)
       << ", \"bounds_min_m\": " << vec(r.bounds_m.min_m)
       << ", \"bounds_max_m\": " << vec(r.bounds_m.max_m)
       << ", \"area_m2\": " << json_number(r.area_m2) << ", \"triangles\": " << r.triangles.size()
       << ", \"frontier_triangles\": " << o.frontier_triangles
       << ", \"complete\": " << (o.complete() ? "true" : "false")
       << ", \"mesh\": " << json_quoted("objects/object_" + std::to_string(o.id) + ".ply") << "}";
  }
  os << (objects.empty() ? "" : "\n  ") << "],\n  \"removed_regions\": [";
  for (std::size_t i = 0; i < outcome.removed_regions.size(); ++i) {
    const object_modeling::MeshRegion& r = outcome.removed_regions[i];
    os << (i ? "," : "") << "\n    {\"centroid_m\": " << vec(r.centroid_m)
       << ", \"bounds_min_m\": " << vec(r.bounds_m.min_m)
       << ", \"bounds_max_m\": " << vec(r.bounds_m.max_m)
       << ", \"area_m2\": " << json_number(r.area_m2) << "}";
  }
  os << (outcome.removed_regions.empty() ? "" : "\n  ") << "]\n}\n";
  return os.str();
}

// objects/object_<id>.ply, background.ply (the segmented map without the objects), removed.ply
// and objects.json.
void write_object_results(const std::filesystem::path& dir, const RunOutcome& outcome) {
  std::filesystem::create_directories(dir / "objects");
  for (const object_modeling::ObjectModel& o : outcome.objects->objects)
    mapping::write_ply(dir / "objects" / ("object_" + std::to_string(o.id) + ".ply"), o.mesh);
  std::vector<std::uint32_t> background;
  for (std::size_t t = 0; t < outcome.triangle_object.size(); ++t)
    if (outcome.triangle_object[t] < 0) background.push_back(static_cast<std::uint32_t>(t));
  mapping::write_ply(dir / "background.ply",
                     object_modeling::submesh(outcome.objects_map_mesh, background));
  mapping::write_ply(dir / "removed.ply", outcome.removed_mesh);
  write_file_atomically(dir / "objects.json", objects_json(outcome));
}

}  // namespace

void write_results(const std::filesystem::path& dir, const RunOutcome& outcome) {
  std::filesystem::create_directories(dir);
  // An earlier run's metrics.json would vouch for the files this write replaces; it goes first.
  std::filesystem::remove(dir / "metrics.json");
  write_file_atomically(dir / "series.csv", series_csv(outcome.series));
  write_file_atomically(dir / "view_targets.csv", view_targets_csv(outcome.view_target_rows));
  if (!outcome.config_yaml.empty()) write_file_atomically(dir / "config.yaml", outcome.config_yaml);
  mapping::write_ply(dir / "final_map.ply", outcome.final_mesh);
  // The map itself, for a later run to load (object_modeling.background_map).
  if (outcome.final_map) mapping::write_map_file(dir / mapping::kMapFileName, *outcome.final_map);
  write_file_atomically(dir / "unobserved.ply", unobserved_ply(outcome.unobserved_samples));
  write_map_render(dir / "render.png", outcome.final_mesh, outcome.bounds);
  if (outcome.objects) write_object_results(dir, outcome);
  write_file_atomically(dir / "completeness.svg",
                        completeness_svg(outcome.series, outcome.metrics.config + " (" +
                                                             outcome.metrics.valuation + ")"));
  // Last, the report (built from the files; vantage report rebuilds it) and metrics.json: present,
  // it means the run's results are complete (report.hpp).
  write_report_then_metrics(dir, metrics_json(outcome.metrics));
}

std::filesystem::path timestamped_results_dir(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::ostringstream os;
  os << "results/" << name << "-" << std::put_time(&tm, "%Y%m%d-%H%M%S");
  return os.str();
}

}  // namespace vantage::controller
