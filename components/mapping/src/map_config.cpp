#include "vantage/mapping/map_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vantage::mapping {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("MapConfig: ") + what);
}
}  // namespace

void MapConfig::validate() const {
  require(std::isfinite(voxel_size_m) && voxel_size_m >= 0.001 && voxel_size_m <= 1.0,
          "voxel_size_m: expected a value in [0.001, 1] m");
  require(std::isfinite(truncation_voxels) && truncation_voxels >= 1.0 && truncation_voxels <= 32.0,
          "truncation_voxels: expected a value in [1, 32]");
  require(std::isfinite(max_weight) && max_weight >= 1.0 && max_weight <= 1e6,
          "max_weight: expected a value in [1, 1e6]");
  require(bounds_m.min_m.allFinite() && bounds_m.max_m.allFinite() &&
              (bounds_m.max_m.array() > bounds_m.min_m.array()).all(),
          "bounds_m: expected finite bounds with min < max on every axis");
  const Vec3 size_vox = bounds_m.size_m() / voxel_size_m;
  require(size_vox.maxCoeff() < 1 << 20, "bounds_m: expected fewer than 2^20 voxels per axis");
  require(std::isfinite(max_integration_range_m) && max_integration_range_m > 0.0,
          "max_integration_range_m: expected a value > 0 m");
  require(threads >= 0 && threads <= 1024, "threads: expected a value in [0, 1024]");
}

MapConfig read_map_config(YamlReader& reader) {
  MapConfig c;
  reader.read("voxel_size_m", c.voxel_size_m, Range{0.001, 1.0});
  reader.read("truncation_voxels", c.truncation_voxels, Range{1.0, 32.0});
  reader.read("max_weight", c.max_weight, Range{1.0, 1e6});
  reader.read("bounds_min_m", c.bounds_m.min_m);
  reader.read("bounds_max_m", c.bounds_m.max_m);
  reader.read("max_integration_range_m", c.max_integration_range_m, Range::positive());
  reader.read("threads", c.threads, Range{0.0, 1024.0});
  reader.read("integrate_color", c.integrate_color);
  reader.read("unmeasured_surfaces_are_frontier", c.unmeasured_surfaces_are_frontier);
  reader.finish();
  if (!(c.bounds_m.max_m.array() > c.bounds_m.min_m.array()).all())
    reader.fail("bounds_max_m", "a point greater than bounds_min_m on every axis");
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    reader.fail_here(e.what());
  }
  return c;
}

}  // namespace vantage::mapping
