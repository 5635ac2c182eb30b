// ObjectModelMap: the objects' own surface models, integrated from the pixels attributed to them
// (paper §3: each object hypothesis gets a model of its own, apart from the background).
//
// A TSDF map of the scene's grid that integrates, per frame, the attributed pixels, and near the
// objects only (the blocks round the objects' voxels and round the new pixels' points, so its
// memory follows the objects, not the room):
// - pixels whose change detection says something new stands there (the evaluated pixel nearest
//   them has evidence with p_added > 0.5), so an object's first views count before segmentation
//   has found it;
// - pixels whose measured point lies within attribution_voxels of the voxels of an object found
//   by the last segmentation (update_models), so its surface keeps growing where the background
//   never looked (no evidence either way) or the evidence of one frame is weak.
// The other pixels inside an object's image rectangle carve free space only (what is seen past
// the object tells where it is not, and shapes its silhouette); the rest are no reading.
// An object's model is the surface triangles of this map's mesh whose centroid lies within
// attribution_voxels of its voxels (the grid voxels of its map-mesh triangles' centroids): its
// shape comes from its own pixels, its extent from the segmentation. Where objects lie that
// close to each other, a triangle goes to the first in id order. Specks of per-pixel noise far
// from every object belong to none.
//
// Frames: world W, metres. Thread safety: used by one thread at a time (the object modeling
// component's).
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/mapping/tsdf_map.hpp"
#include "vantage/object_modeling/change_detection.hpp"
#include "vantage/object_modeling/object_segmentation.hpp"

namespace vantage::object_modeling {

struct ObjectModelConfig {
  // How far from an object's voxels (Chebyshev distance, voxels) a pixel's point or a model
  // triangle's centroid may lie and still be the object's. 0: in them. More takes in what the
  // object stands on (SIMENV2 at 5 cm: precision 0.87 with 1).
  int attribution_voxels = 0;
  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

class ObjectModelMap {
 public:
  // map_config: the grid of the map and the background (voxel size, truncation, bounds); the
  // model map integrates without color, on one thread. Throws std::invalid_argument for a bad
  // config.
  ObjectModelMap(mapping::MapConfig map_config, ObjectModelConfig config);

  // Integrates the frame's attributed pixels (see the file comment); `image` is the frame's
  // change image. Returns the number of pixels attributed. A frame whose depth image does not
  // match its intrinsics integrates nothing.
  std::size_t integrate(const DepthFrame& frame, const ChangeImage& image);

  // Takes the objects of a segmentation (their voxels from ObjectModel::map_mesh) as those that
  // the next frames' pixels are attributed to, re-meshes the model map where it changed, and
  // sets each object's mesh to its model (see the file comment).
  void update_models(std::vector<ObjectModel>& objects);

  const mapping::LabeledMesh& mesh() const { return mesher_.mesh(); }

 private:
  // An object's voxels, dilated by attribution_voxels, as a bitmap over their bounding box.
  struct VoxelMask {
    mapping::VoxelIndex lo, hi;  // inclusive
    std::vector<std::uint8_t> bits;
    bool contains(const mapping::VoxelIndex& v) const;
  };
  VoxelMask mask_of(const mapping::LabeledMesh& map_mesh) const;

  ObjectModelConfig config_;
  double voxel_size_m_;
  mapping::TsdfMap map_;
  mapping::IncrementalMesher mesher_;
  std::vector<VoxelMask> masks_;  // per object of the last update_models
  // Scratch of integrate(): the frame's readings that the model map takes, which of them only
  // carve free space, and the blocks it may update.
  DepthFrame attributed_;
  std::vector<std::uint8_t> free_only_;
  std::unordered_set<mapping::BlockIndex, mapping::Index3Hash> blocks_;
  std::vector<mapping::BlockIndex> block_list_;
};

}  // namespace vantage::object_modeling
