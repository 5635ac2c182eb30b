// The robot's own geometry in its camera's images: triangle meshes of a chain's links (for a
// simulator to render the robot, or a viewer to draw it), and the self-filter that drops the
// depth pixels a robot sees of itself, so that mapping never takes the arm for an obstacle.
//
// Frames: link poses T_W_L as SerialArm::link_poses gives them (index 0 the base link, i + 1 the
// link of movable joint i); meshes and spheres in the world frame. Units: metres.
// Thread safety: LinkMeshes is immutable after construction; filter_robot_pixels is reentrant.
#pragma once

#include <span>
#include <vector>

#include "vantage/common/camera.hpp"
#include "vantage/common/mesh.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/robot/serial_chain.hpp"

namespace vantage::robot {

// Tessellates one link shape in its link frame (closed, outward-facing).
TriangleMesh make_link_shape_mesh(const LinkShape& shape);

class LinkMeshes {
 public:
  // The visual shapes of every link (its collision shapes where it has no visual one).
  explicit LinkMeshes(const SerialChain& chain);

  // All links' triangles, indexing the vertices that vertices_at() writes.
  const std::vector<Triangle>& triangles() const { return triangles_; }
  std::size_t vertex_count() const { return vertices_L_.size(); }
  // World-frame vertices with the links at T_W_L (one pose per link: dof() + 1). `out` is
  // resized; no allocation once it has the size.
  void vertices_at(std::span<const Isometry3> T_W_L, std::vector<Vec3>& out) const;

 private:
  std::vector<Vec3> vertices_L_;  // in their link's frame
  std::vector<int> vertex_link_;  // link index of each vertex
  std::vector<Triangle> triangles_;
};

struct SelfFilterStats {
  std::size_t pixels_dropped = 0;
};

// Drops (sets to 0, "no reading") every depth pixel whose ray enters one of the robot's
// collision spheres no farther than the reading plus margin_m: the reading is of the robot, or
// of something the robot hides. Spheres that hold the camera's origin are skipped (a camera sees
// out of its own housing). `spheres` in the world frame, at the frame's configuration.
SelfFilterStats filter_robot_pixels(std::span<const CollisionSphere> spheres, double margin_m,
                                    DepthFrame& frame);

}  // namespace vantage::robot
