// The labeled mesh of a map: one indexed triangle mesh by marching cubes in which every triangle
// is either `surface` (the zero crossing of the signed distance among observed voxels) or
// `frontier` (the boundary between observed free space and unseen space).
//
// The scalar field meshed is f = sdf for observed voxels (free voxels carry +truncation) and
// f = -truncation for unseen voxels; the mesh is f's zero level set with the positive side (free
// space) in front. A mesh edge crossing between two observed voxels is a surface crossing; one
// with an unseen end is a frontier crossing. A triangle is `frontier` when any of its three
// vertices lies on a frontier crossing, else `surface`. Consequences:
// - surface and frontier triangles share the vertices where they meet (one mesh, one vertex per
//   grid edge: vertex identity is the edge's key in global voxel coordinates);
// - every triangle is counter-clockwise seen from the side its normal points to, and normals point
//   into free space (surface normals away from the surface, frontier normals out of the unseen);
// - a closed surface observed all around from inside gives no frontier and is watertight.
// Frontier triangles of cubes that have a corner voxel outside the (unpadded) bounds are not
// emitted: the bounds' faces are not frontier, unless MeshOptions::frontier_on_bounds (walls on
// the bounds that no ray hit). Face ambiguities are resolved the same way in
// every cube (negative corners are separated), so the mesh has no cracks.
//
// Thread safety: LabeledMesh is a plain value. mesh_whole_map is reentrant. An IncrementalMesher is
// used by one thread at a time.
#pragma once

#include <tbb/task_arena.h>
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "vantage/common/file_io.hpp"
#include "vantage/mapping/map_snapshot.hpp"

namespace vantage::mapping {

enum class TriangleLabel : std::uint8_t { kSurface = 0, kFrontier = 1 };

struct TriangleInfo {
  Eigen::Vector3f centroid_m = Eigen::Vector3f::Zero();  // world frame
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();      // unit, into free space; 0 if degenerate
  float area_m2 = 0.0f;
  TriangleLabel label = TriangleLabel::kSurface;
};

struct LabeledMesh {
  std::vector<Eigen::Vector3f> vertices_m;  // world frame
  // Interpolated voxel color on surface crossings (a neutral gray where no color was observed);
  // green (0, 255, 0) on frontier crossings.
  std::vector<Rgb8> vertex_colors;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // CCW seen from the normal's side
  std::vector<TriangleInfo> info;                       // one per triangle

  std::size_t size() const { return triangles.size(); }
  std::size_t count(TriangleLabel label) const;
};

struct MeshOptions {
  // Also emit the frontier of the cubes that straddle a face of the bounds (one voxel layer
  // outside). Rooms have their walls on the bounds: a wall patch whose free side was carved by
  // rays grazing it toward the next wall of a corner, but that no ray hit, keeps its unseen
  // voxels in that layer, and without this it is neither surface nor frontier. Off by default:
  // such strips line every corner while the room is being explored (more view targets, each
  // seen in passing); view selection turns it on before it ends a run.
  bool frontier_on_bounds = false;
};

// The reference mesher: meshes every block of the snapshot from scratch.
LabeledMesh mesh_whole_map(const MapSnapshot& snapshot, const MeshOptions& options = {});

struct MeshUpdateStats {
  std::size_t changed_blocks = 0;    // map blocks that changed since the last update
  std::size_t remeshed_pieces = 0;   // per-block mesh pieces recomputed
  std::size_t unchanged_pieces = 0;  // of those, the ones that came out as before (kept)
  std::size_t pieces = 0;            // pieces in the mesh
  double remesh_ms = 0.0;            // recomputing pieces
  double stitch_ms = 0.0;            // assembling the one indexed mesh
};

// Which triangles of IncrementalMesher::mesh() the last update wrote, for consumers that keep
// their own index of the mesh (view targets) and follow it with work proportional to the change.
// A triangle's info (centroid, normal, area, label) changes only where its slot is written:
// slots below the new size that are not listed hold what they held before (their vertex indices
// may have been renumbered), slots at or past it are gone.
struct MeshChange {
  bool everything = true;              // the mesh was rebuilt: every slot is new
  std::size_t previous_size = 0;       // triangles before the update
  std::vector<std::uint32_t> written;  // slots whose triangle is new or was moved there, sorted
};

// Keeps one mesh piece per block (the marching cubes whose minimum corner lies in the block) and
// re-meshes only the pieces that a changed block touches (the block and its neighbours at
// offsets in {-1, 0}^3), then patches the one indexed mesh with shared vertices in place: the
// triangles and owned vertices of the replaced pieces are removed (the holes are filled by moving
// the mesh's last entries into them, so the arrays stay dense), the new pieces' are added, and
// the vertex references of the re-meshed pieces and of their neighbours are resolved again. The
// cost of an update is proportional to what changed, not to the size of the mesh.
// The result is the same mesh as mesh_whole_map: the same triangles (vertex positions, winding,
// label, info) and the same shared vertices, up to the order of triangles and vertices. The very
// first update (and one after a grid change) emits the pieces in block order, as mesh_whole_map;
// later updates put new triangles wherever holes are.
class IncrementalMesher {
 public:
  // threads: 0 = TBB's default.
  explicit IncrementalMesher(int threads = 0);
  ~IncrementalMesher();
  IncrementalMesher(const IncrementalMesher&) = delete;
  IncrementalMesher& operator=(const IncrementalMesher&) = delete;

  // Re-meshes what changed since the snapshot given to the previous call (blocks compared by
  // pointer identity; everything on the first call or when the map config differs).
  const LabeledMesh& update(const MapSnapshot& snapshot);
  // Same, with the changed blocks given (e.g. TsdfMap::take_dirty(MapConsumer::kMesh)).
  const LabeledMesh& update(const MapSnapshot& snapshot, std::span<const BlockIndex> changed);

  const LabeledMesh& mesh() const { return mesh_; }
  const MeshUpdateStats& last_stats() const { return stats_; }
  const MeshChange& last_change() const { return change_; }
  // Moves the mesh out (a run's final mesh, without a copy); the next update re-meshes everything.
  LabeledMesh take_mesh();
  // A change of options re-meshes everything at the next update.
  void set_options(const MeshOptions& options);
  const MeshOptions& options() const { return options_; }

  struct Piece;

 private:
  struct Stitcher;
  void remesh(const MapSnapshot& snapshot, std::span<const BlockIndex> changed, bool everything);
  void stitch(std::span<const BlockIndex> work, std::vector<std::unique_ptr<Piece>>& built,
              bool everything);

  std::unordered_map<BlockIndex, std::unique_ptr<Piece>, Index3Hash> pieces_;
  std::unique_ptr<Stitcher> stitcher_;  // who owns each mesh triangle and vertex
  MapSnapshot previous_;
  bool has_previous_ = false;
  MeshOptions options_;
  LabeledMesh mesh_;
  MeshUpdateStats stats_;
  MeshChange change_;
  std::unique_ptr<tbb::task_arena> arena_;
};

// Binary little-endian PLY: vertices (float x y z, uchar red green blue), faces (vertex_indices,
// uchar red green blue: frontier green, surface its vertex colors shaded by the normal; uchar
// label: 0 surface, 1 frontier). Written atomically; throws std::runtime_error naming the path.
void write_ply(const std::filesystem::path& path, const LabeledMesh& mesh);

}  // namespace vantage::mapping
