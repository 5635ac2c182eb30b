#include "vantage/robot_io/viewer_messages.hpp"

#include <stdexcept>

namespace vantage::robot_io {

namespace {

// The string members of a message must not be null: "" where there is nothing to say.
char* c_str(std::string& s) {
  return s.data();
}

}  // namespace

void MarkerWriter::fill(const mapping::LabeledMesh& mesh, double stamp_s, std::string_view frame_id,
                        RosMarker& out) {
  frame_id_.assign(frame_id);
  const std::size_t n = 3 * mesh.triangles.size();
  points_.resize(n);
  colors_.resize(n);
  std::size_t k = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const bool frontier = mesh.info[t].label == mapping::TriangleLabel::kFrontier;
    for (std::uint32_t v : mesh.triangles[t]) {
      const Eigen::Vector3f& p = mesh.vertices_m[v];
      points_[k] = {p.x(), p.y(), p.z()};
      if (frontier) {
        colors_[k] = {0.0f, 1.0f, 0.0f, 1.0f};
      } else {
        const Rgb8& c = mesh.vertex_colors[v];
        colors_[k] = {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, 1.0f};
      }
      ++k;
    }
  }
  out = RosMarker{};
  out.header.stamp = to_ros_time(stamp_s);
  out.header.frame_id = c_str(frame_id_);
  out.ns = c_str(ns_);
  out.id = 0;
  out.type = visualization_msgs_msg_dds__Marker_Constants_TRIANGLE_LIST_;
  out.action = visualization_msgs_msg_dds__Marker_Constants_ADD_;
  out.pose.orientation.w = 1.0;
  out.scale = {1.0, 1.0, 1.0};
  out.color = {1.0f, 1.0f, 1.0f, 1.0f};
  out.frame_locked = false;
  out.points._buffer = points_.data();
  out.points._length = out.points._maximum = static_cast<std::uint32_t>(n);
  out.points._release = false;
  out.colors._buffer = colors_.data();
  out.colors._length = out.colors._maximum = static_cast<std::uint32_t>(n);
  out.colors._release = false;
  out.texture_resource = c_str(empty_);
  out.texture.header.frame_id = c_str(empty_);
  out.texture.format = c_str(empty_);
  out.text = c_str(empty_);
  out.mesh_resource = c_str(empty_);
  out.mesh_file.filename = c_str(empty_);
}

void PathWriter::add(double stamp_s, const Isometry3& T_W_B) {
  if (poses_.size() == max_poses_) poses_.erase(poses_.begin());
  geometry_msgs_msg_dds__PoseStamped_ p{};
  p.header.stamp = to_ros_time(stamp_s);
  p.pose = to_ros_pose(T_W_B);
  poses_.push_back(p);
}

void PathWriter::fill(double stamp_s, std::string_view frame_id, RosPath& out) {
  frame_id_.assign(frame_id);
  for (geometry_msgs_msg_dds__PoseStamped_& p : poses_) p.header.frame_id = c_str(frame_id_);
  out = RosPath{};
  out.header.stamp = to_ros_time(stamp_s);
  out.header.frame_id = c_str(frame_id_);
  out.poses._buffer = poses_.data();
  out.poses._length = out.poses._maximum = static_cast<std::uint32_t>(poses_.size());
  out.poses._release = false;
}

ViewerComponent::ViewerComponent(std::shared_ptr<RobotLink> link)
    : link_(std::move(link)), period_s_(0.0) {
  const RobotIoConfig& io = link_->config().io;
  RobotIoParticipant& participant = link_->participant();
  if (!(io.viewer_rate_hz > 0.0))
    throw std::invalid_argument("viewer: robot_io.viewer_rate_hz must be > 0");
  period_s_ = 1.0 / io.viewer_rate_hz;
  marker_writer_ = participant.make_writer(
      io.marker_topic, visualization_msgs_msg_dds__Marker__desc, Delivery::kBestEffort);
  path_writer_ =
      participant.make_writer(io.path_topic, nav_msgs_msg_dds__Path__desc, Delivery::kBestEffort);
}

bool ViewerComponent::step(runtime::Context& context) {
  bool work = false;
  if (auto v = map.read(); v.value != nullptr && v.is_new && *v.value) {
    snapshot_ = *v.value;
    work = true;
  }
  if (auto v = robot_state.read(); v.value != nullptr && v.is_new) {
    path_.add(link_->to_ros_s(v.value->stamp_s),
              link_->robot().camera_body_pose(v.value->configuration));
    work = true;
  }
  const auto now = std::chrono::steady_clock::now();
  if (snapshot_ == nullptr || std::chrono::duration<double>(now - last_sent_).count() < period_s_)
    return work;
  last_sent_ = now;
  const std::string& frame = link_->config().io.world_frame;
  if (snapshot_->integration_count() != meshed_integrations_) {
    meshed_integrations_ = snapshot_->integration_count();
    marker_.fill(mesher_.update(*snapshot_), link_->to_ros_s(snapshot_->stamp_s()), frame,
                 marker_msg_);
    (void)dds_write(marker_writer_, &marker_msg_);
    ++markers_sent_;
  }
  if (path_.size() > 0) {
    path_.fill(link_->to_ros_s(context.now_s()), frame, path_msg_);
    (void)dds_write(path_writer_, &path_msg_);
  }
  return true;
}

}  // namespace vantage::robot_io
