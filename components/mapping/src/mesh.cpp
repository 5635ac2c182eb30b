#include "vantage/mapping/mesh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <numeric>
#include <string>
#include <unordered_set>

#include "marching_cubes_table.hpp"
#include "mesh_common.hpp"

namespace vantage::mapping {

using detail::edge_color;
using detail::edge_key;
using detail::edge_vertex;
using detail::field_value;
using detail::frontier_edge;
using detail::observed;
using detail::triangle_info;

std::size_t LabeledMesh::count(TriangleLabel label) const {
  return static_cast<std::size_t>(std::count_if(
      info.begin(), info.end(), [&](const TriangleInfo& i) { return i.label == label; }));
}

namespace {

constexpr int kG = kBlockSide + 1;  // gathered voxels per axis (block + one neighbour layer)

// Corner offsets in the gathered 9^3 grid.
constexpr std::array<int, 8> kCornerOffset = {0,      1,          kG,          kG + 1,
                                              kG* kG, kG* kG + 1, kG* kG + kG, kG* kG + kG + 1};

std::array<std::array<int, 3>, 8> corner_deltas() {
  std::array<std::array<int, 3>, 8> d{};
  for (int c = 0; c < 8; ++c) d[c] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
  return d;
}

// Whether a cube may emit frontier: all eight corner centres inside the bounds, or, with
// frontier_on_bounds, at most one voxel layer of it outside (the cubes that straddle a face of
// the bounds, where the unseen voxels of a wall on the bounds lie).
struct BoundsTest {
  VoxelIndex lo, hi;
  int margin = 0;  // voxel layers outside the bounds that a frontier cube may reach
  bool cube_may_be_frontier(const VoxelIndex& v) const {
    return v.x >= lo.x - margin && v.y >= lo.y - margin && v.z >= lo.z - margin &&
           v.x + 1 <= hi.x + margin && v.y + 1 <= hi.y + margin && v.z + 1 <= hi.z + margin;
  }
};

}  // namespace

// One block's share of the mesh: the cubes whose minimum corner voxel lies in the block.
struct IncrementalMesher::Piece {
  BlockIndex block;
  // Per piece vertex: (neighbour offset bits << 11) | local edge id, sorted; the first
  // owned_count (offset 0) are the vertices this piece owns.
  std::vector<std::uint16_t> refs;
  std::uint32_t owned_count = 0;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb8> colors;
  std::vector<std::array<std::uint16_t, 3>> triangles;
  std::vector<TriangleInfo> info;  // until stitched into the mesh, which keeps them
  // Stitching state, kept between updates (written only by the mesher's stitch step):
  std::vector<std::uint32_t> tri_slot;  // mesh triangle index of each local triangle
  std::vector<std::uint32_t> vertex;    // mesh vertex index of each local vertex
  std::vector<std::uint64_t> orphans;   // edge keys of the orphan vertices this piece references
  bool missing = false;                 // some foreign vertex not owned by its neighbour piece
};

// Who owns each triangle and vertex of the assembled mesh, so that a replaced piece's entries
// can be removed and the mesh's last entries moved into the holes (their owners updated).
// An orphan vertex is one that a piece references in a neighbour piece that does not emit it
// (the neighbour's own triangles there were dropped at the bounds, or it has no piece): it is
// kept once per grid edge, shared by the pieces that reference it (reference counted).
struct IncrementalMesher::Stitcher {
  static constexpr std::uint64_t kFree = ~std::uint64_t{0};
  struct TriangleOwner {
    Piece* piece = nullptr;  // null: a hole
    std::uint32_t local = 0;
  };
  struct VertexOwner {
    Piece* piece = nullptr;     // null: an orphan (key = its edge key) or a hole (key = kFree)
    std::uint64_t key = kFree;  // the owner's local vertex when piece is set
  };
  struct Orphan {
    std::uint32_t slot = 0;  // mesh vertex index
    std::uint32_t refs = 0;  // pieces referencing it
    BlockIndex owner;        // the block holding the edge's minimum voxel
  };
  std::vector<TriangleOwner> triangle_owner;  // one per mesh triangle
  std::vector<VertexOwner> vertex_owner;      // one per mesh vertex
  std::unordered_map<std::uint64_t, Orphan> orphans;
  std::vector<std::uint32_t> vertex_holes;  // free vertex slots during one update

