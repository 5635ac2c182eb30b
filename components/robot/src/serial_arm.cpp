#include "vantage/robot/serial_arm.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace vantage::robot {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 K;
  K << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return K;
}

// Scratch storage for n values: on the stack when n <= N, else on the heap.
template <typename T, std::size_t N>
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    if (n > N) heap_.resize(n);
  }
  T* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

 private:
  std::array<T, N> stack_;
  std::vector<T> heap_;
};

// Deterministic pseudo-random numbers (splitmix64): the same on every platform, unlike the
// standard distributions.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

std::uint64_t mix(std::uint64_t h, double v) {
  if (v == 0.0) v = 0.0;  // -0 and +0 hash alike
  h ^= std::bit_cast<std::uint64_t>(v) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  SplitMix64 s(h);
  return s.next();
}

// An orthonormal pair (u, v) perpendicular to the unit vector d.
void perpendicular_basis(const Vec3& d, Vec3& u, Vec3& v) {
  const Vec3 helper = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  u = d.cross(helper).normalized();
  v = d.cross(u);
}

// Angle error of the optical axis d (unit) against the target d_star (unit), as a rotation
// vector perpendicular to d (rad): rotating d by it gives d_star.
Vec3 direction_error(const Vec3& d, const Vec3& d_star, double& angle_rad) {
  const Vec3 w = d.cross(d_star);
  const double s = w.norm(), c = d.dot(d_star);
  angle_rad = std::atan2(s, c);
  if (s > 1e-12) return w * (angle_rad / s);
  if (c > 0.0) return Vec3::Zero();
  Vec3 u, v;
  perpendicular_basis(d, u, v);
  return u * angle_rad;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("SerialArm: " + what);
}

}  // namespace

