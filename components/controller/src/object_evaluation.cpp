#include "vantage/controller/object_evaluation.hpp"

#include <algorithm>
#include <numeric>

#include "vantage/common/ray_caster.hpp"

namespace vantage::controller {

std::vector<std::vector<int>> moved_groups(const sim::Scene& scene, double contact_m) {
  std::vector<int> moved;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].moved && !scene.objects[i].is_room()) moved.push_back(static_cast<int>(i));
  std::vector<int> parent(moved.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t a = 0; a < moved.size(); ++a)
    for (std::size_t b = a + 1; b < moved.size(); ++b) {
      const Aabb& p = scene.objects[moved[a]].bounds_W;
      const Aabb& q = scene.objects[moved[b]].bounds_W;
      const bool touch = (p.min_m.array() <= q.max_m.array() + contact_m).all() &&
                         (q.min_m.array() <= p.max_m.array() + contact_m).all();
      if (touch) parent[find(static_cast<int>(b))] = find(static_cast<int>(a));
    }
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of_root(moved.size(), -1);
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of_root[root]].push_back(moved[i]);
  }
  return groups;
}

ObjectEvaluation evaluate_objects(const sim::Scene& scene,
                                  const std::vector<sim::SurfaceSample>& observable_samples,
                                  const std::vector<object_modeling::ObjectModel>& objects,
                                  const std::function<bool(const Vec3&, const Vec3&)>& observed,
                                  double tolerance_m) {
  const std::vector<std::vector<int>> groups = moved_groups(scene);
  ObjectEvaluation e;
  e.groups_expected = groups.size();
  e.object_group.assign(objects.size(), -1);
  auto on_group = [&](const Vec3& p, std::size_t g) {
    for (int o : groups[g])
      if (scene.objects[o].contains(p, -tolerance_m)) return true;
    return false;
  };
  // Each object's share of area on each group; its group and precision.
  std::vector<double> precision(objects.size(), 0.0);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const object_modeling::ObjectModel& object = objects[i];
    std::vector<double> area(groups.size(), 0.0);
    double total = 0.0;
    for (const mapping::TriangleInfo& t : object.mesh.info) {
      total += t.area_m2;
      const Vec3 c = t.centroid_m.cast<double>();
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (on_group(c, g)) area[g] += t.area_m2;
    }
    const auto best = std::max_element(area.begin(), area.end());
    if (best == area.end() || total <= 0.0 || *best < 0.5 * total) {
      ++e.objects_spurious;
      continue;
    }
    e.object_group[i] = static_cast<int>(best - area.begin());
    precision[i] = *best / total;
  }
  if (groups.empty()) {
    e.worst_precision = e.worst_recall = e.worst_model_coverage = 1.0;
    return e;
  }
  e.worst_precision = e.worst_recall = e.worst_model_coverage = 1.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    // The group's model: its object with the most area.
    int model = -1;
    std::size_t count = 0;
    double model_area = -1.0;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (e.object_group[i] != static_cast<int>(g)) continue;
      ++count;
      if (objects[i].region.area_m2 > model_area) {
        model_area = objects[i].region.area_m2;
        model = static_cast<int>(i);
      }
    }
    if (count == 1) ++e.groups_found_once;
    if (count == 0) {
      ++e.groups_missed;
      e.worst_precision = e.worst_recall = e.worst_model_coverage = 0.0;
      continue;
    }
    RayCaster caster;
    caster.set_mesh(objects[model].mesh.vertices_m, objects[model].mesh.triangles);
    std::size_t samples = 0, held = 0, seen = 0, seen_held = 0;
    for (const sim::SurfaceSample& s : observable_samples) {
      if (std::find(groups[g].begin(), groups[g].end(), s.object) == groups[g].end()) continue;
      const bool in_model = caster.any_within(s.point_W, tolerance_m);
      ++samples;
      held += in_model;
      if (observed(s.point_W, s.normal_W)) {
        ++seen;
        seen_held += in_model;
      }
    }
    const double recall = seen ? static_cast<double>(seen_held) / seen : 0.0;
    const double coverage = samples ? static_cast<double>(held) / samples : 0.0;
    e.worst_precision = std::min(e.worst_precision, precision[model]);
    e.worst_recall = std::min(e.worst_recall, recall);
    e.worst_model_coverage = std::min(e.worst_model_coverage, coverage);
  }
  return e;
}

}  // namespace vantage::controller