  void clear() {
    triangle_owner.clear();
    vertex_owner.clear();
    orphans.clear();
    vertex_holes.clear();
  }
};

namespace {

struct PieceScratch {
  std::array<float, kG * kG * kG> val;
  std::array<const TsdfVoxel*, kG * kG * kG> vox;
  // Per gathered row (y, z): bit x set when the field is negative at (x, y, z).
  std::array<std::uint16_t, kG * kG> neg_rows;
  std::array<std::int32_t, 8 << 11> slot;  // ref -> piece vertex, -1 = none
  std::vector<std::uint16_t> touched;
  std::vector<std::uint16_t> refs;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb8> colors;
  std::vector<std::array<std::uint16_t, 3>> triangles;
  std::vector<TriangleLabel> labels;
  std::vector<std::uint32_t> order, inverse;
  PieceScratch() { slot.fill(-1); }
};

// Builds the piece of block B. Returns false when the piece is empty (no triangles).
bool build_piece(const MapSnapshot& snap, const BlockIndex& B, IncrementalMesher::Piece& out,
                 PieceScratch& S, const BoundsTest& bounds) {
  const TsdfLayer& layer = snap.layer();
  const TsdfBlock* nb[8];
  bool any_block = false;
  for (int o = 0; o < 8; ++o) {
    nb[o] = layer.block(B + BlockIndex{o & 1, (o >> 1) & 1, (o >> 2) & 1});
    any_block |= nb[o] != nullptr;
  }
  if (!any_block) return false;
  const float trunc = snap.truncation_m();
  const float vs = snap.voxel_size_m();
  const bool unmeasured = snap.config().unmeasured_surfaces_are_frontier;
  constexpr std::uint16_t kAllNeg = (1u << kG) - 1;
  // Gather row by row: 8 voxels from one block (or none), the 9th from its +x neighbour.
  std::uint16_t rows_or = 0, rows_and = kAllNeg;
  for (int z = 0; z < kG; ++z) {
    const int oz = (z >> 3) << 2, lz = z & 7;
    for (int y = 0; y < kG; ++y) {
      const int oy = (y >> 3) << 1, ly = y & 7;
      const int g = kG * (y + kG * z);
      const int offset = 8 * (ly + 8 * lz);
      std::uint16_t bits = 0;
      if (const TsdfBlock* blk = nb[oz | oy]) {
        const TsdfVoxel* v = &blk->voxels[offset];
        for (int x = 0; x < kBlockSide; ++x) {
          const float f = v[x].weight > 0.0f ? v[x].sdf_m : -trunc;
          S.vox[g + x] = v + x;
          S.val[g + x] = f;
          bits |= static_cast<std::uint16_t>(f < 0.0f) << x;
        }
      } else {
        for (int x = 0; x < kBlockSide; ++x) {
          S.vox[g + x] = nullptr;
          S.val[g + x] = -trunc;
        }
        bits = (1u << kBlockSide) - 1;
      }
      const TsdfBlock* blk = nb[oz | oy | 1];
      const TsdfVoxel* v = blk ? &blk->voxels[offset] : nullptr;
      const float f = field_value(v, trunc);
      S.vox[g + kBlockSide] = v;
      S.val[g + kBlockSide] = f;
      bits |= static_cast<std::uint16_t>(f < 0.0f) << kBlockSide;
      S.neg_rows[y + kG * z] = bits;
      rows_or |= bits;
      rows_and &= bits;
    }
  }
  if (rows_or == 0 || rows_and == kAllNeg) return false;  // one sign everywhere: no crossing

  const auto& cases = detail::mc_cases();
  const auto& edges = detail::mc_edges();
  static const auto deltas = corner_deltas();
  S.refs.clear();
  S.positions.clear();
  S.colors.clear();
  S.triangles.clear();
  S.labels.clear();
  S.touched.clear();
  const VoxelIndex B0{B.x * 8, B.y * 8, B.z * 8};

  for (int cz = 0; cz < kBlockSide; ++cz)
    for (int cy = 0; cy < kBlockSide; ++cy) {
      // The four rows of corners of this row of cubes (dy, dz in {0, 1}).
      const unsigned r00 = S.neg_rows[cy + kG * cz], r10 = S.neg_rows[cy + 1 + kG * cz];
      const unsigned r01 = S.neg_rows[cy + kG * (cz + 1)];
      const unsigned r11 = S.neg_rows[cy + 1 + kG * (cz + 1)];
      if ((r00 | r10 | r01 | r11) == 0 || (r00 & r10 & r01 & r11) == kAllNeg) continue;
      for (int cx = 0; cx < kBlockSide; ++cx) {
        const int base = cx + kG * (cy + kG * cz);
        const int mask = static_cast<int>(((r00 >> cx) & 3u) | (((r10 >> cx) & 3u) << 2) |
                                          (((r01 >> cx) & 3u) << 4) | (((r11 >> cx) & 3u) << 6));
        if (mask == 0 || mask == 255) continue;
        const detail::McCase& mc = cases[mask];
        const VoxelIndex cube{B0.x + cx, B0.y + cy, B0.z + cz};
        const bool may_be_frontier = bounds.cube_may_be_frontier(cube);
        for (int t = 0; t < mc.triangle_count; ++t) {
          bool frontier = false;
          for (int k = 0; k < 3; ++k) {
            const detail::McEdge& e = edges[mc.triangles[t][k]];
            const int ga = base + kCornerOffset[e.corner_a];
            const int gb = base + kCornerOffset[e.corner_b];
            frontier |= frontier_edge(S.vox[ga], S.vox[gb], S.val[ga], unmeasured, [&](bool a) {
              const auto& d = deltas[a ? e.corner_a : e.corner_b];
              return snap.face_neighbour_has_front_band(
                  VoxelIndex{cube.x + d[0], cube.y + d[1], cube.z + d[2]});
            });
          }
          if (frontier && !may_be_frontier) continue;
          std::array<std::uint16_t, 3> tri;
          for (int k = 0; k < 3; ++k) {
            const detail::McEdge& e = edges[mc.triangles[t][k]];
            const auto& d = deltas[e.corner_a];
            const int lx = cx + d[0], ly = cy + d[1], lz = cz + d[2];
            const int bits = (lx >> 3) | ((ly >> 3) << 1) | ((lz >> 3) << 2);
            const int ref =
                (bits << 11) | ((((lz & 7) * 8 + (ly & 7)) * 8 + (lx & 7)) * 3 + e.axis);
            std::int32_t& s = S.slot[ref];
            if (s < 0) {
              s = static_cast<std::int32_t>(S.refs.size());
              S.touched.push_back(static_cast<std::uint16_t>(ref));
              S.refs.push_back(static_cast<std::uint16_t>(ref));
              const int ga = base + kCornerOffset[e.corner_a];
              const int gb = base + kCornerOffset[e.corner_b];
              S.positions.push_back(edge_vertex(VoxelIndex{B0.x + lx, B0.y + ly, B0.z + lz}, e.axis,
                                                S.val[ga], S.val[gb], vs));
              S.colors.push_back(edge_color(S.vox[ga], S.vox[gb], S.val[ga], S.val[gb]));
            }
            tri[k] = static_cast<std::uint16_t>(s);
          }
          S.triangles.push_back(tri);
          S.labels.push_back(frontier ? TriangleLabel::kFrontier : TriangleLabel::kSurface);
        }
      }
    }
  for (std::uint16_t r : S.touched) S.slot[r] = -1;
  if (S.triangles.empty()) return false;

  // Sort vertices by ref (owned first) and remap the triangles.
  const std::size_t n = S.refs.size();
  S.order.resize(n);
  std::iota(S.order.begin(), S.order.end(), 0u);
  std::sort(S.order.begin(), S.order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return S.refs[a] < S.refs[b]; });
  S.inverse.resize(n);
  out.block = B;
  out.refs.resize(n);
  out.positions.resize(n);
  out.colors.resize(n);
  out.owned_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t src = S.order[i];
    S.inverse[src] = static_cast<std::uint32_t>(i);
    out.refs[i] = S.refs[src];
    out.positions[i] = S.positions[src];
    out.colors[i] = S.colors[src];
    if (S.refs[src] < (1u << 11)) ++out.owned_count;
  }
  out.triangles.resize(S.triangles.size());
  out.info.resize(S.triangles.size());
  for (std::size_t t = 0; t < S.triangles.size(); ++t) {
    auto& tri = out.triangles[t];
    for (int k = 0; k < 3; ++k) tri[k] = static_cast<std::uint16_t>(S.inverse[S.triangles[t][k]]);
    out.info[t] = triangle_info(out.positions[tri[0]], out.positions[tri[1]], out.positions[tri[2]],
                                S.labels[t]);
  }
  return true;
}

