// Frontier view targets (paper §6): the centroid and normal of frontier triangles, subsampled
// with a minimum spacing so that a room-sized map's 10^5..10^6 frontier triangles become a few
// thousand candidates. Thread safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "vantage/common/geometry.hpp"
#include "vantage/mapping/mesh.hpp"

namespace vantage::view_selection {

// One frontier triangle as view selection sees it (extracted from the labeled mesh).
struct FrontierTriangle {
  Vec3 centroid_W = Vec3::Zero();
  Vec3 normal_W = Vec3::UnitZ();  // unit, pointing into known-free space
  double area_m2 = 0.0;
  std::uint32_t triangle = 0;  // its index in the labeled mesh it came from
};

// A candidate view target: a representative frontier triangle of a spacing cell.
struct ViewTarget {
  Vec3 position_W = Vec3::Zero();
  Vec3 normal_W = Vec3::UnitZ();  // unit, into free space
  double frontier_area_m2 = 0.0;  // total frontier area of the cell it represents
  std::uint32_t id = 0;           // index in the target list (stable for one update)
  std::uint32_t triangle = 0;     // the representative triangle's index in the labeled mesh
};

// The frontier triangles of a labeled mesh as view selection sees them (what the component
// extracts after each re-mesh): `out` is cleared and refilled with every frontier triangle that
// has a normal (degenerate ones give no direction to view from). Returns the number of
// frontier-labeled triangles, degenerate ones included.
std::size_t extract_frontier_triangles(const mapping::LabeledMesh& mesh,
                                       std::vector<FrontierTriangle>& out);

// Groups triangles into cubic cells of edge `min_spacing_m` and keeps, per cell, the triangle
// closest to the cell's area-weighted centroid, with the cell's summed area and mean normal
// direction. Deterministic: the output is sorted by cell index, independent of the order of
// `triangles`. Cells whose total area is below `min_area_m2` are dropped (mesh specks).
std::vector<ViewTarget> extract_view_targets(std::span<const FrontierTriangle> triangles,
                                             double min_spacing_m, double min_area_m2 = 0.0);

// The spacing cell of a point (extract_view_targets' and ViewTargetIndex's subsampling): integer
// coordinates floor(p / spacing), ordered and hashed.
struct TargetCell {
  std::int64_t x = 0, y = 0, z = 0;
  static TargetCell of(const Vec3& p_W, double inv_spacing);
  friend bool operator==(const TargetCell&, const TargetCell&) = default;
  friend auto operator<=>(const TargetCell&, const TargetCell&) = default;
};
struct TargetCellHash {
  std::size_t operator()(const TargetCell& c) const;
};

// The view targets of an IncrementalMesher's mesh kept up to date from its MeshChange: the
// triangles of the written and removed slots leave or join their spacing cells, and only the
// cells they touch are computed again. targets() is what extract_view_targets would give for
// extract_frontier_triangles(mesh) (the same targets in the same order), at a cost that follows
// the change instead of the frontier's size (10^6 triangles in an apartment at 2 cm).
// Thread safety: one thread updates an instance; targets() may be read between updates.
class ViewTargetIndex {
 public:
  // Throws std::invalid_argument for a spacing <= 0 or an area < 0.
  ViewTargetIndex(double min_spacing_m, double min_area_m2 = 0.0);

  // Brings the index to `mesh`, which `change` led to from the mesh of the previous call; when
  // `change` rebuilt everything, or does not start from that mesh's size, indexes it anew.
  void update(const mapping::LabeledMesh& mesh, const mapping::MeshChange& change);
  // Indexes `mesh` from scratch.
  void rebuild(const mapping::LabeledMesh& mesh);

  const std::vector<ViewTarget>& targets() const { return targets_; }
  std::size_t frontier_labels() const { return frontier_labels_; }  // degenerate ones included
  std::size_t frontier_triangles() const { return frontier_triangles_; }  // with a normal
  std::size_t cells_recomputed() const { return cells_recomputed_; }      // by the last update

 private:
  struct CellState {
    TargetCell cell;
    std::vector<std::uint32_t> members;  // mesh triangle slots
    bool dirty = false;
    bool has_target = false;
    ViewTarget target;
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  void add_slot(const mapping::LabeledMesh& mesh, std::uint32_t slot);
  void remove_slot(std::uint32_t slot);
  void mark_dirty(std::uint32_t cell_id);
  void recompute_dirty(const mapping::LabeledMesh& mesh);

  double inv_spacing_ = 0.0;
  double min_area_m2_ = 0.0;
  std::vector<std::uint32_t> slot_cell_;     // per mesh slot: its cell's id, kNone if none
  std::vector<std::uint32_t> slot_pos_;      // per mesh slot: its place in the cell's members
  std::vector<std::uint8_t> slot_frontier_;  // per mesh slot: labeled frontier
  std::vector<CellState> cells_;             // by id; empty members: a free id
  std::vector<std::uint32_t> free_ids_;
  std::unordered_map<TargetCell, std::uint32_t, TargetCellHash> cell_ids_;
  std::vector<std::uint32_t> dirty_;
  std::vector<FrontierTriangle> scratch_;
  std::vector<ViewTarget> targets_;
  std::size_t frontier_labels_ = 0;
  std::size_t frontier_triangles_ = 0;
  std::size_t cells_recomputed_ = 0;
};

}  // namespace vantage::view_selection
