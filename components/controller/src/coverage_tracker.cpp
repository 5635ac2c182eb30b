#include "vantage/controller/coverage_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_set>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "vantage/mapping/completeness.hpp"

namespace vantage::controller {

namespace {

// Per axis, the farthest voxel from a sample's own that make_observed_predicate reads (see the
// header): its crossing search reaches r + vs around the sample with r = 1.5 voxels, plus the
// next voxel along an axis, plus the rounding of the sample into its voxel.
constexpr int kObservedReachVoxels = 5;
static_assert(kObservedReachVoxels < mapping::kBlockSide, "one ring of blocks must cover it");

bool bit(const std::vector<std::uint64_t>& bits, std::size_t b) {
  return (bits[b >> 6] >> (b & 63)) & 1u;
}
void set_bit(std::vector<std::uint64_t>& bits, std::size_t b, bool value) {
  const std::uint64_t m = std::uint64_t{1} << (b & 63);
  bits[b >> 6] = value ? bits[b >> 6] | m : bits[b >> 6] & ~m;
}

}  // namespace

CoverageTracker::CoverageTracker(std::shared_ptr<const sim::GroundTruth> truth)
    : truth_(std::move(truth)) {}

double CoverageTracker::coverage() const {
  const std::size_t n = truth_->observable_samples().size();
  return n == 0 ? 1.0 : static_cast<double>(observed_count_) / static_cast<double>(n);
}

double CoverageTracker::completeness() const {
  const std::size_t n = truth_->free_voxel_count();
  return n == 0 ? 1.0 : static_cast<double>(known_free_count_) / static_cast<double>(n);
}

void CoverageTracker::index_samples(const mapping::MapSnapshot& snapshot) {
  const std::vector<sim::SurfaceSample>& samples = truth_->observable_samples();
  std::vector<mapping::BlockIndex> block(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    block[i] = mapping::block_of_voxel(snapshot.voxel_index(samples[i].point_W));
  by_block_.resize(samples.size());
  std::iota(by_block_.begin(), by_block_.end(), 0u);
  const auto key = [](const mapping::BlockIndex& b) { return std::tuple(b.x, b.y, b.z); };
  std::sort(by_block_.begin(), by_block_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key(block[a]) < key(block[b]); });
  block_range_.clear();
  for (std::uint32_t i = 0; i < by_block_.size();) {
    std::uint32_t j = i;
    while (j < by_block_.size() && block[by_block_[j]] == block[by_block_[i]]) ++j;
    block_range_.emplace(block[by_block_[i]], std::pair(i, j));
    i = j;
  }
  voxel_size_m_ = snapshot.config().voxel_size_m;
}

void CoverageTracker::evaluate_free_in_block(const mapping::MapSnapshot& snapshot,
                                             const mapping::BlockIndex& block) {
  const mapping::TsdfBlock* voxels = snapshot.layer().block(block);
  // The ground truth's cells whose centre falls in the block (a margin of one cell, then the
  // exact test: the same rounding the predicate applies).
  const double side = mapping::kBlockSide * snapshot.config().voxel_size_m;
  const double v = truth_->params().voxel_size_m;
  const Vec3& o = truth_->free_grid_origin();
  const std::array<int, 3>& n = truth_->free_grid_size();
  int lo[3], hi[3];
  const std::int32_t b[3] = {block.x, block.y, block.z};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((b[a] * side - o[a]) / v - 0.5)) - 1);
    hi[a] =
        std::min(n[a] - 1, static_cast<int>(std::ceil(((b[a] + 1) * side - o[a]) / v - 0.5)) + 1);
  }
  // Per axis, the cells whose centre rounds into the block, with that voxel coordinate (a cell
  // centre's coordinate on one axis depends on its index on that axis only).
  std::array<std::vector<std::pair<int, std::int32_t>>, 3> in_block;
  for (int a = 0; a < 3; ++a) {
    for (int i = lo[a]; i <= hi[a]; ++i) {
      int ijk[3] = {lo[0], lo[1], lo[2]};
      ijk[a] = i;
      const mapping::VoxelIndex v =
          snapshot.voxel_index(truth_->free_cell_center(ijk[0], ijk[1], ijk[2]));
      const std::int32_t voxel[3] = {v.x, v.y, v.z};
      const mapping::BlockIndex vb = mapping::block_of_voxel(v);
      if ((a == 0 ? vb.x : a == 1 ? vb.y : vb.z) == b[a]) in_block[a].emplace_back(i, voxel[a]);
    }
  }
  for (const auto& [k, vz] : in_block[2])
    for (const auto& [j, vy] : in_block[1])
      for (const auto& [i, vx] : in_block[0]) {
        if (!truth_->is_free_cell(i, j, k)) continue;
        const std::size_t cell = truth_->free_cell_index(i, j, k);
        // make_known_free_predicate's rule, on the block's own voxel.
        const bool now = mapping::known_free(
            voxels ? &voxels->voxels[mapping::local_linear({vx, vy, vz})] : nullptr);
        if (now != bit(known_free_bits_, cell)) {
          set_bit(known_free_bits_, cell, now);
          known_free_count_ += now ? 1 : -1;
        }
        ++stats_.free_evaluated;
      }
}