bool block_less(const BlockIndex& a, const BlockIndex& b) {
  if (a.z != b.z) return a.z < b.z;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

BoundsTest bounds_test(const MapConfig& config, const MeshOptions& options) {
  BoundsTest t;
  voxel_range_in_bounds(config, t.lo, t.hi);
  t.margin = options.frontier_on_bounds ? 1 : 0;
  return t;
}

bool same_grid(const MapConfig& a, const MapConfig& b) {
  return a.voxel_size_m == b.voxel_size_m && a.truncation_voxels == b.truncation_voxels &&
         a.unmeasured_surfaces_are_frontier == b.unmeasured_surfaces_are_frontier &&
         a.bounds_m.min_m == b.bounds_m.min_m && a.bounds_m.max_m == b.bounds_m.max_m;
}

}  // namespace

IncrementalMesher::IncrementalMesher(int threads)
    : stitcher_(std::make_unique<Stitcher>()),
      arena_(threads > 0 ? std::make_unique<tbb::task_arena>(threads)
                         : std::make_unique<tbb::task_arena>()) {}

IncrementalMesher::~IncrementalMesher() = default;

void IncrementalMesher::set_options(const MeshOptions& options) {
  if (options.frontier_on_bounds == options_.frontier_on_bounds) return;
  options_ = options;
  has_previous_ = false;  // every piece's labels may change: the next update meshes everything
}

