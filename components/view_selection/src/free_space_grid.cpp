#include "vantage/view_selection/free_space_grid.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace vantage::view_selection {

double grid_clearance_m(const robot::RobotModel& robot, const robot::Configuration& q,
                        const MapQueries& map, std::vector<robot::CollisionSphere>& scratch) {
  robot.collision_spheres(q, scratch);
  double clearance = 0.5 * map.voxel_size_m();
  for (const robot::CollisionSphere& s : scratch) clearance = std::max(clearance, s.radius_m);
  return clearance;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Offset {
  int d[3];
  double length;  // in cells
  int axes;       // bit k set: d[k] != 0
};

// The 26 neighbour offsets.
const std::array<Offset, 26>& neighbour_offsets() {
  static const std::array<Offset, 26> offsets = [] {
    std::array<Offset, 26> o{};
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          o[k++] = {{dx, dy, dz},
                    std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)),
                    (dx != 0 ? 1 : 0) | (dy != 0 ? 2 : 0) | (dz != 0 ? 4 : 0)};
        }
      }
    }
    return o;
  }();
  return offsets;
}

}  // namespace

FreeSpaceGrid::FreeSpaceGrid(FreeSpaceGridConfig config) : config_(config) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(config_.cell_m)) {
    throw std::invalid_argument("FreeSpaceGrid: cell_m must be a positive length in m");
  }
  if (!positive(config_.clearance_m)) {
    throw std::invalid_argument("FreeSpaceGrid: clearance_m must be a positive length in m");
  }
}

FreeSpaceGrid::~FreeSpaceGrid() = default;
FreeSpaceGrid::FreeSpaceGrid(FreeSpaceGrid&&) noexcept = default;
FreeSpaceGrid& FreeSpaceGrid::operator=(FreeSpaceGrid&&) noexcept = default;

std::int64_t FreeSpaceGrid::cell_of(const Vec3& p_W) const {
  std::int64_t index = 0, stride = 1;
  for (int k = 0; k < 3; ++k) {
    const double c = std::floor((p_W[k] - bounds_.min_m[k]) / config_.cell_m);
    if (!(c >= 0.0 && c < n_[k])) return -1;
    index += static_cast<std::int64_t>(c) * stride;
    stride *= n_[k];
  }
  return index;
}

Vec3 FreeSpaceGrid::center(std::int64_t cell) const {
  const std::int64_t x = cell % n_[0], y = (cell / n_[0]) % n_[1], z = cell / (n_[0] * n_[1]);
  return bounds_.min_m + config_.cell_m * Vec3(static_cast<double>(x) + 0.5,
                                               static_cast<double>(y) + 0.5,
                                               static_cast<double>(z) + 0.5);
}

void FreeSpaceGrid::sync(const MapQueries& map) {
  const Aabb b = map.bounds_m();
  int n[3];
  for (int k = 0; k < 3; ++k) {
    n[k] = std::max(1, static_cast<int>(std::ceil(b.size_m()[k] / config_.cell_m - 1e-9)));
  }
  stats_.cache_reset = false;
  stats_.cells_invalidated = 0;
  stale_.clear();
  const bool same_grid = b.min_m == bounds_.min_m && b.max_m == bounds_.max_m && n[0] == n_[0] &&
                         n[1] == n_[1] && n[2] == n_[2] && !cells_.empty();
  regions_.clear();
  if (!same_grid || previous_ == nullptr || !map.changed_regions_since(*previous_, regions_)) {
    bounds_ = b;
    std::copy(n, n + 3, n_);
    cells_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], Cell::kUnknown);
    stats_.cache_reset = true;
  } else {
    // A cell's ball reads every voxel that it intersects: the cells whose centre lies within
    // clearance of a changed box may read differently now.
    const double margin = config_.clearance_m + 1e-6;
    for (const Aabb& r : regions_) {
      int lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::max(0, static_cast<int>(std::ceil(
                                (r.min_m[k] - margin - bounds_.min_m[k]) / config_.cell_m - 0.5)));
        hi[k] = std::min(n_[k] - 1,
                         static_cast<int>(std::floor(
                             (r.max_m[k] + margin - bounds_.min_m[k]) / config_.cell_m - 0.5)));
      }
      for (int z = lo[2]; z <= hi[2]; ++z) {
        for (int y = lo[1]; y <= hi[1]; ++y) {
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const std::size_t i = x + static_cast<std::size_t>(n_[0]) * (y + n_[1] * z);
            if (cells_[i] == Cell::kUnknown) continue;
            cells_[i] = Cell::kUnknown;
            stale_.push_back(static_cast<std::uint32_t>(i));
          }
        }
      }
    }
    stats_.cells_invalidated = stale_.size();
  }
  stats_.cells = cells_.size();
  previous_ = map.retain();
}