std::pair<std::int64_t, std::size_t> CoverageTracker::evaluate_samples(
    const std::function<bool(const Vec3&, const Vec3&)>& observed,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& ranges) {
  const std::vector<sim::SurfaceSample>& samples = truth_->observable_samples();
  using Sum = std::pair<std::int64_t, std::size_t>;  // (change of the observed count, evaluated)
  // Each sample is written by one task only; the predicate may run on any number of threads.
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, ranges.size(), 1), Sum{0, 0},
      [&](const tbb::blocked_range<std::size_t>& br, Sum sum) {
        for (std::size_t b = br.begin(); b != br.end(); ++b) {
          for (std::uint32_t r = ranges[b].first; r < ranges[b].second; ++r) {
            const std::uint32_t i = by_block_[r];
            const std::uint8_t now = observed(samples[i].point_W, samples[i].normal_W);
            if (now != observed_[i]) {
              sum.first += now ? 1 : -1;
              observed_[i] = now;
            }
            ++sum.second;
          }
        }
        return sum;
      },
      [](const Sum& a, const Sum& b) {
        return Sum{a.first + b.first, a.second + b.second};
      });
}

void CoverageTracker::update(const mapping::MapSnapshot& snapshot) {
  stats_ = {};
  const std::vector<sim::SurfaceSample>& samples = truth_->observable_samples();
  const auto observed = mapping::make_observed_predicate(snapshot);
  const auto known_free = mapping::make_known_free_predicate(snapshot);
  // voxel_size_m_ is 0 until the first update.
  const bool full =
      voxel_size_m_ != snapshot.config().voxel_size_m || snapshot.integration_count() < last_count_;
  if (full) {
    stats_.full = true;
    index_samples(snapshot);
    observed_.assign(samples.size(), 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> chunks;
    for (std::size_t r = 0; r < samples.size(); r += 4096)
      chunks.emplace_back(r, std::min(r + 4096, samples.size()));
    const auto [count, evaluated] = evaluate_samples(observed, chunks);
    observed_count_ = static_cast<std::size_t>(count);
    stats_.surface_evaluated = evaluated;
    const std::array<int, 3>& n = truth_->free_grid_size();
    known_free_bits_.assign((static_cast<std::size_t>(n[0]) * n[1] * n[2] + 63) / 64, 0);
    known_free_count_ = 0;
    std::size_t cell = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i, ++cell) {
          if (!truth_->is_free_cell(i, j, k)) continue;
          const bool now = known_free(truth_->free_cell_center(i, j, k));
          set_bit(known_free_bits_, cell, now);
          known_free_count_ += now;
          ++stats_.free_evaluated;
        }
    last_count_ = snapshot.integration_count();
    return;
  }
  std::vector<mapping::BlockIndex> changed;
  snapshot.layer().for_each([&](const mapping::TsdfLayer::Entry& e) {
    if (e.modified_count > last_count_) changed.push_back(e.index);
  });
  stats_.changed_blocks = changed.size();
  std::unordered_set<mapping::BlockIndex, mapping::Index3Hash> dirty;
  for (const mapping::BlockIndex& c : changed) {
    evaluate_free_in_block(snapshot, c);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) dirty.insert(c + mapping::BlockIndex{dx, dy, dz});
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges;  // of by_block_
  for (const mapping::BlockIndex& d : dirty) {
    const auto it = block_range_.find(d);
    if (it != block_range_.end()) ranges.push_back(it->second);
  }
  const auto [delta, evaluated] = evaluate_samples(observed, ranges);
  observed_count_ = static_cast<std::size_t>(static_cast<std::int64_t>(observed_count_) + delta);
  stats_.surface_evaluated = evaluated;
  last_count_ = snapshot.integration_count();
}

}  // namespace vantage::controller
