#include "vantage/object_modeling/change_grid.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vantage::object_modeling {

using mapping::BlockIndex;
using mapping::VoxelIndex;

void ChangeGridConfig::validate() const {
  auto require = [](bool ok, const char* field, const char* expected) {
    if (!ok) throw std::invalid_argument(std::string(field) + ": expected " + expected);
  };
  require(std::isfinite(voxel_size_m) && voxel_size_m > 0.0, "voxel_size_m", "a number > 0 (m)");
  require(bounds_m.min_m.allFinite() && bounds_m.max_m.allFinite() &&
              (bounds_m.max_m.array() > bounds_m.min_m.array()).all(),
          "bounds_m", "finite bounds with max > min on every axis");
  require(std::isfinite(band_sigmas) && band_sigmas > 0.0, "band_sigmas", "a number > 0");
  require(std::isfinite(max_frame_probability) && max_frame_probability > 0.5 &&
              max_frame_probability < 1.0,
          "max_frame_probability", "a probability in (0.5, 1)");
  require(std::isfinite(max_logodds) && max_logodds > 0.0, "max_logodds", "a number > 0");
}

ChangeGridSnapshot::ChangeGridSnapshot(
    ChangeGridConfig config, std::shared_ptr<const ChangeLayer> layer, std::uint32_t frames,
    std::shared_ptr<const std::vector<mapping::BlockIndex>> warm_added,
    std::shared_ptr<const std::vector<mapping::BlockIndex>> warm_removed)
    : config_(std::move(config)),
      layer_(std::move(layer)),
      frames_(frames),
      warm_added_(std::move(warm_added)),
      warm_removed_(std::move(warm_removed)) {}

const std::shared_ptr<const std::vector<mapping::BlockIndex>>& ChangeGrid::WarmBlocks::shared() {
  if (changed) {
    list = std::make_shared<const std::vector<mapping::BlockIndex>>(set.begin(), set.end());
    changed = false;
  }
  return list;
}

const ChangeVoxel* ChangeGridSnapshot::voxel(const VoxelIndex& v) const {
  const ChangeBlock* b = layer_->block(mapping::block_of_voxel(v));
  return b ? &b->voxels[mapping::local_linear(v)] : nullptr;
}

template <class Channel>
std::optional<double> ChangeGridSnapshot::interpolate(const Vec3& p_W, Channel channel) const {
  const Vec3 g = p_W / config_.voxel_size_m - Vec3::Constant(0.5);  // voxel-centre coordinates
  const Vec3 base = g.array().floor();
  const Vec3 f = g - base;
  const VoxelIndex v0{static_cast<std::int32_t>(base.x()), static_cast<std::int32_t>(base.y()),
                      static_cast<std::int32_t>(base.z())};
  // Mostly the 8 voxels lie in one block: one table lookup then.
  const BlockIndex b0 = mapping::block_of_voxel(v0);
  const int lx = v0.x - mapping::kBlockSide * b0.x, ly = v0.y - mapping::kBlockSide * b0.y,
            lz = v0.z - mapping::kBlockSide * b0.z;
  const bool one_block =
      lx < mapping::kBlockSide - 1 && ly < mapping::kBlockSide - 1 && lz < mapping::kBlockSide - 1;
  const ChangeBlock* block = one_block ? layer_->block(b0) : nullptr;
  if (one_block && !block) return std::nullopt;
  double sum = 0.0, weight = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const ChangeVoxel* vox =
        one_block ? &block->at(lx + dx, ly + dy, lz + dz) : voxel(v0 + VoxelIndex{dx, dy, dz});
    if (!vox) continue;
    const auto [logodds, frame] = channel(*vox);
    if (frame == 0) continue;
    const double w =
        (dx ? f.x() : 1.0 - f.x()) * (dy ? f.y() : 1.0 - f.y()) * (dz ? f.z() : 1.0 - f.z());
    sum += w * logodds;
    weight += w;
  }
  if (!(weight > 1e-9)) return std::nullopt;
  return sum / weight;
}

std::optional<double> ChangeGridSnapshot::added_logodds_at(const Vec3& p_W) const {
  return interpolate(p_W, [](const ChangeVoxel& v) {
    return std::pair<double, std::uint32_t>(v.added_logodds, v.added_frame);
  });
}
std::optional<double> ChangeGridSnapshot::removed_logodds_at(const Vec3& p_W) const {
  return interpolate(p_W, [](const ChangeVoxel& v) {
    return std::pair<double, std::uint32_t>(v.removed_logodds, v.removed_frame);
  });
}
double ChangeGridSnapshot::p_added_at(const Vec3& p_W) const {
  const auto l = added_logodds_at(p_W);
  return l ? probability_of_logodds(*l) : 0.5;
}
double ChangeGridSnapshot::p_removed_at(const Vec3& p_W) const {
  const auto l = removed_logodds_at(p_W);
  return l ? probability_of_logodds(*l) : 0.5;
}

