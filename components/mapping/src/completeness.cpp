#include "vantage/mapping/completeness.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mesh_common.hpp"

namespace vantage::mapping {

namespace {

// The voxels around one block: the 27 blocks at offsets {-1, 0, 1}^3 from `centre`, each looked
// up in the layer once, when first needed (a sample's predicate reads a few hundred voxels, all
// within one block of its own).
class BlockNeighbourhood {
 public:
  BlockNeighbourhood(const TsdfLayer& layer, const BlockIndex& centre)
      : layer_(layer), centre_(centre) {}

  const TsdfVoxel* voxel(const VoxelIndex& v) {
    const BlockIndex b = block_of_voxel(v);
    const int dx = b.x - centre_.x + 1, dy = b.y - centre_.y + 1, dz = b.z - centre_.z + 1;
    const TsdfBlock* block = nullptr;
    if (dx < 0 || dx > 2 || dy < 0 || dy > 2 || dz < 0 || dz > 2) {
      block = layer_.block(b);
    } else {
      const int k = dx + 3 * dy + 9 * dz;
      if (!((loaded_ >> k) & 1u)) {
        blocks_[k] = layer_.block(b);
        loaded_ |= 1u << k;
      }
      block = blocks_[k];
    }
    return block ? &block->voxels[local_linear(v)] : nullptr;
  }

  bool face_neighbour_has_front_band(const VoxelIndex& v) {
    return detail::face_neighbour_has_front_band(v, [&](const VoxelIndex& n) { return voxel(n); });
  }

 private:
  const TsdfLayer& layer_;
  BlockIndex centre_;
  std::uint32_t loaded_ = 0;
  std::array<const TsdfBlock*, 27> blocks_{};
};

}  // namespace

std::function<bool(const Vec3&, const Vec3&)> make_observed_predicate(MapSnapshot snapshot,
                                                                      double radius_m) {
  const double vs = snapshot.voxel_size_m();
  const double r = radius_m > 0.0 ? radius_m : 1.5 * vs;
  // Integer offsets from the sample's voxel that can hold the start of a crossing within r,
  // nearest first.
  // A centre within r + vs of p lies at most (r + vs) / vs + sqrt(3) / 2 voxels from the centre
  // of p's own voxel.
  const double max_offset = (r + vs) / vs + 0.87;
  const int span = static_cast<int>(std::ceil(max_offset));
  std::vector<VoxelIndex> offsets;
  for (int z = -span; z <= span; ++z)
    for (int y = -span; y <= span; ++y)
      for (int x = -span; x <= span; ++x)
        if (x * x + y * y + z * z <= max_offset * max_offset) offsets.push_back({x, y, z});
  const auto norm2 = [](const VoxelIndex& v) { return v.x * v.x + v.y * v.y + v.z * v.z; };
  std::stable_sort(offsets.begin(), offsets.end(),
                   [&](const VoxelIndex& a, const VoxelIndex& b) { return norm2(a) < norm2(b); });
  return [snap = std::move(snapshot), r, vs, offsets = std::move(offsets)](const Vec3& p,
                                                                           const Vec3& n) {
    const VoxelIndex base = snap.voxel_index(p);
    BlockNeighbourhood voxels(snap.layer(), block_of_voxel(base));
    const TsdfVoxel* front = voxels.voxel(snap.voxel_index(p + 1.5 * vs * n));
    if (!front || front->weight <= 0.0f || front->sdf_m <= 0.0f) return false;
    // A crossing lies on the grid edge from a voxel centre to the next one along an axis, so
    // every crossing within r of p starts at a centre within r + vs of p. Nearest centres first:
    // an observed sample usually finds its crossing among the first few.
    const double reach = r + vs;
    const float fvs = static_cast<float>(vs);
    for (const VoxelIndex& d : offsets) {
      const VoxelIndex a = base + d;
      if ((snap.voxel_center(a) - p).squaredNorm() > reach * reach) continue;
      const TsdfVoxel* va = voxels.voxel(a);
      if (!detail::observed(va)) continue;
      for (int axis = 0; axis < 3; ++axis) {
        VoxelIndex b = a;
        (axis == 0 ? b.x : axis == 1 ? b.y : b.z) += 1;
        const TsdfVoxel* vb = voxels.voxel(b);
        if (!detail::observed(vb) || (va->sdf_m < 0.0f) == (vb->sdf_m < 0.0f)) continue;
        // The surface faces from the negative end to the positive one: the sample's side.
        const bool a_positive = va->sdf_m >= 0.0f;
        if ((a_positive ? -n[axis] : n[axis]) <= 0.0) continue;
        const Eigen::Vector3f vertex = detail::edge_vertex(a, axis, va->sdf_m, vb->sdf_m, fvs);
        if ((vertex.cast<double>() - p).squaredNorm() > r * r) continue;
        // Measured from the sample's side, by the mesher's rule for unmeasured surfaces.
        const bool inferred = detail::frontier_edge(va, vb, va->sdf_m, true, [&](bool at_a) {
          return voxels.face_neighbour_has_front_band(at_a ? a : b);
        });
        if (!inferred) return true;
      }
    }
    return false;
  };
}

std::function<bool(const Vec3&)> make_known_free_predicate(MapSnapshot snapshot) {
  return [snap = std::move(snapshot)](const Vec3& p) {
    return known_free(snap.voxel(snap.voxel_index(p)));
  };
}

}  // namespace vantage::mapping
