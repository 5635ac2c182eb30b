#include "robot_setup.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "vantage/common/yaml_reader.hpp"
#include "vantage/robot/free_flyer.hpp"

namespace vantage::controller::detail {

namespace {

// True when a sphere of the arm's moving links (the base stands on the scene) comes within its
// unpadded radius of a scene triangle.
bool touches_scene(const RayCaster& scene, const robot::SerialArm& arm,
                   std::span<const robot::CollisionSphere> spheres, double padding_m) {
  for (std::size_t s = arm.fixed_sphere_count(); s < spheres.size(); ++s) {
    if (scene.any_within(spheres[s].center_W, std::max(0.0, spheres[s].radius_m - padding_m))) {
      return true;
    }
  }
  return false;
}

}  // namespace

RobotSetup make_robot(const RunConfig& config, const sim::Scene& scene) {
  return controller::make_robot(
      config, scene.bounds,
      config.robot == "arm" ? std::nullopt
                            : std::optional<robot::Configuration>(
                                  robot::FreeFlyer::configuration_from_pose(scene.start_pose)));
}

namespace {

// What restrict_to_arm_observable computed, per scene, robot, base pose, camera and sampling
// (the runs of an experiment suite share it). Guarded: suites may run in parallel.
std::mutex g_observable_mutex;
std::map<std::string, std::vector<char>> g_observable_cache;

std::string observable_key(const RunConfig& config, const sim::Scene& scene,
                           const sim::GroundTruth& truth) {
  std::ostringstream key;
  key.precision(17);
  const CameraIntrinsics& K = config.camera;
  key << std::filesystem::absolute(scene.source_file).string() << '|'
      << std::filesystem::absolute(config.arm.description).string() << '|' << config.arm.camera_link
      << '|' << config.arm.T_W_base.matrix().reshaped().transpose() << '|'
      << config.arm.sphere_padding_m << '|' << config.arm.observable_batch << '|'
      << config.arm.observable_min_gain << '|' << config.arm.observable_max_configurations << '|'
      << K.width_px << ' ' << K.height_px << ' ' << K.fx_px << ' ' << K.fy_px << ' ' << K.cx_px
      << ' ' << K.cy_px << ' ' << K.min_range_m << ' ' << K.max_range_m << '|'
      << truth.params().samples_per_m2 << ' ' << truth.params().robot_radius_m << ' '
      << truth.observable_count();
  return key.str();
}

}  // namespace

double restrict_to_arm_observable(sim::GroundTruth& truth, const sim::DepthCamera& camera,
                                  const robot::SerialArm& arm, const RunConfig& config,
                                  const sim::Scene& scene) {
  const std::size_t before = truth.observable_count();
  if (before == 0) return 1.0;
  const std::string key = observable_key(config, scene, truth);
  {
    const std::lock_guard lock(g_observable_mutex);
    if (const auto it = g_observable_cache.find(key); it != g_observable_cache.end()) {
      truth.restrict_observable(it->second);
      return static_cast<double>(truth.observable_count()) / static_cast<double>(before);
    }
  }
  const RayCaster& caster = camera.ray_caster();
  // Half resolution: the samples are about a centimetre apart, a pixel at 2 m is 8 mm.
  CameraIntrinsics K = config.camera;
  K.width_px = std::max(1, K.width_px / 2);
  K.height_px = std::max(1, K.height_px / 2);
  K.fx_px *= 0.5;
  K.fy_px *= 0.5;
  K.cx_px = (K.cx_px + 0.5) * 0.5 - 0.5;
  K.cy_px = (K.cy_px + 0.5) * 0.5 - 0.5;
  std::mt19937_64 rng(0x5EED);
  std::vector<char> seen;
  std::vector<robot::CollisionSphere> spheres;
  std::vector<Isometry3> poses;
  std::size_t seen_count = 0;
  int tried = 0;
  const double padding = config.arm.sphere_padding_m;
  while (tried < config.arm.observable_max_configurations) {
    poses.clear();
    for (int k = 0; k < config.arm.observable_batch; ++k, ++tried) {
      const robot::Configuration q = arm.random_configuration(rng);
      if (arm.in_self_collision(q)) continue;
      const Isometry3 T_W_B = arm.camera_body_pose(q);
      if (!scene.bounds.contains(T_W_B.translation())) continue;
      arm.collision_spheres(q, spheres);
      if (!touches_scene(caster, arm, spheres, padding)) {
        poses.push_back(optical_from_body(T_W_B));
      }
    }
    const std::size_t added = sim::mark_samples_seen(truth, caster, poses, K, seen);
    seen_count += added;
    if (seen_count > 0 && static_cast<double>(added) <
                              config.arm.observable_min_gain * static_cast<double>(seen_count)) {
      break;
    }
  }
  {
    const std::lock_guard lock(g_observable_mutex);
    g_observable_cache.emplace(key, seen);
  }
  truth.restrict_observable(seen);
  return static_cast<double>(truth.observable_count()) / static_cast<double>(before);
}

SimCameraComponent::SimCameraComponent(std::shared_ptr<const sim::DepthCamera> camera,
                                       RobotSetup robot, const RunConfig& config,
                                       const sim::Scene& /*scene*/)
    : camera_(std::move(camera)),
      robot_(std::move(robot)),
      seed_(config.seed),
      self_filter_margin_m_(config.arm.self_filter_margin_m),
      padding_m_(config.arm.sphere_padding_m) {
  if (!robot_.arm) return;
  const robot::SerialArm& arm = *robot_.arm;
  if (config.arm.dynamics) {
    plant_ = std::make_unique<sim::ArmPlant>(arm.chain(), config.arm.T_W_base, config.arm.plant);
    plant_->reset(robot_.start);
  }
  link_meshes_ = std::make_unique<robot::LinkMeshes>(arm.chain());
  arm.link_poses(robot_.start, link_poses_);
  link_meshes_->vertices_at(link_poses_, robot_vertices_);
  robot_caster_.set_mesh(robot_vertices_, link_meshes_->triangles());
}

bool SimCameraComponent::step(runtime::Context& context) {
  execution::RobotState state;
  if (!robot_state.try_pop(state)) return false;
  (void)frames.try_push(render_at(state.configuration, context.now_s(), state.stamp_s, true));
  return true;
}

DepthFramePtr SimCameraComponent::render_at(const robot::Configuration& commanded, double stamp_s,
                                            double command_stamp_s, bool self_filter) {
  auto frame = std::make_shared<DepthFrame>();
  realized_ = commanded;
  if (!robot_.arm) {
    camera_->render(robot_.model->camera_pose(commanded), *frame, seed_ + sequence_);
  } else {
    const robot::SerialArm& arm = *robot_.arm;
    robot::Configuration q = commanded;
    Isometry3 T_W_B = arm.camera_body_pose(q);
    if (plant_) {
      const double dt = started_ ? command_stamp_s - last_stamp_s_ : 0.0;
      if (dt > 0.0) plant_->advance(last_command_, commanded, dt);
      q = plant_->positions();
      T_W_B = plant_->camera_body_pose();
      plant_->link_poses(link_poses_);
      max_tracking_error_m_ =
          std::max(max_tracking_error_m_,
                   (T_W_B.translation() - arm.camera_body_pose(commanded).translation()).norm());
    } else {
      arm.link_poses(q, link_poses_);
    }
    last_command_ = commanded;
    last_stamp_s_ = command_stamp_s;
    started_ = true;
    realized_ = q;
    link_meshes_->vertices_at(link_poses_, robot_vertices_);
    robot_caster_.update_vertices(robot_vertices_);
    camera_->render(optical_from_body(T_W_B), robot_caster_, robot_hits_, *frame,
                    seed_ + sequence_);
    arm.collision_spheres(q, spheres_);
    // The robot side knows its joint positions (encoders): the realized ones.
    if (self_filter) {
      self_filtered_pixels_ +=
          robot::filter_robot_pixels(spheres_, self_filter_margin_m_, *frame).pixels_dropped;
    }
    collisions_ += touches_scene(camera_->ray_caster(), arm, spheres_, padding_m_) ? 1 : 0;
  }
  frame->stamp_s = stamp_s;
  frame->sequence = sequence_++;
  return frame;
}

}  // namespace vantage::controller::detail