LabeledMesh IncrementalMesher::take_mesh() {
  LabeledMesh out = std::move(mesh_);
  mesh_ = LabeledMesh{};
  pieces_.clear();
  stitcher_->clear();
  has_previous_ = false;
  change_ = MeshChange{};
  return out;
}

const LabeledMesh& IncrementalMesher::update(const MapSnapshot& snapshot) {
  if (!has_previous_ || !same_grid(previous_.config(), snapshot.config())) {
    remesh(snapshot, {}, true);
  } else {
    // Blocks whose pointer changed, less those whose meshed field did not (e.g. only the
    // weights of free voxels grew): sdf, observed-ness and color decide the mesh.
    std::vector<BlockIndex> changed;
    snapshot.layer().for_each([&](const TsdfLayer::Entry& e) {
      const TsdfBlock* old = previous_.layer().block(e.index);
      if (old == e.block.get()) return;
      if (old) {
        bool same = true;
        for (int i = 0; i < kBlockVoxels && same; ++i) {
          const TsdfVoxel& a = old->voxels[i];
          const TsdfVoxel& b = e.block->voxels[i];
          same = (a.weight > 0.0f) == (b.weight > 0.0f) && a.sdf_m == b.sdf_m &&
                 a.color == b.color && a.flags == b.flags;
        }
        if (same) return;
      }
      changed.push_back(e.index);
    });
    remesh(snapshot, changed, false);
  }
  return mesh_;
}

const LabeledMesh& IncrementalMesher::update(const MapSnapshot& snapshot,
                                             std::span<const BlockIndex> changed) {
  const bool everything = !has_previous_ || !same_grid(previous_.config(), snapshot.config());
  remesh(snapshot, changed, everything);
  return mesh_;
}

void IncrementalMesher::remesh(const MapSnapshot& snapshot, std::span<const BlockIndex> changed,
                               bool everything) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  stats_ = {};
  // 1. Which pieces to recompute: those whose cubes touch a changed block.
  std::vector<BlockIndex> work;
  {
    std::unordered_set<BlockIndex, Index3Hash> set;
    // A piece reads the voxels of blocks B .. B+1; with unmeasured surfaces as frontier its labels
    // also read the face neighbours of those voxels, i.e. blocks B-1 .. B+1.
    const int reach = snapshot.config().unmeasured_surfaces_are_frontier ? 1 : 0;
    auto add_around = [&](const BlockIndex& c) {
      for (int dz = -reach; dz <= 1; ++dz)
        for (int dy = -reach; dy <= 1; ++dy)
          for (int dx = -reach; dx <= 1; ++dx) set.insert(c - BlockIndex{dx, dy, dz});
    };
    if (everything) {
      snapshot.layer().for_each([&](const TsdfLayer::Entry& e) { add_around(e.index); });
      stats_.changed_blocks = snapshot.block_count();
    } else {
      for (const BlockIndex& c : changed) add_around(c);
      stats_.changed_blocks = changed.size();
    }
    work.assign(set.begin(), set.end());
  }
  std::sort(work.begin(), work.end(), block_less);
  stats_.remeshed_pieces = work.size();

  // 2. Recompute them in parallel.
  std::vector<std::unique_ptr<Piece>> built(work.size());
  const BoundsTest bounds = bounds_test(snapshot.config(), options_);
  arena_->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), 2),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        thread_local std::unique_ptr<PieceScratch> scratch;
                        if (!scratch) scratch = std::make_unique<PieceScratch>();
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          auto piece = std::make_unique<Piece>();
                          if (build_piece(snapshot, work[i], *piece, *scratch, bounds))
                            built[i] = std::move(piece);
                        }
                      });
  });
  const auto t1 = Clock::now();

  // 3. Most pieces around a changed block come out as they were (only free-space weights moved,
  // or the change lay beyond their cubes): those stay in place, so that the mesh's consumers see
  // only the triangles that changed. A triangle's info follows from its vertices and label.
  if (!everything) {
    const auto same_as_before = [&](const BlockIndex& b, const Piece* now) {
      const auto it = pieces_.find(b);
      if (it == pieces_.end() || now == nullptr) return it == pieces_.end() && now == nullptr;
      const Piece& before = *it->second;
      if (before.refs != now->refs || before.owned_count != now->owned_count ||
          before.triangles != now->triangles || before.positions != now->positions ||
          before.colors != now->colors) {
        return false;
      }
      for (std::size_t t = 0; t < now->info.size(); ++t)
        if (mesh_.info[before.tri_slot[t]].label != now->info[t].label) return false;
      return true;
    };
    std::size_t kept = 0;
    for (std::size_t i = 0; i < work.size(); ++i) {
      if (same_as_before(work[i], built[i].get())) continue;
      work[kept] = work[i];
      built[kept] = std::move(built[i]);
      ++kept;
    }
    stats_.unchanged_pieces = work.size() - kept;
    work.resize(kept);
    built.resize(kept);
  }

  // 4. Patch the assembled mesh.
  stitch(work, built, everything);
  const auto t2 = Clock::now();
  stats_.pieces = pieces_.size();
  stats_.remesh_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  stats_.stitch_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  previous_ = snapshot;
  has_previous_ = true;
}

