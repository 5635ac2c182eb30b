// DDS Security for Vantage's participants (docs/robot_io.md, "Security"): a CA, an identity per
// role and signed governance and permissions documents that config/dds/secure.xml points
// Cyclone's builtin plugins at (authentication: PKI-DH; access control: permissions; crypto:
// AES-GCM). Everything on the domain is authenticated and encrypted; nothing unauthenticated
// joins, and each role may only publish and subscribe what its permissions list.
//
// Thread safety: free functions, no shared state.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "vantage/robot_io/robot_io_config.hpp"

namespace vantage::robot_io {

// One role's identity and what it may do: DDS topic names or fnmatch patterns ("rt/..." for
// ROS 2 topics, "vantage/*" for telemetry).
struct SecurityRole {
  std::string name;  // controller, sim_robot, viewer: the certificate's CN and file names
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

// The roles for the topics of `io`:
// - controller: publishes the trajectory, the viewer topics and telemetry; reads the robot's
//   depth, camera info, pose, joint states and clock;
// - sim_robot: publishes those robot topics; reads the trajectory;
// - viewer: reads telemetry and the viewer topics only.
std::vector<SecurityRole> security_roles(const RobotIoConfig& io);

struct SecurityProfileOptions {
  std::filesystem::path dir;
  std::vector<SecurityRole> roles;
  // The domains the governance and permissions cover; Cyclone refuses ids above 230 there.
  int domain_min = 0, domain_max = 230;
  int valid_days = 3650;  // certificates and permissions
};

// Writes into options.dir (created): ca.key, ca.pem; <role>.key, <role>.pem; governance.xml and
// governance.p7s; permissions_<role>.xml and permissions_<role>.p7s (S/MIME signed by the CA).
// Keys are EC prime256v1, made and signed with the `openssl` command (OpenSSL from Debian).
// Throws std::runtime_error, one line naming the step and openssl's message, when a step fails.
void write_security_profile(const SecurityProfileOptions& options);

// `vantage security init DIR [--config RUN_CONFIG]`: the profile for the config's robot_io
// topics (the defaults without one). Prints how to use it on `out`; errors, one line, on `err`.
// Exit codes: 0 done, 2 bad input or a failed step.
int security_init_command(const std::filesystem::path& dir, const RobotIoConfig& io,
                          std::ostream& out, std::ostream& err);

}  // namespace vantage::robot_io
