// The robot a run config describes (robot: free_flyer | arm), its start configuration and the
// free space carved before mapping starts. Shared by `vantage run`, `vantage sim_robot` (the
// scene's bounds and start pose) and vantage_controller (map.bounds_*_m and the robot's measured
// start): sim-free.
#pragma once

#include <memory>
#include <optional>

#include "vantage/common/geometry.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/robot/serial_arm.hpp"

namespace vantage::controller {

struct RobotSetup {
  robot::RobotModelPtr model;
  std::shared_ptr<const robot::SerialArm> arm;  // robot: arm only
  robot::Configuration start;
  mapping::FreeRegion initial_free;  // carved before mapping starts
};

// Builds the run's robot in `bounds` (world frame). `start`: where the robot starts (a
// free-flyer's must be given; an arm without one starts at robot_start_configuration). Throws
// ConfigError (naming the config file and key) or RobotDescriptionError for bad input, and
// std::invalid_argument for a given start that is not a valid configuration inside the bounds.
RobotSetup make_robot(const RunConfig& config, const Aabb& bounds,
                      const std::optional<robot::Configuration>& start);

}  // namespace vantage::controller