void IncrementalMesher::stitch(std::span<const BlockIndex> work,
                               std::vector<std::unique_ptr<Piece>>& built, bool everything) {
  Stitcher& st = *stitcher_;
  constexpr std::uint32_t kMissing = 0xFFFFFFFFu;
  change_.everything = everything;
  change_.previous_size = everything ? 0 : mesh_.triangles.size();
  change_.written.clear();
  if (everything) {
    pieces_.clear();
    st.clear();
    mesh_ = LabeledMesh{};
  }
  std::vector<std::uint32_t>& vertex_holes = st.vertex_holes;
  vertex_holes.clear();
  auto free_vertex = [&](std::uint32_t v) {
    st.vertex_owner[v] = Stitcher::VertexOwner{};
    vertex_holes.push_back(v);
  };
  auto release_orphans = [&](Piece& p) {
    for (std::uint64_t key : p.orphans) {
      auto it = st.orphans.find(key);
      if (--it->second.refs == 0) {
        free_vertex(it->second.slot);
        st.orphans.erase(it);
      }
    }
    p.orphans.clear();
  };
  auto find_piece = [&](const BlockIndex& b) -> Piece* {
    auto it = pieces_.find(b);
    return it == pieces_.end() ? nullptr : it->second.get();
  };
  // The pieces that may reference vertices owned by block b (b's piece included).
  auto add_referrers = [&](const BlockIndex& b, std::vector<Piece*>& out) {
    for (int o = 0; o < 8; ++o)
      if (Piece* q = find_piece(b - BlockIndex{o & 1, (o >> 1) & 1, (o >> 2) & 1}))
        out.push_back(q);
  };
  auto dedup = [](std::vector<Piece*>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };

  // a. Retire the old pieces (their triangles and owned vertices become holes), install the new.
  std::vector<std::uint32_t> tri_holes;
  std::vector<std::unique_ptr<Piece>> retired;
  std::vector<Piece*> fresh;
  fresh.reserve(work.size());
  for (std::size_t i = 0; i < work.size(); ++i) {
    auto it = pieces_.find(work[i]);
    if (it != pieces_.end()) {
      Piece& old = *it->second;
      for (std::uint32_t t : old.tri_slot) {
        st.triangle_owner[t].piece = nullptr;
        tri_holes.push_back(t);
      }
      for (std::uint32_t k = 0; k < old.owned_count; ++k) free_vertex(old.vertex[k]);
      release_orphans(old);
      retired.push_back(std::move(it->second));
      if (built[i]) {
        it->second = std::move(built[i]);
        fresh.push_back(it->second.get());
      } else {
        pieces_.erase(it);
      }
    } else if (built[i]) {
      Piece* p = built[i].get();
      pieces_.emplace(work[i], std::move(built[i]));
      fresh.push_back(p);
    }
  }

  // b. The pieces whose vertex references are resolved again: every piece that may reference a
  // vertex of a replaced piece. They first let go of their orphans (and take them again below).
  std::vector<Piece*> resolve;
  if (everything) {
    resolve = fresh;
  } else {
    for (const BlockIndex& b : work) add_referrers(b, resolve);
    dedup(resolve);
    for (Piece* p : resolve) release_orphans(*p);
  }

  // c. Triangle slots: fill the holes below the final size with the last triangles (moved), then
  // give the new pieces the remaining holes and append.
  {
    std::size_t fresh_triangles = 0;
    for (const Piece* p : fresh) fresh_triangles += p->triangles.size();
    const std::size_t size = mesh_.triangles.size();
    const std::size_t final_size = size - tri_holes.size() + fresh_triangles;
    // Holes at or past the final size vanish with the shrink (any order will do).
    tri_holes.erase(std::remove_if(tri_holes.begin(), tri_holes.end(),
                                   [&](std::uint32_t h) { return h >= final_size; }),
                    tri_holes.end());
    std::size_t next = 0;
    for (std::size_t from = final_size; from < size; ++from) {
      const Stitcher::TriangleOwner owner = st.triangle_owner[from];
      if (!owner.piece) continue;
      const std::uint32_t to = tri_holes[next++];
      mesh_.triangles[to] = mesh_.triangles[from];
      mesh_.info[to] = mesh_.info[from];
      st.triangle_owner[to] = owner;
      owner.piece->tri_slot[owner.local] = to;
      change_.written.push_back(to);
    }
    mesh_.triangles.resize(final_size);
    mesh_.info.resize(final_size);
    st.triangle_owner.resize(final_size);
    std::uint32_t append = static_cast<std::uint32_t>(std::min(size, final_size));
    for (Piece* p : fresh) {
      p->tri_slot.resize(p->triangles.size());
      for (std::uint32_t t = 0; t < p->triangles.size(); ++t) {
        const std::uint32_t slot = next < tri_holes.size() ? tri_holes[next++] : append++;
        p->tri_slot[t] = slot;
        st.triangle_owner[slot] = {p, t};
        if (!everything) change_.written.push_back(slot);
      }
    }
    std::sort(change_.written.begin(), change_.written.end());
  }

  // d. Vertex slots for the new pieces' owned vertices: holes first, then appended.
  {
    std::size_t owned = 0;
    for (const Piece* p : fresh) owned += p->owned_count;
    std::uint32_t append = static_cast<std::uint32_t>(mesh_.vertices_m.size());
    if (owned > vertex_holes.size()) {
      const std::size_t grown = mesh_.vertices_m.size() + owned - vertex_holes.size();
      mesh_.vertices_m.resize(grown);
      mesh_.vertex_colors.resize(grown);
      st.vertex_owner.resize(grown);
    }
    for (Piece* p : fresh) {
      p->vertex.assign(p->refs.size(), kMissing);
      for (std::uint32_t k = 0; k < p->owned_count; ++k) {
        std::uint32_t slot;
        if (!vertex_holes.empty()) {
          slot = vertex_holes.back();
          vertex_holes.pop_back();
        } else {
          slot = append++;
        }
        p->vertex[k] = slot;
        st.vertex_owner[slot] = {p, k};
      }
    }
  }

  // e. In parallel: the new pieces' vertices and triangle infos, then every piece to resolve:
  // foreign vertices looked up in the neighbour that owns them, triangles written.
  auto write_triangles = [&](const Piece& p) {
    for (std::size_t t = 0; t < p.triangles.size(); ++t) {
      const auto& tri = p.triangles[t];
      mesh_.triangles[p.tri_slot[t]] = {p.vertex[tri[0]], p.vertex[tri[1]], p.vertex[tri[2]]};
    }
  };
  arena_->execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fresh.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          Piece& p = *fresh[i];
                          for (std::uint32_t k = 0; k < p.owned_count; ++k) {
                            mesh_.vertices_m[p.vertex[k]] = p.positions[k];
                            mesh_.vertex_colors[p.vertex[k]] = p.colors[k];
                          }
                          for (std::size_t t = 0; t < p.info.size(); ++t)
                            mesh_.info[p.tri_slot[t]] = p.info[t];
                          // The mesh holds them from now on (moves carry them along).
                          std::vector<TriangleInfo>().swap(p.info);
                        }
                      });
    // Reads only the owned part of a neighbour's `vertex` (set above, not written here) and
    // writes only the foreign part of its own: no data race.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, resolve.size(), 16),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            Piece& p = *resolve[i];
            p.missing = false;
            const Piece* nb = nullptr;
            int nb_bits = -1;
            for (std::size_t k = p.owned_count; k < p.refs.size(); ++k) {
              const int bits = p.refs[k] >> 11;
              const std::uint16_t local = p.refs[k] & 0x7FF;
              if (bits != nb_bits) {
                nb_bits = bits;
                nb = find_piece(p.block + BlockIndex{bits & 1, (bits >> 1) & 1, bits >> 2});
              }
              p.vertex[k] = kMissing;
              if (nb) {
                auto end = nb->refs.begin() + nb->owned_count;
                auto it = std::lower_bound(nb->refs.begin(), end, local);
                if (it != end && *it == local) p.vertex[k] = nb->vertex[it - nb->refs.begin()];
              }
              p.missing |= p.vertex[k] == kMissing;
            }
            if (!p.missing) write_triangles(p);
          }
        });
  });

  // f. Orphans, serially (rare: near the bounds): one vertex per grid edge, shared.
  for (Piece* pp : resolve) {
    Piece& p = *pp;
    if (!p.missing) continue;
    for (std::size_t k = p.owned_count; k < p.refs.size(); ++k) {
      if (p.vertex[k] != kMissing) continue;
      const int bits = p.refs[k] >> 11;
      const int e = p.refs[k] & 0x7FF;
      const int axis = e % 3, lin = e / 3;
      const BlockIndex owner = p.block + BlockIndex{bits & 1, (bits >> 1) & 1, bits >> 2};
      const VoxelIndex a{owner.x * 8 + lin % 8, owner.y * 8 + (lin / 8) % 8,
                         owner.z * 8 + lin / 64};
      const std::uint64_t key = edge_key(a, axis);
      auto [it, inserted] = st.orphans.try_emplace(key);
      Stitcher::Orphan& orphan = it->second;
      if (inserted) {
        if (!vertex_holes.empty()) {
          orphan.slot = vertex_holes.back();
          vertex_holes.pop_back();
        } else {
          orphan.slot = static_cast<std::uint32_t>(mesh_.vertices_m.size());
          mesh_.vertices_m.emplace_back();
          mesh_.vertex_colors.emplace_back();
          st.vertex_owner.emplace_back();
        }
        orphan.owner = owner;
        mesh_.vertices_m[orphan.slot] = p.positions[k];
        mesh_.vertex_colors[orphan.slot] = p.colors[k];
        st.vertex_owner[orphan.slot] = {nullptr, key};
      }
      ++orphan.refs;
      p.orphans.push_back(key);
      p.vertex[k] = orphan.slot;
    }
    write_triangles(p);
  }

  // g. Vertex holes left (more removed than added): move the last vertices into them and fix the
  // references of the pieces that may use a moved vertex.
  if (!vertex_holes.empty()) {
    const std::size_t size = mesh_.vertices_m.size();
    const std::size_t final_size = size - vertex_holes.size();
    vertex_holes.erase(std::remove_if(vertex_holes.begin(), vertex_holes.end(),
                                      [&](std::uint32_t h) { return h >= final_size; }),
                       vertex_holes.end());
    std::vector<std::uint32_t> moved_to(size - final_size, kMissing);
    std::vector<Piece*> fix;
    std::size_t next = 0;
    for (std::size_t from = final_size; from < size; ++from) {
      const Stitcher::VertexOwner owner = st.vertex_owner[from];
      if (!owner.piece && owner.key == Stitcher::kFree) continue;
      const std::uint32_t to = vertex_holes[next++];
      mesh_.vertices_m[to] = mesh_.vertices_m[from];
      mesh_.vertex_colors[to] = mesh_.vertex_colors[from];
      st.vertex_owner[to] = owner;
      moved_to[from - final_size] = to;
      if (owner.piece) {
        owner.piece->vertex[owner.key] = to;
        add_referrers(owner.piece->block, fix);
      } else {
        Stitcher::Orphan& orphan = st.orphans.at(owner.key);
        orphan.slot = to;
        add_referrers(orphan.owner, fix);
      }
    }
    mesh_.vertices_m.resize(final_size);
    mesh_.vertex_colors.resize(final_size);
    st.vertex_owner.resize(final_size);
    dedup(fix);
    for (Piece* p : fix) {
      for (std::uint32_t& v : p->vertex)
        if (v >= final_size) v = moved_to[v - final_size];
      write_triangles(*p);
    }
    vertex_holes.clear();
  }
}