SerialArm::SerialArm(SerialChain chain, SerialArmConfig config)
    : chain_(std::move(chain)), config_(std::move(config)) {
  const int n = chain_.dof();
  const std::string& src = chain_.source;
  require(n >= 1, src + ": the chain has no movable joint");
  if (n > kMaxConfigurationSize) {
    throw RobotDescriptionError(src + ": " + std::to_string(n) + " movable joints (at most " +
                                std::to_string(kMaxConfigurationSize) + ")");
  }
  require(is_valid_pose(config_.T_W_base, 1e-6), "T_W_base is not a valid pose");
  require(is_valid_pose(chain_.T_last_camera, 1e-6), "T_last_camera is not a valid pose");
  require(std::isfinite(config_.sphere_padding_m) && config_.sphere_padding_m >= 0.0,
          "sphere_padding_m must be >= 0");
  require(std::isfinite(config_.check_spacing_m) && config_.check_spacing_m > 0.0,
          "check_spacing_m must be > 0");
  require(std::isfinite(config_.self_collision_margin_m) && config_.self_collision_margin_m >= 0.0,
          "self_collision_margin_m must be >= 0");
  require(config_.ik_position_tolerance_m > 0.0 && config_.ik_direction_tolerance_rad > 0.0,
          "IK tolerances must be > 0");
  require(config_.ik_max_iterations >= 1 && config_.ik_restarts >= 0,
          "ik_max_iterations must be >= 1 and ik_restarts >= 0");
  require(config_.ik_max_step_rad > 0.0 && config_.ik_direction_weight_m > 0.0,
          "ik_max_step_rad and ik_direction_weight_m must be > 0");
  require(config_.path_piece_max_joint_step > 0.0, "path_piece_max_joint_step must be > 0");

  R_W_base_ = config_.T_W_base.linear();
  p_W_base_ = config_.T_W_base.translation();
  R_last_camera_ = chain_.T_last_camera.linear();
  p_last_camera_ = chain_.T_last_camera.translation();
  lower_.resize(n);
  upper_.resize(n);
  kin_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = chain_.joints[static_cast<std::size_t>(i)];
    require(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower <= j.upper,
            "joint '" + j.name + "': limits must be finite with lower <= upper");
    require(std::abs(j.axis_J.norm() - 1.0) < 1e-9, "joint '" + j.name + "': axis not unit");
    require(is_valid_pose(j.T_parent_joint, 1e-6), "joint '" + j.name + "': invalid origin");
    lower_[i] = j.lower;
    upper_[i] = j.upper;
    JointKinematics& k = kin_[static_cast<std::size_t>(i)];
    k.R0 = j.T_parent_joint.linear();
    k.p0 = j.T_parent_joint.translation();
    k.axis = j.axis_J;
    k.prismatic = j.type == JointType::kPrismatic;
    k.R0_K = k.R0 * skew(j.axis_J);
    k.R0_aa = (k.R0 * j.axis_J) * j.axis_J.transpose();
  }

  {
    const ChainJoint& last = chain_.joints.back();
    const double along = last.axis_J.dot(R_last_camera_.col(0));
    has_roll_joint_ = last.type == JointType::kRevolute && std::abs(std::abs(along) - 1.0) < 1e-9 &&
                      p_last_camera_.cross(last.axis_J).norm() < 1e-9;
    roll_joint_sign_ = along < 0.0 ? -1.0 : 1.0;
  }

  // Spheres per link, link frame.
  const int links = link_count();
  link_spheres_.assign(static_cast<std::size_t>(links), {});
  const double pad = config_.sphere_padding_m;
  for (int l = 0; l < links; ++l) {
    const std::vector<LinkShape>& shapes =
        l == 0 ? chain_.base_collision : chain_.joints[static_cast<std::size_t>(l - 1)].collision;
    std::vector<LinkSphere>& out = link_spheres_[static_cast<std::size_t>(l)];
    for (const LinkShape& s : shapes) {
      switch (s.kind) {
        case LinkShape::Kind::kSphere:
          if (s.size_m.x() > 0.0) out.push_back({s.T_L_S.translation(), s.size_m.x() + pad});
          break;
        case LinkShape::Kind::kCylinder: {
          // n spheres on the axis, one per slab of length h = L / n <= r: radius
          // sqrt(r^2 + (h/2)^2) covers its slab of the cylinder.
          const double r = s.size_m.x(), length = s.size_m.y();
          if (!(r > 0.0)) break;
          const int count = std::max(1, static_cast<int>(std::ceil(length / r - 1e-9)));
          const double h = length / count;
          const double radius = std::sqrt(r * r + 0.25 * h * h) + pad;
          for (int c = 0; c < count; ++c) {
            const Vec3 p_S(0.0, 0.0, -0.5 * length + (c + 0.5) * h);
            out.push_back({s.T_L_S * p_S, radius});
          }
          break;
        }
        case LinkShape::Kind::kBox: {
          // A grid of cells no thinner than the box's smallest extent and at most 3 a side (a
          // thin plate gets a few spheres that bulge out of its faces, not a carpet of small
          // ones); each cell's circumscribed sphere.
          const Vec3 e = s.size_m;
          if (!(e.minCoeff() >= 0.0) || !(e.maxCoeff() > 0.0)) break;
          const double cell = std::max(e.minCoeff(), e.maxCoeff() / 3.0);
          Eigen::Vector3i cells;
          for (int k = 0; k < 3; ++k) {
            cells[k] = std::max(1, static_cast<int>(std::ceil(e[k] / cell - 1e-9)));
          }
          const Vec3 step(e.x() / cells.x(), e.y() / cells.y(), e.z() / cells.z());
          const double radius = 0.5 * step.norm() + pad;
          for (int x = 0; x < cells.x(); ++x) {
            for (int y = 0; y < cells.y(); ++y) {
              for (int z = 0; z < cells.z(); ++z) {
                const Vec3 p_S = -0.5 * e + Vec3((x + 0.5) * step.x(), (y + 0.5) * step.y(),
                                                 (z + 0.5) * step.z());
                out.push_back({s.T_L_S * p_S, radius});
              }
            }
          }
          break;
        }
      }
    }
  }
  sphere_begin_.assign(static_cast<std::size_t>(links) + 1, 0);
  for (int l = 0; l < links; ++l) {
    sphere_begin_[static_cast<std::size_t>(l) + 1] =
        sphere_begin_[static_cast<std::size_t>(l)] +
        static_cast<int>(link_spheres_[static_cast<std::size_t>(l)].size());
  }
  sphere_count_ = sphere_begin_.back();
  require(sphere_count_ > 0, src + ": no collision geometry on any link");
  // A bounding sphere per link (centre: mean of the centres).
  link_bound_.assign(static_cast<std::size_t>(links), {});
  for (int l = 0; l < links; ++l) {
    const auto& s = link_spheres_[static_cast<std::size_t>(l)];
    if (s.empty()) continue;
    Vec3 c = Vec3::Zero();
    for (const LinkSphere& x : s) c += x.center_L;
    c /= static_cast<double>(s.size());
    double r = 0.0;
    for (const LinkSphere& x : s) r = std::max(r, (x.center_L - c).norm() + x.radius_m);
    link_bound_[static_cast<std::size_t>(l)] = {c, r};
  }

  // Reach per joint (motion_check_steps): bound on |p - o_i| over every point p of the links that
  // joint i moves (sphere surfaces and the camera origin), where o_i is joint i's origin, on its
  // axis. The distance from o_i to link j + 1's origin is at most the sum of the joint offsets
  // between them (plus the travel of prismatic joints).
  reach_.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    if (kin_[static_cast<std::size_t>(i)].prismatic) {
      reach_[static_cast<std::size_t>(i)] = 1.0;
      continue;
    }
    double offset = 0.0;  // bound on |o_(j+1) - o_i|, link j + 1's origin
    double reach = 0.0;
    for (int j = i; j < n; ++j) {
      if (j > i) {
        offset += kin_[static_cast<std::size_t>(j)].p0.norm();
        if (kin_[static_cast<std::size_t>(j)].prismatic) {
          offset += std::max(std::abs(lower_[j]), std::abs(upper_[j]));
        }
      }
      for (const LinkSphere& s : link_spheres_[static_cast<std::size_t>(j) + 1]) {
        reach = std::max(reach, offset + s.center_L.norm() + s.radius_m);
      }
      if (j == n - 1) reach = std::max(reach, offset + p_last_camera_.norm());
    }
    reach_[static_cast<std::size_t>(i)] = reach;
  }

  // The camera never leaves the ball of camera_reach_m_ about joint 0's origin (the sum of the
  // offsets after it, with prismatic travel): IK answers poses outside it at once.
  camera_reach_m_ = p_last_camera_.norm();
  for (int j = 1; j < n; ++j) {
    camera_reach_m_ += kin_[static_cast<std::size_t>(j)].p0.norm();
    if (kin_[static_cast<std::size_t>(j)].prismatic) {
      camera_reach_m_ += std::max(std::abs(lower_[j]), std::abs(upper_[j]));
    }
  }
  if (kin_[0].prismatic) camera_reach_m_ += std::max(std::abs(lower_[0]), std::abs(upper_[0]));
  joint0_origin_W_ = p_W_base_ + R_W_base_ * kin_[0].p0;

  // Self-collision pairs.
  ignored_.assign(static_cast<std::size_t>(links * links), 0);
  const auto ignore = [&](int a, int b) {
    ignored_[static_cast<std::size_t>(a * links + b)] = 1;
    ignored_[static_cast<std::size_t>(b * links + a)] = 1;
  };
  for (int a = 0; a < links; ++a) {
    for (int b = a; b < links && b <= a + 1; ++b) ignore(a, b);
  }
  const auto link_index = [&](const std::string& name) {
    if (name == chain_.base_link) return 0;
    if (name == chain_.camera_link) return n;
    for (int i = 0; i < n; ++i) {
      if (chain_.joints[static_cast<std::size_t>(i)].child_link == name) return i + 1;
    }
    throw std::invalid_argument("SerialArm: self_collision_ignored_links: unknown link '" + name +
                                "'");
  };
  for (const auto& [a, b] : config_.self_collision_ignored_links)
    ignore(link_index(a), link_index(b));
  if (config_.ignore_pairs_colliding_at_reference) {
    const Configuration q_ref = clamp_to_limits(Configuration::Zero(n));
    std::vector<CollisionSphere> spheres(static_cast<std::size_t>(sphere_count_));
    world_spheres(q_ref, spheres.data());
    const double margin = config_.self_collision_margin_m;
    for (int a = 0; a < links; ++a) {
      for (int b = a + 2; b < links; ++b) {
        bool hit = false;
        for (int s = sphere_begin_[static_cast<std::size_t>(a)];
             !hit && s < sphere_begin_[static_cast<std::size_t>(a) + 1]; ++s) {
          for (int t = sphere_begin_[static_cast<std::size_t>(b)];
               !hit && t < sphere_begin_[static_cast<std::size_t>(b) + 1]; ++t) {
            const double r = spheres[static_cast<std::size_t>(s)].radius_m +
                             spheres[static_cast<std::size_t>(t)].radius_m - margin;
            hit = r > 0.0 && (spheres[static_cast<std::size_t>(s)].center_W -
                              spheres[static_cast<std::size_t>(t)].center_W)
                                     .squaredNorm() < r * r;
          }
        }
        if (hit) ignore(a, b);
      }
    }
  }
}

