// What RViz-style viewers show of a run (docs/robot_io.md): the map mesh as a
// visualization_msgs/Marker TRIANGLE_LIST (surface in the map's colors, frontier green) on
// rt/vantage/map_marker, and the camera body's path as a nav_msgs/Path on rt/vantage/camera_path.
//
//  - MarkerWriter / PathWriter fill the messages (they point into the writer until its next fill).
//  - ViewerComponent ("viewer", vantage_controller): data-driven on the map snapshot and the
//    measured robot state; at most robot_io.viewer_rate_hz it meshes the newest snapshot (its
//    own incremental mesher) and publishes both, best-effort, keep-last 1.
// Thread safety: one thread per writer; the component on its executor thread.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/execution/execution.hpp"
#include "vantage/mapping/map_snapshot.hpp"
#include "vantage/mapping/mesh.hpp"
#include "vantage/robot_io/dds_io.hpp"
#include "vantage/robot_io/robot_io_config.hpp"
#include "vantage/robot_io/robot_link.hpp"
#include "vantage/robot_io/ros2_messages.hpp"
#include "vantage/runtime/component.hpp"

namespace vantage::robot_io {

using RosMarker = visualization_msgs_msg_dds__Marker_;
using RosPath = nav_msgs_msg_dds__Path_;

class MarkerWriter {
 public:
  // One TRIANGLE_LIST marker (ns "vantage_map", id 0, ADD, identity pose, scale 1): three
  // points per triangle, one color per point (frontier triangles green).
  void fill(const mapping::LabeledMesh& mesh, double stamp_s, std::string_view frame_id,
            RosMarker& out);

 private:
  std::string frame_id_, ns_ = "vantage_map", empty_;
  std::vector<geometry_msgs_msg_dds__Point_> points_;
  std::vector<std_msgs_msg_dds__ColorRGBA_> colors_;
};

class PathWriter {
 public:
  explicit PathWriter(std::size_t max_poses = 20000) : max_poses_(max_poses) {}
  // Appends a pose (the oldest go beyond max_poses).
  void add(double stamp_s, const Isometry3& T_W_B);
  void fill(double stamp_s, std::string_view frame_id, RosPath& out);
  std::size_t size() const { return poses_.size(); }

 private:
  std::size_t max_poses_;
  std::string frame_id_;
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses_;
};

class ViewerComponent final : public runtime::Component {
 public:
  // Writers on the link's participant for the topics of its config (viewer_rate_hz > 0).
  explicit ViewerComponent(std::shared_ptr<RobotLink> link);
  bool step(runtime::Context& context) override;

  runtime::InputPort<std::shared_ptr<const mapping::MapSnapshot>>& map =
      add_latest_input<std::shared_ptr<const mapping::MapSnapshot>>("map");
  runtime::InputPort<execution::RobotState>& robot_state =
      add_latest_input<execution::RobotState>("robot");

  std::uint64_t markers_sent() const { return markers_sent_; }

 private:
  std::shared_ptr<RobotLink> link_;
  double period_s_;
  dds_entity_t marker_writer_ = 0, path_writer_ = 0;
  mapping::IncrementalMesher mesher_{1};
  MarkerWriter marker_;
  PathWriter path_;
  RosMarker marker_msg_{};
  RosPath path_msg_{};
  std::shared_ptr<const mapping::MapSnapshot> snapshot_;
  std::uint64_t meshed_integrations_ = ~std::uint64_t{0};
  std::chrono::steady_clock::time_point last_sent_{};
  std::uint64_t markers_sent_ = 0;
};

}  // namespace vantage::robot_io
