#include "vantage/mapping/completeness.hpp"

#include <cmath>

namespace vantage::mapping {

std::function<bool(const Vec3&, const Vec3&)> make_observed_predicate(MapSnapshot snapshot,
                                                                      double radius_m) {
  const double vs = snapshot.voxel_size_m();
  const double r = radius_m > 0.0 ? radius_m : 1.5 * vs;
  return [snap = std::move(snapshot), r, vs](const Vec3& p, const Vec3& n) {
    const TsdfVoxel* front = snap.voxel(snap.voxel_index(p + 1.5 * vs * n));
    if (!front || front->weight <= 0.0f || front->sdf_m <= 0.0f) return false;
    const VoxelIndex lo = snap.voxel_index(p - Vec3::Constant(r));
    const VoxelIndex hi = snap.voxel_index(p + Vec3::Constant(r));
    const float trunc = snap.truncation_m();
    for (std::int32_t z = lo.z; z <= hi.z; ++z)
      for (std::int32_t y = lo.y; y <= hi.y; ++y)
        for (std::int32_t x = lo.x; x <= hi.x; ++x) {
          const VoxelIndex v{x, y, z};
          if ((snap.voxel_center(v) - p).squaredNorm() > r * r) continue;
          const TsdfVoxel* vox = snap.voxel(v);
          if (vox && vox->state(trunc) == VoxelState::kNearSurface && std::abs(vox->sdf_m) <= r)
            return true;
        }
    return false;
  };
}

std::function<bool(const Vec3&)> make_known_free_predicate(MapSnapshot snapshot) {
  return [snap = std::move(snapshot)](const Vec3& p) {
    const TsdfVoxel* v = snap.voxel(snap.voxel_index(p));
    return v && v->weight > 0.0f && v->sdf_m > 0.0f;
  };
}

}  // namespace vantage::mapping