std::shared_ptr<const SerialArm> SerialArm::from_urdf(const std::filesystem::path& file,
                                                      const std::string& camera_link,
                                                      SerialArmConfig config) {
  return std::make_shared<const SerialArm>(load_urdf_chain(file, camera_link), std::move(config));
}

const std::string& SerialArm::link_name(int link) const {
  return link == 0 ? chain_.base_link
                   : chain_.joints[static_cast<std::size_t>(link - 1)].child_link;
}

bool SerialArm::is_valid(const Configuration& q) const {
  return q.size() == chain_.dof() && q.allFinite();
}

bool SerialArm::within_bounds(const Configuration& q) const {
  return is_valid(q) && (q.array() >= lower_.array()).all() && (q.array() <= upper_.array()).all();
}

Configuration SerialArm::clamp_to_limits(const Configuration& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

inline void SerialArm::step(int joint, double q, Mat3& R, Vec3& p) const {
  const JointKinematics& k = kin_[static_cast<std::size_t>(joint)];
  if (k.prismatic) {
    p.noalias() += R * (k.p0 + k.R0 * (k.axis * q));
    R = R * k.R0;
    return;
  }
  const double c = std::cos(q), s = std::sin(q);
  const Mat3 M = c * k.R0 + s * k.R0_K + (1.0 - c) * k.R0_aa;  // R0 * Rot(axis, q)
  p.noalias() += R * k.p0;
  R = R * M;
}

void SerialArm::camera_fk(const double* q, Mat3& R_W_B, Vec3& p_W_B, Vec3* axes_W,
                          Vec3* origins_W) const {
  Mat3 R = R_W_base_;
  Vec3 p = p_W_base_;
  const int n = chain_.dof();
  for (int i = 0; i < n; ++i) {
    step(i, q[i], R, p);
    if (axes_W != nullptr) {
      axes_W[i] = R * kin_[static_cast<std::size_t>(i)].axis;
      origins_W[i] = p;
    }
  }
  p_W_B = p + R * p_last_camera_;
  R_W_B = R * R_last_camera_;
}

Isometry3 SerialArm::camera_body_pose(const Configuration& q) const {
  Mat3 R;
  Vec3 p;
  camera_fk(q.data(), R, p, nullptr, nullptr);
  Isometry3 T = Isometry3::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

void SerialArm::link_poses(const Configuration& q, std::vector<Isometry3>& T_W_L) const {
  const int n = chain_.dof();
  T_W_L.resize(static_cast<std::size_t>(n) + 1);
  Mat3 R = R_W_base_;
  Vec3 p = p_W_base_;
  T_W_L[0] = config_.T_W_base;
  for (int i = 0; i < n; ++i) {
    step(i, q[i], R, p);
    Isometry3& T = T_W_L[static_cast<std::size_t>(i) + 1];
    T.setIdentity();
    T.linear() = R;
    T.translation() = p;
  }
}

void SerialArm::camera_jacobian(const Configuration& q, Jacobian& J) const {
  const int n = chain_.dof();
  if (J.cols() != n) J.resize(6, n);
  Mat3 R_B;
  Vec3 p_B;
  camera_fk_jacobian(q.data(), J, R_B, p_B);
}

void SerialArm::camera_fk_jacobian(const double* q, Jacobian& J, Mat3& R_W_B, Vec3& p_W_B) const {
  const int n = chain_.dof();
  Mat3 R = R_W_base_;
  Vec3 p = p_W_base_;
  for (int i = 0; i < n; ++i) {  // origins into the top rows, axes into the bottom rows
    step(i, q[i], R, p);
    J.col(i).head<3>() = p;
    J.col(i).tail<3>() = R * kin_[static_cast<std::size_t>(i)].axis;
  }
  p_W_B = p + R * p_last_camera_;
  R_W_B = R * R_last_camera_;
  for (int i = 0; i < n; ++i) {
    const Vec3 z = J.col(i).tail<3>();
    if (kin_[static_cast<std::size_t>(i)].prismatic) {
      J.col(i).head<3>() = z;
      J.col(i).tail<3>().setZero();
    } else {
      const Vec3 o = J.col(i).head<3>();
      J.col(i).head<3>() = z.cross(p_W_B - o);
    }
  }
}

SerialArm::Jacobian SerialArm::camera_jacobian(const Configuration& q) const {
  Jacobian J(6, chain_.dof());
  camera_jacobian(q, J);
  return J;
}

SerialArm::CameraPoseError SerialArm::camera_pose_error(const Configuration& q,
                                                        const Isometry3& T_W_C) const {
  Mat3 R;
  Vec3 p;
  camera_fk(q.data(), R, p, nullptr, nullptr);
  CameraPoseError e;
  e.position_m = (p - T_W_C.translation()).norm();
  // Optical z = body x.
  direction_error(R.col(0).normalized(), T_W_C.linear().col(2).normalized(), e.direction_rad);
  return e;
}

Configuration SerialArm::interpolate(const Configuration& a, const Configuration& b,
                                     double t) const {
  // Clamped between the endpoints, so the path stays within limits despite rounding and hits
  // both ends exactly.
  Configuration q = (1.0 - t) * a + t * b;
  return q.cwiseMax(a.cwiseMin(b)).cwiseMin(a.cwiseMax(b));
}

namespace {

int path_pieces(const Configuration& a, const Configuration& b, double max_step) {
  const double m = (b - a).cwiseAbs().maxCoeff();
  if (!std::isfinite(m)) return 1;
  return std::clamp(static_cast<int>(std::ceil(m / max_step)), 1, 4096);
}

}  // namespace

double SerialArm::path_length(const Configuration& a, const Configuration& b) const {
  const int pieces = path_pieces(a, b, config_.path_piece_max_joint_step);
  if (pieces == 1) return distance(a, b);
  Isometry3 prev = camera_body_pose(a);
  double total = 0.0;
  for (int k = 1; k <= pieces; ++k) {
    const Isometry3 next =
        camera_body_pose(k == pieces ? b : interpolate(a, b, static_cast<double>(k) / pieces));
    total += pose_distance_me(prev, next, 0.5);
    prev = next;
  }
  return total;
}

double SerialArm::parameter_at(const Configuration& a, const Configuration& b,
                               double fraction) const {
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (fraction <= 0.0) return 0.0;
  if (fraction >= 1.0) return 1.0;
  const int pieces = path_pieces(a, b, config_.path_piece_max_joint_step);
  if (pieces == 1) return fraction;
  Scratch<double, 256> lengths_buffer(static_cast<std::size_t>(pieces));
  double* lengths = lengths_buffer.data();
  Isometry3 prev = camera_body_pose(a);
  double total = 0.0;
  for (int k = 1; k <= pieces; ++k) {  // the same sums as path_length
    const Isometry3 next =
        camera_body_pose(k == pieces ? b : interpolate(a, b, static_cast<double>(k) / pieces));
    lengths[k - 1] = pose_distance_me(prev, next, 0.5);
    total += lengths[k - 1];
    prev = next;
  }
  if (!(total > 0.0)) return fraction;
  double remaining = fraction * total;
  for (int k = 0; k < pieces; ++k) {
    if (remaining <= lengths[k] && lengths[k] > 0.0) {
      return std::min(1.0, (k + remaining / lengths[k]) / pieces);
    }
    remaining -= lengths[k];
  }
  return 1.0;
}

int SerialArm::motion_check_steps(const Configuration& a, const Configuration& b, double t_max,
                                  double voxel_size_m) const {
  double bound = 0.0;
  for (int i = 0; i < chain_.dof(); ++i) {
    bound += std::abs(b[i] - a[i]) * reach_[static_cast<std::size_t>(i)];
  }
  bound *= std::max(0.0, t_max);
  double spacing = config_.check_spacing_m;
  if (voxel_size_m > 0.0) spacing = std::min(spacing, 0.5 * voxel_size_m);
  const double steps = std::ceil(bound / spacing);
  if (!std::isfinite(steps) || steps > static_cast<double>(INT_MAX / 2)) return INT_MAX / 2;
  return std::max(1, static_cast<int>(steps));
}

std::optional<Configuration> SerialArm::configuration_for_camera_pose(
    const Isometry3& T_W_C, const Configuration& seed) const {
  if (!is_valid_pose(T_W_C, 1e-6)) return std::nullopt;
  const int n = chain_.dof();
  const Vec3 p_star = T_W_C.translation();
  const Vec3 d_star = T_W_C.linear().col(2).normalized();
  const double w = config_.ik_direction_weight_m;
  const double tol_p = config_.ik_position_tolerance_m;
  const double tol_d = config_.ik_direction_tolerance_rad;
  if ((p_star - joint0_origin_W_).norm() > camera_reach_m_ + tol_p) return std::nullopt;

  Configuration q_seed =
      is_valid(seed) ? clamp_to_limits(seed) : Configuration(0.5 * (lower_ + upper_));

  // Scratch, once per call.
  Jacobian J(6, n), J_new(6, n);
  Eigen::Matrix<double, 5, Eigen::Dynamic> A(5, n);
  Configuration q(n), q_new(n), dq(n);

  struct Eval {
    Vec3 e_p;
    Vec3 e_w;
    Vec3 d;
    double angle = 0.0;
    double cost = 0.0;
  };
  const auto evaluate = [&](const Configuration& x, Jacobian& Jx, Eval& e) {
    Mat3 R_B;
    Vec3 p_B;
    camera_fk_jacobian(x.data(), Jx, R_B, p_B);
    e.e_p = p_star - p_B;
    e.d = R_B.col(0);
    e.e_w = direction_error(e.d, d_star, e.angle);
    e.cost = e.e_p.squaredNorm() + w * w * e.angle * e.angle;
  };
  const auto converged = [&](const Eval& e) { return e.e_p.norm() <= tol_p && e.angle <= tol_d; };

  // One Levenberg-Marquardt descent from q (in/out); true when it met the tolerances.
  const auto descend = [&](Configuration& x) {
    Eval e, e_new;
    evaluate(x, J, e);
    double lambda = 1e-4;
    for (int it = 0; it < config_.ik_max_iterations; ++it) {
      if (converged(e)) return true;
      Vec3 u, v;
      perpendicular_basis(e.d, u, v);
      A.topRows<3>() = J.topRows<3>();
      A.row(3) = w * (u.transpose() * J.bottomRows<3>());
      A.row(4) = w * (v.transpose() * J.bottomRows<3>());
      Eigen::Matrix<double, 5, 1> err;
      err << e.e_p, w * u.dot(e.e_w), w * v.dot(e.e_w);
      // Joints at a limit that the step would push further out are held (their column dropped)
      // and the step solved again.
      for (int pass = 0; pass < 2; ++pass) {
        Eigen::Matrix<double, 5, 5> H = A * A.transpose();
        H.diagonal().array() += lambda;
        dq.noalias() = A.transpose() * H.llt().solve(err);
        if (pass == 1) break;
        bool held = false;
        for (int i = 0; i < n; ++i) {
          if ((x[i] >= upper_[i] && dq[i] > 0.0) || (x[i] <= lower_[i] && dq[i] < 0.0)) {
            A.col(i).setZero();
            held = true;
          }
        }
        if (!held) break;
      }
      const double largest = dq.cwiseAbs().maxCoeff();
      if (!std::isfinite(largest)) return false;
      if (largest > config_.ik_max_step_rad) dq *= config_.ik_max_step_rad / largest;
      q_new = (x + dq).cwiseMax(lower_).cwiseMin(upper_);
      evaluate(q_new, J_new, e_new);
      if (e_new.cost < e.cost) {
        x = q_new;
        e = e_new;
        J.swap(J_new);
        lambda = std::max(lambda * 0.1, 1e-9);
      } else {
        lambda *= 10.0;
        if (lambda > 1e6) return false;  // no descent direction left: a local minimum or a limit
      }
    }
    return converged(e);
  };

  // Verified result: within limits and within tolerance by an independent FK.
  const auto accept = [&](const Configuration& x) -> bool {
    if (!within_bounds(x)) return false;
    const CameraPoseError err = camera_pose_error(x, T_W_C);
    if (!(err.position_m <= tol_p && err.direction_rad <= tol_d)) return false;
    // The redundancy buys another solution where this one folds the arm onto itself.
    return !config_.ik_avoids_self_collision || !in_self_collision(x);
  };

  // The free roll of a solution is turned back to the seed camera's where the limits allow:
  // a long descent or a random start leaves it anywhere, and eq. 1 counts every turn.
  const Vec3 y_seed = camera_body_pose(q_seed).linear().col(1);
  const auto keep_roll = [&](Configuration& x) {
    if (!config_.ik_keeps_seed_roll) return;
    Configuration aligned = x;
    if (align_roll(aligned, T_W_C, y_seed) && accept(aligned)) x = aligned;
  };

  q = q_seed;
  if (descend(q) && accept(q)) {
    keep_roll(q);
    return q;
  }

  // Deterministic restarts: a generator seeded from the target and the seed, starts moving from
  // the seed towards uniform random configurations (the first ones stay near the seed).
  std::uint64_t h = 0x5EEDULL;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) h = mix(h, T_W_C.matrix()(r, c));
  }
  for (int i = 0; i < n; ++i) h = mix(h, q_seed[i]);
  SplitMix64 rng(h);
  for (int attempt = 0; attempt < config_.ik_restarts; ++attempt) {
    const double blend = std::min(1.0, (attempt + 1) / 4.0);
    for (int i = 0; i < n; ++i) {
      const double random = lower_[i] + rng.uniform01() * (upper_[i] - lower_[i]);
      q[i] = q_seed[i] + blend * (random - q_seed[i]);
    }
    q = clamp_to_limits(q);
    if (descend(q) && accept(q)) {
      keep_roll(q);
      return q;
    }
  }
  return std::nullopt;
}

