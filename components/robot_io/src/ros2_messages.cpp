#include "vantage/robot_io/ros2_messages.hpp"

#include "vantage/common/input_error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vantage::robot_io {

namespace {

// A sequence pointing at `n` elements of storage this side owns (never freed by DDS).
template <class Sequence, class T>
void point_at(Sequence& seq, T* data, std::size_t n) {
  seq._maximum = static_cast<std::uint32_t>(n);
  seq._length = static_cast<std::uint32_t>(n);
  seq._buffer = n > 0 ? data : nullptr;
  seq._release = false;
}

// idlc's strings are char*; dds_write only reads through them.
char* chars(std::string& s) {
  return s.data();
}

std::string_view view(const char* s) {
  return s != nullptr ? std::string_view(s) : std::string_view();
}

// A rejection's message: one line whatever the message held (its strings come off the wire).
template <class... Parts>
std::string line(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return one_line(out.str());
}

bool close_relative(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

// Times of consecutive waypoints: finite, >= 0 and increasing.
std::string check_time(double t, double previous, std::size_t i) {
  if (!std::isfinite(t) || t < 0.0)
    return line("point ", i, ": time_from_start ", t, " s (expected finite, >= 0)");
  if (i > 0 && !(t > previous))
    return line("point ", i, ": time_from_start ", t, " s (expected after point ", i - 1, "'s ",
                previous, " s)");
  return {};
}

}  // namespace

RosTime to_ros_time(double stamp_s) {
  if (!std::isfinite(stamp_s) || stamp_s < 0.0 ||
      stamp_s >= static_cast<double>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument(line("ROS time: ", stamp_s, " s (expected finite, in [0, 2^31))"));
  double whole = std::floor(stamp_s);
  auto nanosec = static_cast<std::uint32_t>(std::llround((stamp_s - whole) * 1e9));
  if (nanosec >= 1000000000u) {  // rounded up to the next second
    whole += 1.0;
    nanosec = 0;
  }
  return {static_cast<std::int32_t>(whole), nanosec};
}

RosDuration to_ros_duration(double duration_s) {
  const RosTime t = to_ros_time(duration_s);
  return {t.sec, t.nanosec};
}

std::string decode_time(const RosTime& t, double& stamp_s) {
  if (t.sec < 0) return line("stamp: sec ", t.sec, " (expected >= 0)");
  if (t.nanosec >= 1000000000u) return line("stamp: nanosec ", t.nanosec, " (expected < 1e9)");
  stamp_s = static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
  return {};
}

double to_seconds(const RosDuration& d) {
  return static_cast<double>(d.sec) + 1e-9 * static_cast<double>(d.nanosec);
}

RosPose to_ros_pose(const Isometry3& T_W_X) {
  const Quat q(T_W_X.linear());
  const Vec3 p = T_W_X.translation();
  RosPose out{};
  out.position = {p.x(), p.y(), p.z()};
  out.orientation = {q.x(), q.y(), q.z(), q.w()};
  return out;
}

std::string decode_pose(const RosPose& pose, Isometry3& T_W_X) {
  const Vec3 p(pose.position.x, pose.position.y, pose.position.z);
  const Quat q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  if (!p.allFinite()) return "pose: position not finite";
  if (!q.coeffs().allFinite()) return "pose: orientation not finite";
  if (std::abs(q.norm() - 1.0) > 1e-3)
    return line("pose: orientation quaternion of norm ", q.norm(), " (expected 1)");
  T_W_X = Isometry3::Identity();
  T_W_X.linear() = q.normalized().toRotationMatrix();
  T_W_X.translation() = p;
  return {};
}

void DepthImageWriter::fill(const DepthFrame& frame, std::string_view frame_id, RosImage& image,
                            RosCameraInfo& info) {
  const CameraIntrinsics& K = frame.intrinsics;
  if (frame.depth_m.size() != K.pixel_count())
    throw std::invalid_argument(line("depth image: ", frame.depth_m.size(), " pixels for a ",
                                     K.width_px, " x ", K.height_px, " camera"));
  frame_id_.assign(frame_id);
  data_.resize(frame.depth_m.size() * sizeof(float));
  // REP 118: no reading is NaN (Vantage's frames hold 0).
  constexpr float kNoReading = std::numeric_limits<float>::quiet_NaN();
  auto* out = reinterpret_cast<float*>(data_.data());
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    const float z = frame.depth_m[i];
    out[i] = z > 0.0f ? z : kNoReading;
  }
  image = {};
  image.header.stamp = to_ros_time(frame.stamp_s);
  image.header.frame_id = chars(frame_id_);
  image.height = static_cast<std::uint32_t>(K.height_px);
  image.width = static_cast<std::uint32_t>(K.width_px);
  image.encoding = chars(encoding_);
  image.is_bigendian = std::endian::native == std::endian::big ? 1 : 0;
  image.step = static_cast<std::uint32_t>(K.width_px * sizeof(float));
  point_at(image.data, data_.data(), data_.size());

  info = {};
  info.header = image.header;
  info.height = image.height;
  info.width = image.width;
  info.distortion_model = chars(distortion_model_);
  distortion_.assign(5, 0.0);  // the simulated camera is an ideal pinhole
  point_at(info.d, distortion_.data(), distortion_.size());
  const double k[9] = {K.fx_px, 0.0, K.cx_px, 0.0, K.fy_px, K.cy_px, 0.0, 0.0, 1.0};
  const double r[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  const double p[12] = {K.fx_px, 0.0, K.cx_px, 0.0, 0.0, K.fy_px, K.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
  std::copy(std::begin(k), std::end(k), info.k);
  std::copy(std::begin(r), std::end(r), info.r);
  std::copy(std::begin(p), std::end(p), info.p);
}

std::string decode_depth_image(const RosImage& image, const RosCameraInfo& info,
                               const CameraIntrinsics& expected, DepthFrame& out) {
  const std::string_view encoding = view(image.encoding);
  std::size_t bytes_per_pixel = 0;
  if (encoding == "32FC1") {
    bytes_per_pixel = 4;
  } else if (encoding == "16UC1") {
    bytes_per_pixel = 2;
  } else {
    return line("depth image: encoding '", encoding, "' (expected 32FC1 or 16UC1)");
  }
  const auto width = static_cast<int>(image.width), height = static_cast<int>(image.height);
  if (width != expected.width_px || height != expected.height_px)
    return line("depth image: ", image.width, " x ", image.height, " (expected the camera's ",
                expected.width_px, " x ", expected.height_px, ")");
  if (info.width != image.width || info.height != image.height)
    return line("camera info: ", info.width, " x ", info.height, " for a ", image.width, " x ",
                image.height, " depth image");
  if (image.step < image.width * bytes_per_pixel)
    return line("depth image: step ", image.step,
                " bytes (expected >= ", image.width * bytes_per_pixel, ")");
  if (static_cast<std::size_t>(image.data._length) !=
      static_cast<std::size_t>(image.step) * image.height)
    return line("depth image: ", image.data._length, " bytes of data (expected step x height = ",
                static_cast<std::size_t>(image.step) * image.height, ")");
  for (double v : info.k) {
    if (!std::isfinite(v)) return "camera info: K not finite";
  }
  const double fx = info.k[0], fy = info.k[4], cx = info.k[2], cy = info.k[5];
  if (!close_relative(fx, expected.fx_px) || !close_relative(fy, expected.fy_px) ||
      !close_relative(cx, expected.cx_px) || !close_relative(cy, expected.cy_px))
    return line("camera info: K (fx ", fx, ", fy ", fy, ", cx ", cx, ", cy ", cy,
                ") is not the configured camera's (fx ", expected.fx_px, ", fy ", expected.fy_px,
                ", cx ", expected.cx_px, ", cy ", expected.cy_px, ")");
  double stamp_s = 0.0;
  if (std::string e = decode_time(image.header.stamp, stamp_s); !e.empty())
    return "depth image: " + e;

  const bool swap = (image.is_bigendian != 0) != (std::endian::native == std::endian::big);
  // Decoded into this thread's scratch, then swapped with the frame's buffer: a frame reused at
  // the same size (the controller's pool) costs no allocation, and a bad image leaves it alone.
  thread_local std::vector<float> depth;
  depth.resize(static_cast<std::size_t>(width) * height);
  const std::uint8_t* data = image.data._buffer;
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* row = data + static_cast<std::size_t>(v) * image.step;
    for (int u = 0; u < width; ++u) {
      float z = 0.0f;
      if (bytes_per_pixel == 4) {
        std::uint32_t bits;
        std::memcpy(&bits, row + 4 * u, 4);
        if (swap) bits = __builtin_bswap32(bits);
        z = std::bit_cast<float>(bits);
        if (std::isnan(z) || std::isinf(z)) {
          z = 0.0f;  // REP 118: no reading (NaN), too near (-Inf) or too far (+Inf)
        } else if (z <= 0.0f) {
          return line("depth image: depth ", z, " m at pixel (", u, ", ", v,
                      ") (expected > 0, or NaN/Inf for no reading)");
        }
      } else {
        std::uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        if (swap) mm = __builtin_bswap16(mm);
        z = static_cast<float>(mm) / 1000.0f;  // correctly rounded; 0: no reading
      }
      depth[static_cast<std::size_t>(v) * width + u] = z;
    }
  }
  out.intrinsics = expected;
  out.stamp_s = stamp_s;
  out.depth_m.swap(depth);
  out.color.clear();
  out.object_id.clear();
  return {};
}

void MultiDofTrajectoryWriter::fill(double stamp_s, std::string_view frame_id,
                                    std::string_view joint_name,
                                    const std::vector<PoseWaypoint>& waypoints,
                                    RosMultiDofTrajectory& out) {
  frame_id_.assign(frame_id);
  joint_name_.assign(joint_name);
  joint_name_ptr_ = chars(joint_name_);
  transforms_.resize(waypoints.size());
  points_.resize(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const RosPose p = to_ros_pose(waypoints[i].T_W_B);
    transforms_[i].translation = {p.position.x, p.position.y, p.position.z};
    transforms_[i].rotation = p.orientation;
    points_[i] = {};
    point_at(points_[i].transforms, &transforms_[i], 1);
    points_[i].time_from_start = to_ros_duration(waypoints[i].time_s);
  }
  out = {};
  out.header.stamp = to_ros_time(stamp_s);
  out.header.frame_id = chars(frame_id_);
  point_at(out.joint_names, &joint_name_ptr_, 1);
  point_at(out.points, points_.data(), points_.size());
}

std::string decode_multidof_trajectory(const RosMultiDofTrajectory& msg,
                                       std::vector<PoseWaypoint>& out) {
  if (msg.joint_names._length != 1)
    return line("trajectory: ", msg.joint_names._length, " joints (expected 1: the body)");
  if (msg.points._length == 0) return "trajectory: no point";
  std::vector<PoseWaypoint> waypoints(msg.points._length);
  for (std::uint32_t i = 0; i < msg.points._length; ++i) {
    const auto& point = msg.points._buffer[i];
    if (point.transforms._length != 1)
      return line("trajectory: point ", i, " has ", point.transforms._length,
                  " transforms (expected 1)");
    const double t = to_seconds(point.time_from_start);
    if (std::string e = check_time(t, i > 0 ? waypoints[i - 1].time_s : 0.0, i); !e.empty())
      return "trajectory: " + e;
    const auto& tf = point.transforms._buffer[0];
    RosPose pose{};
    pose.position = {tf.translation.x, tf.translation.y, tf.translation.z};
    pose.orientation = tf.rotation;
    if (std::string e = decode_pose(pose, waypoints[i].T_W_B); !e.empty())
      return line("trajectory: point ", i, ": ", e);
    waypoints[i].time_s = t;
  }
  out = std::move(waypoints);
  return {};
}

void JointTrajectoryWriter::fill(double stamp_s, const std::vector<std::string>& joint_names,
                                 const std::vector<JointWaypoint>& waypoints,
                                 RosJointTrajectory& out) {
  for (const JointWaypoint& w : waypoints) {
    if (w.positions.size() != joint_names.size())
      throw std::invalid_argument(line("joint trajectory: a point of ", w.positions.size(),
                                       " positions for ", joint_names.size(), " joints"));
  }
  names_ = joint_names;
  name_ptrs_.resize(names_.size());
  for (std::size_t j = 0; j < names_.size(); ++j) name_ptrs_[j] = chars(names_[j]);
  points_.resize(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    points_[i] = {};
    // The waypoints outlive the message (the caller's), and dds_write only reads.
    point_at(points_[i].positions, const_cast<double*>(waypoints[i].positions.data()),
             waypoints[i].positions.size());
    points_[i].time_from_start = to_ros_duration(waypoints[i].time_s);
  }
  out = {};
  out.header.stamp = to_ros_time(stamp_s);
  out.header.frame_id = chars(frame_id_);  // "": joint positions have no frame
  point_at(out.joint_names, name_ptrs_.data(), name_ptrs_.size());
  point_at(out.points, points_.data(), points_.size());
}

void JointStateWriter::fill(double stamp_s, const std::vector<std::string>& joint_names,
                            const std::vector<double>& positions, RosJointState& out) {
  if (positions.size() != joint_names.size())
    throw std::invalid_argument(
        line("joint state: ", positions.size(), " positions for ", joint_names.size(), " joints"));
  if (names_ != joint_names) {
    names_ = joint_names;
    name_ptrs_.resize(names_.size());
    for (std::size_t j = 0; j < names_.size(); ++j) name_ptrs_[j] = chars(names_[j]);
  }
  positions_ = positions;
  out = {};
  out.header.stamp = to_ros_time(stamp_s);
  out.header.frame_id = chars(frame_id_);  // "": joint positions have no frame (a null string
                                           // is not written)
  point_at(out.name, name_ptrs_.data(), name_ptrs_.size());
  point_at(out.position, positions_.data(), positions_.size());
}

namespace {
// Index in the message's names of each of `wanted`, or the one-line error.
std::string map_joints(const dds_sequence_string& names, const std::vector<std::string>& wanted,
                       std::vector<std::uint32_t>& index) {
  index.assign(wanted.size(), 0);
  for (std::size_t j = 0; j < wanted.size(); ++j) {
    bool found = false;
    for (std::uint32_t k = 0; k < names._length && !found; ++k) {
      if (view(names._buffer[k]) == wanted[j]) {
        index[j] = k;
        found = true;
      }
    }
    if (!found) return line("joint '", wanted[j], "' missing");
  }
  return {};
}
}  // namespace

std::string decode_joint_trajectory(const RosJointTrajectory& msg,
                                    const std::vector<std::string>& joint_names,
                                    std::vector<JointWaypoint>& out) {
  std::vector<std::uint32_t> index;
  if (std::string e = map_joints(msg.joint_names, joint_names, index); !e.empty())
    return "joint trajectory: " + e;
  if (msg.points._length == 0) return "joint trajectory: no point";
  std::vector<JointWaypoint> waypoints(msg.points._length);
  for (std::uint32_t i = 0; i < msg.points._length; ++i) {
    const auto& point = msg.points._buffer[i];
    if (point.positions._length != msg.joint_names._length)
      return line("joint trajectory: point ", i, " has ", point.positions._length,
                  " positions for ", msg.joint_names._length, " joints");
    const double t = to_seconds(point.time_from_start);
    if (std::string e = check_time(t, i > 0 ? waypoints[i - 1].time_s : 0.0, i); !e.empty())
      return "joint trajectory: " + e;
    waypoints[i].time_s = t;
    waypoints[i].positions.resize(joint_names.size());
    for (std::size_t j = 0; j < joint_names.size(); ++j) {
      const double q = point.positions._buffer[index[j]];
      if (!std::isfinite(q))
        return line("joint trajectory: point ", i, ": joint '", joint_names[j], "' not finite");
      waypoints[i].positions[j] = q;
    }
  }
  out = std::move(waypoints);
  return {};
}

std::string decode_joint_state(const RosJointState& msg,
                               const std::vector<std::string>& joint_names, double& stamp_s,
                               std::vector<double>& positions) {
  std::vector<std::uint32_t> index;
  if (std::string e = map_joints(msg.name, joint_names, index); !e.empty())
    return "joint state: " + e;
  if (msg.position._length != msg.name._length)
    return line("joint state: ", msg.position._length, " positions for ", msg.name._length,
                " names");
  double t = 0.0;
  if (std::string e = decode_time(msg.header.stamp, t); !e.empty()) return "joint state: " + e;
  std::vector<double> q(joint_names.size());
  for (std::size_t j = 0; j < joint_names.size(); ++j) {
    q[j] = msg.position._buffer[index[j]];
    if (!std::isfinite(q[j])) return line("joint state: joint '", joint_names[j], "' not finite");
  }
  stamp_s = t;
  positions = std::move(q);
  return {};
}

}  // namespace vantage::robot_io
