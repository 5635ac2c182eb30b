#include "vantage/controller/results.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "vantage/common/file_io.hpp"
#include "vantage/sim/ray_caster.hpp"

namespace vantage::controller {

namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Shortest round-trip representation of a double (finite values only reach here).
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

}  // namespace

std::string metrics_json(const Metrics& m) {
  std::ostringstream os;
  os << "{\n";
  auto field = [&os, first = true](const char* key, const std::string& value) mutable {
    os << (first ? "" : ",\n") << "  \"" << key << "\": " << value;
    first = false;
  };
  field("config", json_string(m.config));
  field("scene", json_string(m.scene));
  field("valuation", json_string(m.valuation));
  field("executor", json_string(m.executor));
  field("seed", std::to_string(m.seed));
  field("iterations", std::to_string(m.iterations));
  field("runtime_virtual_s", num(m.runtime_virtual_s));
  field("runtime_wall_s", num(m.runtime_wall_s));
  field("distance_traveled_m", num(m.distance_traveled_m));
  field("distance_traveled_me", num(m.distance_traveled_me));
  field("view_targets", std::to_string(m.view_targets));
  field("updates", std::to_string(m.updates));
  field("plans_tried", std::to_string(m.plans_tried));
  field("plans_succeeded", std::to_string(m.plans_succeeded));
  field("plans_via_path", std::to_string(m.plans_via_path));
  field("paths_gave_up", std::to_string(m.paths_gave_up));
  field("paths_not_found", std::to_string(m.paths_not_found));
  field("planning_success_rate", num(m.planning_success_rate));
  field("avg_update_time_s", num(m.avg_update_time_s));
  field("p99_update_time_s", num(m.p99_update_time_s));
  field("surface_coverage", num(m.surface_coverage));
  field("free_space_completeness", num(m.free_space_completeness));
  field("frontier_triangles_remaining", std::to_string(m.frontier_triangles_remaining));
  field("surface_triangles", std::to_string(m.surface_triangles));
  field("rejected_reachability", std::to_string(m.rejected_reachability));
  field("rejected_collision", std::to_string(m.rejected_collision));
  field("rejected_visibility", std::to_string(m.rejected_visibility));
  field("rejected_measurability", std::to_string(m.rejected_measurability));
  field("targets_seen", std::to_string(m.targets_seen));
  field("targets_unmeasurable", std::to_string(m.targets_unmeasurable));
  field("valuation_evaluations", std::to_string(m.valuation_evaluations));
  field("valuation_candidates", std::to_string(m.valuation_candidates));
  field("valuation_candidates_scored", std::to_string(m.valuation_candidates_scored));
  field("terminated_because", json_string(m.terminated_because));
  {
    std::string by_object = "{";
    for (const auto& [name, coverage] : m.coverage_by_object) {
      by_object += (by_object.size() > 1 ? ", " : "") + json_string(name) + ": " + num(coverage);
    }
    field("coverage_by_object", by_object + "}");
  }
  os << "\n}\n";
  return os.str();
}

std::string series_csv(const std::vector<SeriesRow>& rows) {
  std::ostringstream os;
  os << "iteration,virtual_time_s,wall_time_s,surface_coverage,free_space_completeness,"
        "frontier_triangles,distance_traveled_m,distance_traveled_me,view_targets,"
        "planning_success_rate,update_time_s,updates,x_m,y_m,z_m,qw,qx,qy,qz\n";
  for (const SeriesRow& r : rows) {
    os << r.iteration << ',' << num(r.virtual_time_s) << ',' << num(r.wall_time_s) << ','
       << num(r.surface_coverage) << ',' << num(r.free_space_completeness) << ','
       << r.frontier_triangles << ',' << num(r.distance_traveled_m) << ','
       << num(r.distance_traveled_me) << ',' << r.view_targets << ','
       << num(r.planning_success_rate) << ',' << num(r.update_time_s) << ',' << r.updates << ','
       << num(r.camera_position_m.x()) << ',' << num(r.camera_position_m.y()) << ','
       << num(r.camera_position_m.z()) << ',' << num(r.camera_orientation.w()) << ','
       << num(r.camera_orientation.x()) << ',' << num(r.camera_orientation.y()) << ','
       << num(r.camera_orientation.z()) << '\n';
  }
  return os.str();
}

