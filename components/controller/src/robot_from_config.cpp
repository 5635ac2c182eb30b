#include "vantage/controller/robot_from_config.hpp"

#include <sstream>
#include <stdexcept>

#include "vantage/robot/free_flyer.hpp"

namespace vantage::controller {

namespace {

[[noreturn]] void fail(const RunConfig& config, const std::string& key, const std::string& what) {
  throw ConfigError(config.file.string() + ": " + key + ": expected " + what);
}

}  // namespace

RobotSetup make_robot(const RunConfig& config, const Aabb& bounds,
                      const std::optional<robot::Configuration>& start) {
  RobotSetup setup;
  // A bad start from the config names its key; a measured one (vantage_controller) says so.
  auto reject = [&](const std::string& what) {
    if (!start) fail(config, "robot_start_configuration", what);
    throw std::invalid_argument("the robot's measured start: expected " + what);
  };
  if (config.robot != "arm") {
    if (!start) throw std::invalid_argument("make_robot: a free-flyer needs a start");
    robot::FreeFlyerConfig ff;
    ff.bounds = bounds;
    ff.radius_m = config.robot_radius_m;
    auto model = std::make_shared<const robot::FreeFlyer>(ff);
    if (start->size() != 7 || !model->is_valid(*start)) reject("a valid free-flyer pose");
    const Isometry3 T_W_B = robot::FreeFlyer::pose_from_configuration(*start);
    if (!bounds.contains(T_W_B.translation())) reject("a camera position inside the bounds");
    setup.model = std::move(model);
    setup.start = *start;
    setup.initial_free = mapping::FreeRegion::cube(T_W_B.translation(), config.initial_free_cube_m);
    return setup;
  }
  const ArmRunConfig& a = config.arm;
  robot::SerialArmConfig arm_config;
  arm_config.T_W_base = a.T_W_base;
  arm_config.sphere_padding_m = a.sphere_padding_m;
  arm_config.self_collision_margin_m = 2.0 * a.sphere_padding_m;
  arm_config.ik_avoids_self_collision = true;
  arm_config.ik_restarts = a.ik_restarts;
  arm_config.ik_keeps_seed_roll = a.ik_keeps_seed_roll;
  auto arm = robot::SerialArm::from_urdf(a.description, a.camera_link, arm_config);
  const int n = arm->dof();
  robot::Configuration q0;
  if (start) {
    q0 = *start;
  } else {
    q0 = Eigen::Map<const Eigen::VectorXd>(a.start_configuration.data(),
                                           static_cast<Eigen::Index>(a.start_configuration.size()));
  }
  if (q0.size() != n) {
    reject(std::to_string(n) + " joint positions for " + a.description.filename().string() +
           " (got " + std::to_string(q0.size()) + ")");
  }
  for (int i = 0; i < n; ++i) {
    const double lo = arm->lower_limits()[i], hi = arm->upper_limits()[i];
    if (!(q0[i] >= lo && q0[i] <= hi)) {
      std::ostringstream what;
      what << "joint '" << arm->chain().joints[i].name << "' within [" << lo << ", " << hi
           << "] (got " << q0[i] << ")";
      reject(what.str());
    }
  }
  if (arm->in_self_collision(q0)) reject("a configuration free of self-collision");
  if (!bounds.contains(arm->camera_body_pose(q0).translation())) {
    reject("a camera position inside the scene's bounds_m");
  }
  // The whole robot and room for the elbow's first moves (paper §7), and the free-flyer's cube
  // around the camera so that it can start turning.
  std::vector<robot::CollisionSphere> spheres;
  arm->collision_spheres(q0, spheres);
  for (const robot::CollisionSphere& s : spheres) {
    setup.initial_free.spheres.push_back({s.center_W, s.radius_m + a.initial_free_margin_m});
  }
  const Vec3 camera_W = arm->camera_body_pose(q0).translation();
  setup.initial_free.boxes.push_back({camera_W.array() - 0.5 * config.initial_free_cube_m,
                                      camera_W.array() + 0.5 * config.initial_free_cube_m});
  setup.model = arm;
  setup.arm = std::move(arm);
  setup.start = q0;
  return setup;
}

}  // namespace vantage::controller
