#include "vantage/robot_io/robot_io_config.hpp"

namespace vantage::robot_io {

namespace {
// A ROS 2 topic name without the leading slash: [A-Za-z0-9_/], not starting or ending with '/',
// no "//", not starting with a digit.
bool valid_topic(const std::string& s) {
  if (s.empty() || s.front() == '/' || s.back() == '/' || (s.front() >= '0' && s.front() <= '9'))
    return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '/';
    if (!ok || (c == '/' && i + 1 < s.size() && s[i + 1] == '/')) return false;
  }
  return true;
}
}  // namespace

void RobotIoConfig::read(YamlReader& reader) {
  reader.read("domain_id", domain_id, Range{0.0, 232.0});
  for (auto [key, value] : {std::pair<const char*, std::string*>{"depth_topic", &depth_topic},
                            {"camera_info_topic", &camera_info_topic},
                            {"pose_topic", &pose_topic},
                            {"joint_state_topic", &joint_state_topic},
                            {"trajectory_topic", &trajectory_topic},
                            {"clock_topic", &clock_topic},
                            {"marker_topic", &marker_topic},
                            {"path_topic", &path_topic}}) {
    if (reader.read(key, *value) && !valid_topic(*value))
      reader.fail(key, "a ROS 2 topic name without the leading '/' (letters, digits, '_', '/')");
  }
  for (auto [key, value] : {std::pair<const char*, std::string*>{"world_frame", &world_frame},
                            {"camera_frame", &camera_frame},
                            {"body_joint", &body_joint}}) {
    if (reader.read(key, *value) && value->empty()) reader.fail(key, "a non-empty name");
  }
  reader.read("command_timeout_s", command_timeout_s, Range{0.01, 60.0});
  reader.read("start_tolerance_me", start_tolerance_me, Range{0.0, 10.0});
  reader.read("use_sim_time", use_sim_time);
  reader.read("stale_timeout_s", stale_timeout_s, Range{0.01, 60.0});
  reader.read("stall_timeout_s", stall_timeout_s, Range{0.01, 600.0});
  reader.read("connect_timeout_s", connect_timeout_s, Range{0.1, 3600.0});
  reader.read("max_state_gap_s", max_state_gap_s, Range{0.001, 10.0});
  reader.read("viewer_rate_hz", viewer_rate_hz, Range{0.0, 100.0});
  reader.finish();
}

std::string dds_topic_name(const std::string& ros_name) {
  return "rt/" + ros_name;
}

}  // namespace vantage::robot_io