std::string row_json(const SeriesRow& r) {
  std::ostringstream os;
  os << "{\"iteration\":" << r.iteration << ",\"virtual_time_s\":" << num(r.virtual_time_s)
     << ",\"wall_time_s\":" << num(r.wall_time_s)
     << ",\"surface_coverage\":" << num(r.surface_coverage)
     << ",\"free_space_completeness\":" << num(r.free_space_completeness)
     << ",\"frontier_triangles\":" << r.frontier_triangles
     << ",\"distance_traveled_m\":" << num(r.distance_traveled_m)
     << ",\"view_targets\":" << r.view_targets
     << ",\"planning_success_rate\":" << num(r.planning_success_rate)
     << ",\"update_time_s\":" << num(r.update_time_s) << "}";
  return os.str();
}

std::string completeness_svg(const std::vector<SeriesRow>& rows, const std::string& title) {
  const double w = 640, h = 400, left = 60, right = 20, top = 40, bottom = 50;
  const double max_iter =
      rows.empty() ? 1.0 : std::max<double>(1.0, static_cast<double>(rows.back().iteration));
  auto x_of = [&](double it) { return left + (w - left - right) * it / max_iter; };
  auto y_of = [&](double f) { return top + (h - top - bottom) * (1.0 - f); };
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
     << "<text x=\"" << w / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" << title
     << "</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double f = i / 10.0;
    os << "<line x1=\"" << left << "\" x2=\"" << w - right << "\" y1=\"" << y_of(f) << "\" y2=\""
       << y_of(f) << "\" stroke=\"#ddd\"/>\n"
       << "<text x=\"" << left - 6 << "\" y=\"" << y_of(f) + 4 << "\" text-anchor=\"end\">" << f
       << "</text>\n";
  }
  for (int i = 0; i <= 5; ++i) {
    const double it = max_iter * i / 5.0;
    os << "<text x=\"" << x_of(it) << "\" y=\"" << h - bottom + 18 << "\" text-anchor=\"middle\">"
       << std::setprecision(0) << it << std::setprecision(2) << "</text>\n";
  }
  os << "<text x=\"" << (left + w - right) / 2 << "\" y=\"" << h - 12
     << "\" text-anchor=\"middle\">mapping iteration</text>\n";
  auto polyline = [&](auto value, const char* color) {
    os << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"2\" points=\"";
    for (const SeriesRow& r : rows) os << x_of(r.iteration) << ',' << y_of(value(r)) << ' ';
    os << "\"/>\n";
  };
  polyline([](const SeriesRow& r) { return r.free_space_completeness; }, "#1f77b4");
  polyline([](const SeriesRow& r) { return r.surface_coverage; }, "#d62728");
  os << "<text x=\"" << left + 10 << "\" y=\"" << h - bottom - 30
     << "\" fill=\"#1f77b4\">free-space completeness</text>\n"
     << "<text x=\"" << left + 10 << "\" y=\"" << h - bottom - 14
     << "\" fill=\"#d62728\">surface coverage</text>\n</svg>\n";
  return os.str();
}

void write_map_render(const std::filesystem::path& path, const mapping::LabeledMesh& mesh,
                      const Aabb& bounds, int width_px, int height_px) {
  const double cut_z = bounds.max_m.z() - 0.05 * bounds.size_m().z();
  std::vector<Vec3> vertices;
  vertices.reserve(mesh.vertices_m.size());
  for (const auto& v : mesh.vertices_m) vertices.push_back(v.cast<double>());
  std::vector<sim::Triangle> triangles;
  std::vector<std::uint32_t> source;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.info[t].centroid_m.z() > cut_z) continue;
    const auto& tri = mesh.triangles[t];
    triangles.emplace_back(tri[0], tri[1], tri[2]);
    source.push_back(static_cast<std::uint32_t>(t));
  }
  const sim::RayCaster caster(vertices, triangles);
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
  sim::ImageHits hits;
  caster.render(T_W_C, K, 100.0, hits);
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  std::vector<Rgb8> pixels(K.pixel_count(), Rgb8{0, 0, 0});
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (hits.primitive[i] == sim::kNoHit) continue;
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

void write_results(const std::filesystem::path& dir, const RunOutcome& outcome) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "series.csv", series_csv(outcome.series));
  mapping::write_ply(dir / "final_map.ply", outcome.final_mesh);
  write_map_render(dir / "render.png", outcome.final_mesh, outcome.bounds);
  write_file_atomically(dir / "completeness.svg",
                        completeness_svg(outcome.series, outcome.metrics.config + " (" +
                                                             outcome.metrics.valuation + ")"));
  // Last: a metrics.json present means the run's results are complete.
  write_file_atomically(dir / "metrics.json", metrics_json(outcome.metrics));
}

}  // namespace vantage::controller
