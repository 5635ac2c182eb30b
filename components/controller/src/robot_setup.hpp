// Private to the controller: the robot of a run (the free-flyer or a URDF arm), the sim camera
// component that renders what that robot sees (an arm's camera through its Simbody plant, with
// the arm in view and self-filtered), and the arm-observable ground truth.
#pragma once

#include <memory>
#include <vector>

#include "vantage/controller/robot_from_config.hpp"
#include "vantage/controller/run_config.hpp"
#include "vantage/execution/execution.hpp"
#include "vantage/mapping/map_config.hpp"
#include "vantage/robot/robot_model.hpp"
#include "vantage/robot/self_filter.hpp"
#include "vantage/robot/serial_arm.hpp"
#include "vantage/runtime/component.hpp"
#include "vantage/sim/arm_plant.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/ground_truth.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::controller::detail {

using controller::RobotSetup;

// Builds the run's robot, its start configuration and initial free space. Throws ConfigError
// (naming the config file and key) or RobotDescriptionError for bad input.
RobotSetup make_robot(const RunConfig& config, const sim::Scene& scene);

// Restricts truth's observable samples to those that the arm's camera can see from the poses
// of random collision-free configurations (scene solids, self-collision, camera inside the
// bounds), in batches of config.arm.observable_batch until a batch adds less than
// observable_min_gain of what is seen. Deterministic (a fixed seed, whatever the run's seed);
// the result is kept for the process per scene, robot, base pose, camera and sampling, so the
// runs of a suite compute it once. Thread-safe. Returns robot_observable_fraction: kept /
// observable before.
double restrict_to_arm_observable(sim::GroundTruth& truth, const sim::DepthCamera& camera,
                                  const robot::SerialArm& arm, const RunConfig& config,
                                  const sim::Scene& scene);

// Renders a depth frame whenever execution publishes a new state. For an arm, the commanded
// configuration drives the Simbody plant for the period since the last state and the camera
// renders from the plant's realized state, with the arm's links in view; its own pixels are then
// dropped (the self-filter a real arm needs too).
class SimCameraComponent final : public runtime::Component {
 public:
  SimCameraComponent(std::shared_ptr<const sim::DepthCamera> camera, RobotSetup robot,
                     const RunConfig& config, const sim::Scene& scene);

  bool step(runtime::Context& context) override;

  // What step() does for one commanded configuration, outside a graph (`vantage sim_robot`): the
  // frame stamped stamp_s; an arm's plant advances by the command stamps' difference. Without
  // self_filter the arm's own pixels stay in the frame (a real camera's image).
  DepthFramePtr render_at(const robot::Configuration& commanded, double stamp_s,
                          double command_stamp_s, bool self_filter);
  // The configuration of the last frame: the plant's realized one for an arm with dynamics,
  // else the commanded one.
  const robot::Configuration& realized() const { return realized_; }

  runtime::InputPort<execution::RobotState>& robot_state =
      add_latest_input<execution::RobotState>("robot");
  runtime::OutputPort<DepthFramePtr>& frames = add_output<DepthFramePtr>("frames");

  // Arm runs: the largest camera position error of the realized state against the commanded
  // one (m), the frames in which a link (the base aside) touched a scene solid, the pixels the
  // self-filter dropped.
  double max_camera_tracking_error_m() const { return max_tracking_error_m_; }
  std::uint64_t collisions() const { return collisions_; }
  std::uint64_t self_filtered_pixels() const { return self_filtered_pixels_; }
  const sim::ArmPlant* plant() const { return plant_.get(); }

 private:
  std::shared_ptr<const sim::DepthCamera> camera_;
  RobotSetup robot_;
  std::uint64_t seed_;
  double self_filter_margin_m_ = 0.0;
  double padding_m_ = 0.0;
  std::uint64_t sequence_ = 0;
  // Arm only.
  std::unique_ptr<sim::ArmPlant> plant_;
  std::unique_ptr<robot::LinkMeshes> link_meshes_;
  RayCaster robot_caster_;
  ImageHits robot_hits_;
  std::vector<Isometry3> link_poses_;
  std::vector<Vec3> robot_vertices_;
  std::vector<robot::CollisionSphere> spheres_;
  robot::Configuration last_command_;
  robot::Configuration realized_;
  double last_stamp_s_ = 0.0;
  bool started_ = false;
  double max_tracking_error_m_ = 0.0;
  std::uint64_t collisions_ = 0;
  std::uint64_t self_filtered_pixels_ = 0;
};

}  // namespace vantage::controller::detail