ChangeGrid::ChangeGrid(ChangeGridConfig config)
    : config_(std::move(config)), layer_(std::make_shared<ChangeLayer>()) {
  config_.validate();
  // The bounds padded by one block, as the map's blocks are: walls on the bounds have their
  // surface voxels on both sides of them.
  const double pad = mapping::kBlockSide * config_.voxel_size_m;
  auto lo = [&](double x) {
    return static_cast<std::int32_t>(std::floor((x - pad) / config_.voxel_size_m));
  };
  auto hi = [&](double x) {
    return static_cast<std::int32_t>(std::floor((x + pad) / config_.voxel_size_m));
  };
  const Vec3& a = config_.bounds_m.min_m;
  const Vec3& b = config_.bounds_m.max_m;
  min_voxel_ = {lo(a.x()), lo(a.y()), lo(a.z())};
  max_voxel_ = {hi(b.x()), hi(b.y()), hi(b.z())};
}

const ChangeVoxel* ChangeGrid::find_voxel(const VoxelIndex& v) const {
  const BlockIndex b = mapping::block_of_voxel(v);
  if (cached_block_ && cached_index_ == b) return &cached_block_->voxels[mapping::local_linear(v)];
  const ChangeBlock* block = layer_->block(b);
  return block ? &block->voxels[mapping::local_linear(v)] : nullptr;
}

ChangeVoxel* ChangeGrid::writable_voxel(const VoxelIndex& v) {
  const BlockIndex b = mapping::block_of_voxel(v);
  if (!cached_block_ || !(cached_index_ == b)) {
    ChangeLayer::Entry* entry = layer_->find(b);
    if (!entry) {
      auto fresh = std::make_shared<ChangeBlock>();
      fresh->index = b;
      entry = &layer_->put(std::move(fresh));
      entry->epoch = epoch_;
    } else if (entry->epoch <= shared_epoch_) {
      entry->block = std::make_shared<ChangeBlock>(*entry->block);
      entry->epoch = epoch_;
    }
    // Allocated by this grid in an epoch no snapshot has seen: no other thread can reach it.
    cached_block_ = const_cast<ChangeBlock*>(entry->block.get());
    cached_index_ = b;
  }
  return &cached_block_->voxels[mapping::local_linear(v)];
}

ChangeGridSnapshot ChangeGrid::snapshot() {
  ChangeGridSnapshot s(config_, std::make_shared<const ChangeLayer>(*layer_), frame_,
                       warm_added_.shared(), warm_removed_.shared());
  shared_epoch_ = epoch_;
  ++epoch_;
  cached_block_ = nullptr;
  return s;
}