bool SerialArm::align_roll(Configuration& q, const Isometry3& T_W_C, const Vec3& y_ref_W) const {
  const int n = chain_.dof();
  const Vec3 d = T_W_C.linear().col(2).normalized();  // optical z = body x
  Vec3 y = y_ref_W - y_ref_W.dot(d) * d;
  if (y.norm() < 1e-6) return false;  // the seed looked along the new axis: no roll to keep
  y.normalize();
  if (has_roll_joint_) {
    // The roll from the camera's y to the wanted y about the optical axis, then the joint value
    // nearest to it (modulo 2 pi) inside the limits.
    const Mat3 R_B = camera_body_pose(q).linear();
    const Vec3 x = R_B.col(0);
    const Vec3 y_now = R_B.col(1);
    const double roll = std::atan2(x.dot(y_now.cross(y)), y_now.dot(y));
    const int j = n - 1;
    const double wanted = q[j] + roll_joint_sign_ * roll;
    double best = q[j];
    double best_miss = std::abs(roll);
    for (int k = -2; k <= 2; ++k) {
      const double candidate = wanted + 2.0 * M_PI * k;
      const double reachable = std::clamp(candidate, lower_[j], upper_[j]);
      const double miss = std::abs(reachable - candidate);
      if (miss < best_miss - 1e-12) {
        best = reachable;
        best_miss = miss;
      }
    }
    if (best == q[j]) return false;
    q[j] = best;
    return true;
  }
  Mat3 R_goal;
  R_goal.col(0) = d;
  R_goal.col(1) = y;
  R_goal.col(2) = d.cross(y);
  const Vec3 p_goal = T_W_C.translation();
  Jacobian J(6, n);
  Eigen::Matrix<double, 6, 1> err;
  const double tol_p = config_.ik_position_tolerance_m;
  const double tol_r = config_.ik_direction_tolerance_rad;
  for (int it = 0; it < config_.ik_max_iterations; ++it) {
    const Isometry3 T = camera_body_pose(q);
    const Eigen::AngleAxisd e_R(R_goal * T.linear().transpose());
    err.head<3>() = p_goal - T.translation();
    err.tail<3>() = e_R.angle() * e_R.axis();
    if (err.head<3>().norm() <= tol_p && e_R.angle() <= tol_r) return true;
    camera_jacobian(q, J);
    Eigen::Matrix<double, 6, 6> H = J * J.transpose();
    H.diagonal().array() += 1e-6;
    Configuration dq = J.transpose() * H.ldlt().solve(err);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(largest)) return false;
    if (largest > config_.ik_max_step_rad) dq *= config_.ik_max_step_rad / largest;
    q = (q + dq).cwiseMax(lower_).cwiseMin(upper_);
  }
  return false;
}

