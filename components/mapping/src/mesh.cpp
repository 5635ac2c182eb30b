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

// Whether a cube has all eight corners' centres inside the bounds.
struct BoundsTest {
  VoxelIndex lo, hi;
  bool cube_inside(const VoxelIndex& v) const {
    return v.x >= lo.x && v.y >= lo.y && v.z >= lo.z && v.x + 1 <= hi.x && v.y + 1 <= hi.y &&
           v.z + 1 <= hi.z;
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
  std::vector<TriangleInfo> info;
  std::uint32_t global_base = 0;  // set while stitching
};

namespace {

struct PieceScratch {
  std::array<float, kG * kG * kG> val;
  std::array<const TsdfVoxel*, kG * kG * kG> vox;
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
  bool any_pos = false, any_neg = false;
  int g = 0;
  for (int z = 0; z < kG; ++z) {
    const int oz = (z >> 3) << 2, lz = z & 7;
    for (int y = 0; y < kG; ++y) {
      const int oy = (y >> 3) << 1, ly = y & 7;
      for (int x = 0; x < kG; ++x, ++g) {
        const TsdfBlock* blk = nb[oz | oy | (x >> 3)];
        const TsdfVoxel* v = blk ? &blk->voxels[(x & 7) + 8 * (ly + 8 * lz)] : nullptr;
        const float f = field_value(v, trunc);
        S.vox[g] = v;
        S.val[g] = f;
        any_neg |= f < 0.0f;
        any_pos |= f >= 0.0f;
      }
    }
  }
  if (!any_pos || !any_neg) return false;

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
    for (int cy = 0; cy < kBlockSide; ++cy)
      for (int cx = 0; cx < kBlockSide; ++cx) {
        const int base = cx + kG * (cy + kG * cz);
        int mask = 0;
        for (int c = 0; c < 8; ++c) mask |= (S.val[base + kCornerOffset[c]] < 0.0f) << c;
        if (mask == 0 || mask == 255) continue;
        const detail::McCase& mc = cases[mask];
        const VoxelIndex cube{B0.x + cx, B0.y + cy, B0.z + cz};
        const bool inside = bounds.cube_inside(cube);
        for (int t = 0; t < mc.triangle_count; ++t) {
          bool frontier = false;
          for (int k = 0; k < 3; ++k) {
            const detail::McEdge& e = edges[mc.triangles[t][k]];
            frontier |= !observed(S.vox[base + kCornerOffset[e.corner_a]]) ||
                        !observed(S.vox[base + kCornerOffset[e.corner_b]]);
          }
          if (frontier && !inside) continue;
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

BoundsTest bounds_test(const MapConfig& config) {
  BoundsTest t;
  voxel_range_in_bounds(config, t.lo, t.hi);
  return t;
}

bool same_grid(const MapConfig& a, const MapConfig& b) {
  return a.voxel_size_m == b.voxel_size_m && a.truncation_voxels == b.truncation_voxels &&
         a.bounds_m.min_m == b.bounds_m.min_m && a.bounds_m.max_m == b.bounds_m.max_m;
}

}  // namespace

IncrementalMesher::IncrementalMesher(int threads)
    : arena_(threads > 0 ? std::make_unique<tbb::task_arena>(threads)
                         : std::make_unique<tbb::task_arena>()) {}

IncrementalMesher::~IncrementalMesher() = default;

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
                 a.color == b.color && a.reserved == b.reserved;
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
    auto add_around = [&](const BlockIndex& c) {
      for (int o = 0; o < 8; ++o) set.insert(c - BlockIndex{o & 1, (o >> 1) & 1, (o >> 2) & 1});
    };
    if (everything) {
      pieces_.clear();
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
  const BoundsTest bounds = bounds_test(snapshot.config());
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
  for (std::size_t i = 0; i < work.size(); ++i) {
    if (built[i])
      pieces_[work[i]] = std::move(built[i]);
    else
      pieces_.erase(work[i]);
  }
  const auto t1 = Clock::now();

  // 3. Stitch: owned vertices in piece order, foreign references resolved in the neighbour.
  std::vector<Piece*> order;
  order.reserve(pieces_.size());
  for (auto& [index, piece] : pieces_) order.push_back(piece.get());
  std::sort(order.begin(), order.end(),
            [](const Piece* a, const Piece* b) { return block_less(a->block, b->block); });
  std::vector<std::size_t> tri_base(order.size() + 1, 0);
  std::uint32_t vertex_count = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i]->global_base = vertex_count;
    vertex_count += order[i]->owned_count;
    tri_base[i + 1] = tri_base[i] + order[i]->triangles.size();
  }
  mesh_.vertices_m.resize(vertex_count);
  mesh_.vertex_colors.resize(vertex_count);
  mesh_.triangles.resize(tri_base.back());
  mesh_.info.resize(tri_base.back());
  constexpr std::uint32_t kMissing = 0xFFFFFFFFu;
  std::vector<std::uint8_t> has_missing(order.size(), 0);
  arena_->execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, order.size(), 8),
        [&](const tbb::blocked_range<std::size_t>& r) {
          std::vector<std::uint32_t> remap;
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Piece& p = *order[i];
            std::copy(p.positions.begin(), p.positions.begin() + p.owned_count,
                      mesh_.vertices_m.begin() + p.global_base);
            std::copy(p.colors.begin(), p.colors.begin() + p.owned_count,
                      mesh_.vertex_colors.begin() + p.global_base);
            remap.resize(p.refs.size());
            for (std::uint32_t k = 0; k < p.owned_count; ++k) remap[k] = p.global_base + k;
            const Piece* nb = nullptr;
            int nb_bits = -1;
            for (std::size_t k = p.owned_count; k < p.refs.size(); ++k) {
              const int bits = p.refs[k] >> 11;
              const std::uint16_t local = p.refs[k] & 0x7FF;
              if (bits != nb_bits) {
                nb_bits = bits;
                auto it = pieces_.find(p.block + BlockIndex{bits & 1, (bits >> 1) & 1, bits >> 2});
                nb = it == pieces_.end() ? nullptr : it->second.get();
              }
              remap[k] = kMissing;
              if (nb) {
                auto end = nb->refs.begin() + nb->owned_count;
                auto it = std::lower_bound(nb->refs.begin(), end, local);
                if (it != end && *it == local)
                  remap[k] = nb->global_base + static_cast<std::uint32_t>(it - nb->refs.begin());
              }
              if (remap[k] == kMissing) has_missing[i] = 1;
            }
            for (std::size_t t = 0; t < p.triangles.size(); ++t) {
              auto& dst = mesh_.triangles[tri_base[i] + t];
              for (int k = 0; k < 3; ++k) {
                const std::uint16_t local = p.triangles[t][k];
                // Missing foreign vertices are encoded as kMissing - local for the fix-up pass.
                dst[k] = remap[local] == kMissing ? kMissing - local : remap[local];
              }
            }
            std::copy(p.info.begin(), p.info.end(), mesh_.info.begin() + tri_base[i]);
          }
        });
  });
  // A foreign vertex that its owner did not emit (its owner's triangles there were dropped at the
  // bounds): append it once, keyed by its global edge.
  std::unordered_map<std::uint64_t, std::uint32_t> extra;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (!has_missing[i]) continue;
    const Piece& p = *order[i];
    for (std::size_t t = 0; t < p.triangles.size(); ++t) {
      auto& dst = mesh_.triangles[tri_base[i] + t];
      for (int k = 0; k < 3; ++k) {
        if (dst[k] < vertex_count) continue;
        const std::uint16_t local = p.triangles[t][k];
        const std::uint16_t ref = p.refs[local];
        const int bits = ref >> 11;
        const int e = ref & 0x7FF;
        const int axis = e % 3, lin = e / 3;
        const VoxelIndex a{(p.block.x + (bits & 1)) * 8 + lin % 8,
                           (p.block.y + ((bits >> 1) & 1)) * 8 + (lin / 8) % 8,
                           (p.block.z + (bits >> 2)) * 8 + lin / 64};
        auto [it, inserted] = extra.try_emplace(
            edge_key(a, axis), static_cast<std::uint32_t>(mesh_.vertices_m.size()));
        if (inserted) {
          mesh_.vertices_m.push_back(p.positions[local]);
          mesh_.vertex_colors.push_back(p.colors[local]);
        }
        dst[k] = it->second;
      }
    }
  }
  const auto t2 = Clock::now();
  stats_.pieces = pieces_.size();
  stats_.remesh_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  stats_.stitch_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  previous_ = snapshot;
  has_previous_ = true;
}

// ---------------------------------------------------------------------------------------------
// Reference mesher: one pass over the cubes of the whole map with global voxel lookups and a hash
// map from edge key to vertex. Slow and simple, for checking the incremental mesher.

LabeledMesh mesh_whole_map(const MapSnapshot& snapshot) {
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
  const BoundsTest bounds = bounds_test(snapshot.config());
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
              frontier |= !observed(vox[e.corner_a]) || !observed(vox[e.corner_b]);
            }
            if (frontier && !bounds.cube_inside(cube)) continue;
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
