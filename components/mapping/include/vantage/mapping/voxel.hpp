// Voxels, blocks and block indices of the sparse TSDF map.
//
// Grid convention: voxel (i, j, k) (global integer voxel index) has its centre at
// ((i, j, k) + 0.5) * voxel_size_m in the world frame W. A block is 8 x 8 x 8 voxels; block
// (a, b, c) holds the voxels 8a..8a+7 etc. Voxels inside a block are stored x fastest.
//
// The three voxel states (the one documented place):
// - unseen:       weight == 0. Nothing is known; sdf_m is meaningless.
// - free:         weight > 0 and sdf_m >= truncation (sdf_m is stored clamped, so == truncation):
//                 every observation put the voxel more than the truncation distance in front of a
//                 measured surface (or the voxel was carved as initial free space).
// - near surface: weight > 0 and sdf_m < truncation: a truncated signed distance to the nearest
//                 measured surface along the viewing ray, in metres, positive in front (free side),
//                 negative behind, in [-truncation, truncation).
// Thread safety: plain values.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

namespace vantage::mapping {

enum class VoxelState : std::uint8_t { kUnseen = 0, kFree = 1, kNearSurface = 2 };

// 12 bytes. Color is the weighted mean of the observed pixel colors (linear RGB, 0..255) of the
// band updates; free updates leave it alone.
struct TsdfVoxel {
  float sdf_m = 0.0f;   // truncated signed distance, metres (see states above)
  float weight = 0.0f;  // accumulated observation weight; 0 = unseen
  std::array<std::uint8_t, 3> color = {0, 0, 0};
  std::uint8_t flags = 0;  // kVoxelHasColor | kVoxelFrontBand

  VoxelState state(float truncation_m) const {
    if (weight <= 0.0f) return VoxelState::kUnseen;
    return sdf_m >= truncation_m ? VoxelState::kFree : VoxelState::kNearSurface;
  }
};
static_assert(sizeof(TsdfVoxel) == 12);

// TsdfVoxel::flags.
inline constexpr std::uint8_t kVoxelHasColor = 1;  // `color` holds an observed color
// Some ray measured a surface less than the truncation distance behind this voxel: a zero
// crossing next to it on its positive side was measured from this side. Without it, a crossing
// comes from combining views from elsewhere (a thin top seen from above, carved below).
inline constexpr std::uint8_t kVoxelFrontBand = 2;

// Integer index of a block (or of a voxel, in global voxel coordinates).
struct Index3 {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  friend bool operator==(const Index3&, const Index3&) = default;
  Index3 operator+(const Index3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Index3 operator-(const Index3& o) const { return {x - o.x, y - o.y, z - o.z}; }
};
using BlockIndex = Index3;
using VoxelIndex = Index3;

// Mixing hash for block indices (splitmix64 finalizer over the packed coordinates): neighbouring
// blocks land in unrelated buckets, which keeps linear probing short.
inline std::uint64_t hash_index(const Index3& i) {
  std::uint64_t h =
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.x)) * 0x9E3779B97F4A7C15ull) ^
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.y)) * 0xC2B2AE3D27D4EB4Full) ^
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i.z)) * 0x165667B19E3779F9ull);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  return h;
}

struct Index3Hash {
  std::size_t operator()(const Index3& i) const { return static_cast<std::size_t>(hash_index(i)); }
};

inline constexpr int kBlockSide = 8;
inline constexpr int kBlockVoxels = kBlockSide * kBlockSide * kBlockSide;

// floor(a / b) for b > 0.
constexpr std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// The cell holding point p (m) in a grid of cells of `cell_m` with a corner at the origin:
// floor(p / cell_m) per axis (voxels with the voxel size, blocks with the block size).
template <class Point>
inline Index3 cell_of(const Point& p, double cell_m) {
  return {static_cast<std::int32_t>(std::floor(p.x() / cell_m)),
          static_cast<std::int32_t>(std::floor(p.y() / cell_m)),
          static_cast<std::int32_t>(std::floor(p.z() / cell_m))};
}

inline BlockIndex block_of_voxel(const VoxelIndex& v) {
  return {floor_div(v.x, kBlockSide), floor_div(v.y, kBlockSide), floor_div(v.z, kBlockSide)};
}
// Linear index (x fastest) of a voxel inside its block.
inline int local_linear(const VoxelIndex& v) {
  const int lx = v.x - kBlockSide * floor_div(v.x, kBlockSide);
  const int ly = v.y - kBlockSide * floor_div(v.y, kBlockSide);
  const int lz = v.z - kBlockSide * floor_div(v.z, kBlockSide);
  return lx + kBlockSide * (ly + kBlockSide * lz);
}

// A block of voxels. Blocks are shared between the map and its snapshots through
// std::shared_ptr<const Block>; the map copies a block before changing it once a snapshot may
// hold it (copy on write).
template <class VoxelT>
struct Block {
  BlockIndex index;
  std::array<VoxelT, kBlockVoxels> voxels{};

  const VoxelT& at(int lx, int ly, int lz) const {
    return voxels[lx + kBlockSide * (ly + kBlockSide * lz)];
  }
  VoxelT& at(int lx, int ly, int lz) { return voxels[lx + kBlockSide * (ly + kBlockSide * lz)]; }
};

using TsdfBlock = Block<TsdfVoxel>;

}  // namespace vantage::mapping