void SerialArm::world_spheres(const Configuration& q, CollisionSphere* out) const {
  Mat3 R = R_W_base_;
  Vec3 p = p_W_base_;
  int k = 0;
  for (const LinkSphere& s : link_spheres_[0]) out[k++] = {p + R * s.center_L, s.radius_m};
  for (int i = 0; i < chain_.dof(); ++i) {
    step(i, q[i], R, p);
    for (const LinkSphere& s : link_spheres_[static_cast<std::size_t>(i) + 1]) {
      out[k++] = {p + R * s.center_L, s.radius_m};
    }
  }
}

void SerialArm::collision_spheres(const Configuration& q, std::vector<CollisionSphere>& out) const {
  out.resize(static_cast<std::size_t>(sphere_count_));
  world_spheres(q, out.data());
}

bool SerialArm::self_collision_checked(int link_a, int link_b) const {
  const int links = link_count();
  if (link_a < 0 || link_b < 0 || link_a >= links || link_b >= links) return false;
  return ignored_[static_cast<std::size_t>(link_a * links + link_b)] == 0;
}

bool SerialArm::in_self_collision(const Configuration& q) const {
  const int links = link_count();
  // Uninitialized scratch (Eigen's fixed-size types do not initialize): xyz centre, w radius.
  Scratch<Eigen::Vector4d, 512> spheres_buffer(static_cast<std::size_t>(sphere_count_));
  Scratch<Vec3, 64> bounds_buffer(static_cast<std::size_t>(links));
  Eigen::Vector4d* spheres = spheres_buffer.data();
  Vec3* bound_W = bounds_buffer.data();
  {
    Mat3 R = R_W_base_;
    Vec3 p = p_W_base_;
    int k = 0;
    for (int l = 0; l < links; ++l) {
      if (l > 0) step(l - 1, q[l - 1], R, p);
      bound_W[l] = p + R * link_bound_[static_cast<std::size_t>(l)].center_L;
      for (const LinkSphere& s : link_spheres_[static_cast<std::size_t>(l)]) {
        spheres[k].head<3>() = p + R * s.center_L;
        spheres[k].w() = s.radius_m;
        ++k;
      }
    }
  }
  const double margin = config_.self_collision_margin_m;
  for (int a = 0; a < links; ++a) {
    const int a0 = sphere_begin_[static_cast<std::size_t>(a)];
    const int a1 = sphere_begin_[static_cast<std::size_t>(a) + 1];
    if (a0 == a1) continue;
    for (int b = a + 2; b < links; ++b) {
      if (ignored_[static_cast<std::size_t>(a * links + b)] != 0) continue;
      const int b0 = sphere_begin_[static_cast<std::size_t>(b)];
      const int b1 = sphere_begin_[static_cast<std::size_t>(b) + 1];
      if (b0 == b1) continue;
      const double rb = link_bound_[static_cast<std::size_t>(a)].radius_m +
                        link_bound_[static_cast<std::size_t>(b)].radius_m - margin;
      if (rb <= 0.0 || (bound_W[a] - bound_W[b]).squaredNorm() >= rb * rb) continue;
      for (int s = a0; s < a1; ++s) {
        for (int t = b0; t < b1; ++t) {
          const double r = spheres[s].w() + spheres[t].w() - margin;
          if (r > 0.0 && (spheres[s].head<3>() - spheres[t].head<3>()).squaredNorm() < r * r) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

Configuration SerialArm::random_configuration(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Configuration q(chain_.dof());
  for (int i = 0; i < chain_.dof(); ++i) {
    q[i] = std::min(upper_[i], lower_[i] + unit(rng) * (upper_[i] - lower_[i]));
  }
  return q;
}

}  // namespace vantage::robot