bool FreeSpaceGrid::free(const MapQueries& map, std::int64_t cell) {
  Cell& c = cells_[static_cast<std::size_t>(cell)];
  if (c == Cell::kUnknown) {
    ++stats_.cells_evaluated;
    c = map.is_ball_free(center(cell), config_.clearance_m) ? Cell::kFree : Cell::kBlocked;
  }
  return c == Cell::kFree;
}

bool FreeSpaceGrid::is_free_cell(const MapQueries& map, const Vec3& p_W) {
  sync(map);
  const std::int64_t cell = cell_of(p_W);
  return cell >= 0 && free(map, cell);
}

template <class F>
void FreeSpaceGrid::for_each_join(const Vec3& p_W, F&& f) const {
  if (cells_.empty()) return;
  const double reach2 = 3.0 * config_.cell_m * config_.cell_m + 1e-9;
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(
        std::floor(std::clamp((p_W[k] - bounds_.min_m[k]) / config_.cell_m, -2.0, n_[k] + 1.0)));
  }
  // Offsets of p from the centres along each axis, for the three candidate cells per axis.
  for (int z = std::max(0, c[2] - 1); z <= std::min(n_[2] - 1, c[2] + 1); ++z) {
    const double dz = bounds_.min_m.z() + (z + 0.5) * config_.cell_m - p_W.z();
    for (int y = std::max(0, c[1] - 1); y <= std::min(n_[1] - 1, c[1] + 1); ++y) {
      const double dy = bounds_.min_m.y() + (y + 0.5) * config_.cell_m - p_W.y();
      for (int x = std::max(0, c[0] - 1); x <= std::min(n_[0] - 1, c[0] + 1); ++x) {
        const double dx = bounds_.min_m.x() + (x + 0.5) * config_.cell_m - p_W.x();
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= reach2) {
          f(static_cast<std::uint32_t>(x + static_cast<std::int64_t>(n_[0]) * (y + n_[1] * z)), d2);
        }
      }
    }
  }
}

void FreeSpaceGrid::compute_distances(const MapQueries& map, const Vec3& source_W) {
  sync(map);
  stats_.cells_settled = 0;
  // Cells that were known before the map changed are most likely needed again: re-evaluate them
  // in parallel rather than one by one during the search.
  stats_.cells_evaluated = stale_.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, stale_.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k) {
                        const std::uint32_t i = stale_[k];
                        cells_[i] = map.is_ball_free(center(i), config_.clearance_m)
                                        ? Cell::kFree
                                        : Cell::kBlocked;
                      }
                    });
  source_ = source_W;
  const std::size_t total = cells_.size();
  distance_.assign(total, kInf);
  settled_.assign(total, 0);
  heap_.clear();
  const auto cmp = std::greater<>();
  for_each_join(source_W, [&](std::uint32_t cell, double d2) {
    const double d = std::sqrt(d2);
    if (d < distance_[cell] && free(map, cell)) {
      distance_[cell] = d;
      heap_.emplace_back(d, cell);
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  });
  const auto& offsets = neighbour_offsets();
  const std::int64_t nx = n_[0], nxy = static_cast<std::int64_t>(n_[0]) * n_[1];
  const std::int64_t stride[3] = {1, nx, nxy};
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [d, cell] = heap_.back();
    heap_.pop_back();
    if (settled_[cell]) continue;
    settled_[cell] = 1;
    ++stats_.cells_settled;
    const int p[3] = {static_cast<int>(cell % nx), static_cast<int>((cell / nx) % n_[1]),
                      static_cast<int>(cell / nxy)};
    for (const Offset& o : offsets) {
      int q[3];
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        q[k] = p[k] + o.d[k];
        inside = inside && q[k] >= 0 && q[k] < n_[k];
      }
      if (!inside) continue;
      const std::int64_t next = q[0] + nx * q[1] + nxy * q[2];
      if (settled_[next]) continue;
      const double nd = d + o.length * config_.cell_m;
      if (!(nd < distance_[next]) || !free(map, next)) continue;
      // No corner cutting: every cell of the sub-cube between the two must be free.
      bool clear = true;
      for (int sub = (o.axes - 1) & o.axes; clear && sub != 0; sub = (sub - 1) & o.axes) {
        std::int64_t via = cell;
        for (int k = 0; k < 3; ++k) {
          if (sub & (1 << k)) via += o.d[k] * stride[k];
        }
        clear = free(map, via);
      }
      if (!clear) continue;
      distance_[next] = nd;
      heap_.emplace_back(nd, static_cast<std::uint32_t>(next));
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  }
}

double FreeSpaceGrid::path_length_to(const Vec3& p_W) const {
  if (distance_.empty()) return kInf;
  const double direct = (p_W - source_).norm();
  double best = direct <= config_.cell_m ? direct : kInf;
  for_each_join(p_W, [&](std::uint32_t cell, double d2) {
    if (distance_[cell] < best) best = std::min(best, distance_[cell] + std::sqrt(d2));
  });
  return best;
}

}  // namespace vantage::view_selection