ChangeIntegrationStats ChangeGrid::integrate(const DepthFrame& frame, const ChangeImage& image) {
  ChangeIntegrationStats stats;
  ++frame_;
  const CameraIntrinsics& K = frame.intrinsics;
  const int s = image.stride;
  const double vs = config_.voxel_size_m;
  const double half_diagonal = 0.5 * std::sqrt(3.0) * vs;
  const Isometry3& T_W_C = frame.T_W_C;
  const Isometry3 T_C_W = T_W_C.inverse();
  const Vec3 origin_W = T_W_C.translation();
  const Mat3 R_W_C = T_W_C.linear();
  const double max_p = config_.max_frame_probability;
  const double max_l = config_.max_logodds;
  // Adds a frame's probability to a channel's log-odds (both clamped) and stamps the channel.
  auto fuse = [&](float& logodds, std::uint32_t& stamp, double p) {
    p = std::clamp(p, 1.0 - max_p, max_p);
    logodds = static_cast<float>(std::clamp(logodds + std::log(p / (1.0 - p)), -max_l, max_l));
    stamp = frame_;
  };
  auto in_grid = [&](const VoxelIndex& v) {
    return v.x >= min_voxel_.x && v.y >= min_voxel_.y && v.z >= min_voxel_.z &&
           v.x <= max_voxel_.x && v.y <= max_voxel_.y && v.z <= max_voxel_.z;
  };
  auto voxel_of = [&](const Vec3& p) { return mapping::cell_of(p, vs); };
  // Band half-width in z-depth (m) of evaluated pixel k.
  auto band_z = [&](std::size_t k, double ray_per_z) {
    return std::max(config_.band_sigmas * image.sigma_m[k], half_diagonal) / ray_per_z;
  };
  // The evaluated pixel that voxel centre c_W projects to, with the centre's z-depth; nullopt
  // outside the image.
  struct Projection {
    std::size_t k;
    double z_m;
    double ray_per_z;
  };
  auto project = [&](const VoxelIndex& v) -> std::optional<Projection> {
    const Vec3 c_C = T_C_W * ((Vec3(v.x, v.y, v.z).array() + 0.5) * vs).matrix();
    if (c_C.z() <= 0.0) return std::nullopt;
    const double u = K.fx_px * c_C.x() / c_C.z() + K.cx_px;
    const double w = K.fy_px * c_C.y() / c_C.z() + K.cy_px;
    const long i = std::lround(u / s), j = std::lround(w / s);
    if (i < 0 || j < 0 || i >= image.width || j >= image.height) return std::nullopt;
    const Vec3 d_C((s * i - K.cx_px) / K.fx_px, (s * j - K.cy_px) / K.fy_px, 1.0);
    return Projection{image.index(static_cast<int>(i), static_cast<int>(j)), c_C.z(), d_C.norm()};
  };

  // Phase 1, in parallel over bands of rows: walk the rays and keep each voxel met whose centre
  // lies in the band of the pixel it projects to, with that pixel and the channels it updates.
  // Only the image and the frame are read. Phase 2, in row order (the serial order, so the
  // result does not depend on the threads): fuse each voxel once per frame and channel.
  constexpr int kRowsPerChunk = 8;
  const int chunks = (image.height + kRowsPerChunk - 1) / kRowsPerChunk;
  offers_.resize(static_cast<std::size_t>(chunks));
  tbb::parallel_for(0, chunks, [&](int chunk) {
    std::vector<Offer>& out = offers_[static_cast<std::size_t>(chunk)];
    out.clear();
    // Offers voxel v to the channels asked for (see the file comment).
    auto offer = [&](const VoxelIndex& v, bool added, bool removed) {
      const auto p = project(v);
      if (!p || image.kind[p->k] != PixelChange::kEvidence) return;
      const double band = band_z(p->k, p->ray_per_z);
      added = added && std::abs(p->z_m - image.measured_z_m[p->k]) <= band;
      removed = removed && image.p_added[p->k] < 0.5f &&
                std::abs(p->z_m - image.background_z_m[p->k]) <= band;
      if (added || removed) out.push_back({v, static_cast<std::uint32_t>(p->k), added, removed});
    };
    const int j_end = std::min(image.height, (chunk + 1) * kRowsPerChunk);
    for (int j = chunk * kRowsPerChunk; j < j_end; ++j) {
      for (int i = 0; i < image.width; ++i) {
        const std::size_t k = image.index(i, j);
        if (image.kind[k] != PixelChange::kEvidence) continue;
        // A voxel spans `footprint` evaluated pixels at this depth, so rays every footprint /
        // 1.5 pixels meet every voxel of the band.
        const double footprint =
            K.fx_px * vs / (s * std::min<double>(image.measured_z_m[k], image.background_z_m[k]));
        const int ray_step = std::clamp(static_cast<int>(footprint / 1.5), 1, 8);
        if (i % ray_step != 0 || j % ray_step != 0) continue;
        const Vec3 d_C((s * i - K.cx_px) / K.fx_px, (s * j - K.cy_px) / K.fy_px, 1.0);
        const double ray_per_z = d_C.norm();
        const Vec3 d_W = R_W_C * d_C;  // a point at z-depth z lies at origin + z * d_W
        const double step_z = 0.5 * vs / ray_per_z;
        const double h = band_z(k, ray_per_z);
        // Walks z-depths [z0 - h, z1 + h] of the ray; steps are half a voxel, so consecutive
        // steps often meet the same voxel: offered once.
        auto walk = [&](double z0, double z1, bool added, bool removed) {
          VoxelIndex previous{std::numeric_limits<std::int32_t>::min(), 0, 0};
          for (double z = z0 - h; z <= z1 + h + 1e-12; z += step_z) {
            const VoxelIndex v = voxel_of(origin_W + z * d_W);
            if (v == previous || !in_grid(v)) continue;
            previous = v;
            offer(v, added, removed);
          }
        };
        const double z_measured = image.measured_z_m[k], z_background = image.background_z_m[k];
        if (image.p_added[k] >= 0.5f) {
          // The background is hidden behind something new: only the measured surface's band.
          walk(z_measured, z_measured, true, false);
        } else if (std::abs(z_measured - z_background) <= 2.0 * h) {
          // The two bands overlap (nothing changed here, the usual case): one walk over both.
          walk(std::min(z_measured, z_background), std::max(z_measured, z_background), true, true);
        } else {
          walk(z_measured, z_measured, true, false);
          walk(z_background, z_background, false, true);
        }
      }
    }
  });

  for (const std::vector<Offer>& chunk : offers_) {
    for (const Offer& o : chunk) {
      bool added = o.added, removed = o.removed;
      if (const ChangeVoxel* seen = find_voxel(o.v)) {
        added = added && seen->added_frame != frame_;
        removed = removed && seen->removed_frame != frame_;
      }
      if (!added && !removed) continue;
      ChangeVoxel* vox = writable_voxel(o.v);
      const mapping::BlockIndex block = mapping::block_of_voxel(o.v);
      if (added) {
        fuse(vox->added_logodds, vox->added_frame, image.p_added[o.k]);
        if (vox->added_logodds > 0.0f) warm_added_.add(block);
        ++stats.added_updates;
      }
      if (removed) {
        fuse(vox->removed_logodds, vox->removed_frame,
             image.p_removed[o.k] / std::max(1e-9, 1.0 - image.p_added[o.k]));
        if (vox->removed_logodds > 0.0f) warm_removed_.add(block);
        ++stats.removed_updates;
      }
    }
  }
  stats.blocks = layer_->size();
  return stats;
}

}  // namespace vantage::object_modeling