// ---------------------------------------------------------------------------------------------
// Reference mesher: one pass over the cubes of the whole map with global voxel lookups and a hash
// map from edge key to vertex. Slow and simple, for checking the incremental mesher.

LabeledMesh mesh_whole_map(const MapSnapshot& snapshot, const MeshOptions& options) {
  LabeledMesh mesh;
  std::unordered_set<BlockIndex, Index3Hash> owners;
  snapshot.layer().for_each([&](const TsdfLayer::Entry& e) {
    for (int o = 0; o < 8; ++o)
      owners.insert(e.index - BlockIndex{o & 1, (o >> 1) & 1, (o >> 2) & 1});
  });
  std::vector<BlockIndex> sorted(owners.begin(), owners.end());
  std::sort(sorted.begin(), sorted.end(), block_less);
  const auto& cases = detail::mc_cases();
  const auto& edges = detail::mc_edges();
  const auto deltas = corner_deltas();
  const float trunc = snapshot.truncation_m();
  const float vs = snapshot.voxel_size_m();
  const bool unmeasured = snapshot.config().unmeasured_surfaces_are_frontier;
  const BoundsTest bounds = bounds_test(snapshot.config(), options);
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of_edge;
  for (const BlockIndex& B : sorted) {
    for (int cz = 0; cz < kBlockSide; ++cz)
      for (int cy = 0; cy < kBlockSide; ++cy)
        for (int cx = 0; cx < kBlockSide; ++cx) {
          const VoxelIndex cube{B.x * 8 + cx, B.y * 8 + cy, B.z * 8 + cz};
          const TsdfVoxel* vox[8];
          float val[8];
          int mask = 0;
          for (int c = 0; c < 8; ++c) {
            vox[c] = snapshot.voxel(cube + VoxelIndex{deltas[c][0], deltas[c][1], deltas[c][2]});
            val[c] = field_value(vox[c], trunc);
            mask |= (val[c] < 0.0f) << c;
          }
          const detail::McCase& mc = cases[mask];
          for (int t = 0; t < mc.triangle_count; ++t) {
            bool frontier = false;
            for (int k = 0; k < 3; ++k) {
              const detail::McEdge& e = edges[mc.triangles[t][k]];
              frontier |= frontier_edge(
                  vox[e.corner_a], vox[e.corner_b], val[e.corner_a], unmeasured, [&](bool a) {
                    const auto& d = deltas[a ? e.corner_a : e.corner_b];
                    return snapshot.face_neighbour_has_front_band(
                        VoxelIndex{cube.x + d[0], cube.y + d[1], cube.z + d[2]});
                  });
            }
            if (frontier && !bounds.cube_may_be_frontier(cube)) continue;
            std::array<std::uint32_t, 3> tri;
            for (int k = 0; k < 3; ++k) {
              const detail::McEdge& e = edges[mc.triangles[t][k]];
              const auto& d = deltas[e.corner_a];
              const VoxelIndex a = cube + VoxelIndex{d[0], d[1], d[2]};
              auto [it, inserted] = vertex_of_edge.try_emplace(
                  edge_key(a, e.axis), static_cast<std::uint32_t>(mesh.vertices_m.size()));
              if (inserted) {
                mesh.vertices_m.push_back(
                    edge_vertex(a, e.axis, val[e.corner_a], val[e.corner_b], vs));
                mesh.vertex_colors.push_back(
                    edge_color(vox[e.corner_a], vox[e.corner_b], val[e.corner_a], val[e.corner_b]));
              }
              tri[k] = it->second;
            }
            mesh.triangles.push_back(tri);
            mesh.info.push_back(triangle_info(
                mesh.vertices_m[tri[0]], mesh.vertices_m[tri[1]], mesh.vertices_m[tri[2]],
                frontier ? TriangleLabel::kFrontier : TriangleLabel::kSurface));
          }
        }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------

void write_ply(const std::filesystem::path& path, const LabeledMesh& mesh) {
  std::string out;
  out += "ply\nformat binary_little_endian 1.0\ncomment vantage labeled map mesh\n";
  out += "element vertex " + std::to_string(mesh.vertices_m.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar int vertex_indices\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar label\n";
  out += "end_header\n";
  const std::size_t header = out.size();
  out.resize(header + mesh.vertices_m.size() * 15 + mesh.triangles.size() * 17);
  char* w = out.data() + header;
  auto put = [&](const void* src, std::size_t n) {
    std::memcpy(w, src, n);
    w += n;
  };
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    put(mesh.vertices_m[i].data(), 12);
    const Rgb8 c = i < mesh.vertex_colors.size() ? mesh.vertex_colors[i] : detail::kUncoloredGray;
    put(c.data(), 3);
  }
  const Eigen::Vector3f light = Eigen::Vector3f(0.3f, 0.5f, 0.8f).normalized();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint8_t three = 3;
    put(&three, 1);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t idx = static_cast<std::int32_t>(mesh.triangles[t][k]);
      put(&idx, 4);
    }
    const TriangleInfo& info = mesh.info[t];
    Rgb8 c = detail::kFrontierGreen;
    if (info.label == TriangleLabel::kSurface) {
      const float shade = 0.45f + 0.55f * std::abs(info.normal.dot(light));
      for (int k = 0; k < 3; ++k) {
        float sum = 0.0f;
        for (int j = 0; j < 3; ++j) sum += mesh.vertex_colors[mesh.triangles[t][j]][k];
        c[k] = static_cast<std::uint8_t>(std::min(255.0f, shade * sum / 3.0f));
      }
    }
    put(c.data(), 3);
    const std::uint8_t label = static_cast<std::uint8_t>(info.label);
    put(&label, 1);
  }
  write_file_atomically(path, out);
}

}  // namespace vantage::mapping
