// URDF -> SerialChain with urdfdom. Every RobotDescriptionError is one line
// "<file>: <element>: <what is wrong>".
#include "vantage/robot/serial_chain.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

namespace vantage::robot {
namespace {

std::string in_quotes(const std::string& s) {
  return "'" + s + "'";
}

[[noreturn]] void fail(const std::string& source, const std::string& element,
                       const std::string& what) {
  throw RobotDescriptionError(source + ": " + element + ": " + what);
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Isometry3 to_isometry(const urdf::Pose& p) {
  Isometry3 T = Isometry3::Identity();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  T.linear() =
      Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return T;
}

// Captures urdfdom's error messages (console_bridge) while one parse runs, and forwards every
// message to the handler that was installed before, so the console output stays as it was.
// console_bridge's handler is process-global: parses are serialized by a mutex (configure time
// only, never a real-time path).
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  explicit CapturingHandler(console_bridge::OutputHandler* previous) : previous_(previous) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) {
      first_error_ = text;
    }
    if (previous_ != nullptr) previous_->log(text, level, filename, line);
  }
  const std::string& first_error() const { return first_error_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string first_error_;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml,
                                                 const std::string& source) {
  static std::mutex console_mutex;
  std::lock_guard<std::mutex> lock(console_mutex);
  console_bridge::OutputHandler* const previous = console_bridge::getOutputHandler();
  CapturingHandler capture(previous);
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    console_bridge::useOutputHandler(previous);
    fail(source, "robot", std::string("malformed URDF: ") + e.what());
  }
  console_bridge::useOutputHandler(previous);
  if (!model) {
    std::string why = capture.first_error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    for (char& c : why) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    fail(source, "robot", "malformed URDF" + (why.empty() ? std::string() : ": " + why));
  }
  return model;
}

// Mass properties of one URDF link expressed in the body frame F (T_F_L: link in F).
Inertial inertial_in(const urdf::Inertial& in, const Isometry3& T_F_L) {
  Inertial out;
  out.mass_kg = in.mass;
  const Isometry3 T_F_I = T_F_L * to_isometry(in.origin);
  out.com_L = T_F_I.translation();
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.inertia_com_L = T_F_I.linear() * I * T_F_I.linear().transpose();
  return out;
}

// Combines two bodies' mass properties given in one frame (parallel-axis theorem).
Inertial combine(const Inertial& a, const Inertial& b) {
  Inertial out;
  out.mass_kg = a.mass_kg + b.mass_kg;
  if (out.mass_kg > 0.0) {
    out.com_L = (a.mass_kg * a.com_L + b.mass_kg * b.com_L) / out.mass_kg;
  } else {
    out.com_L = 0.5 * (a.com_L + b.com_L);
  }
  const auto shifted = [&](const Inertial& x) {
    const Vec3 d = x.com_L - out.com_L;
    return Mat3(x.inertia_com_L +
                x.mass_kg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  out.inertia_com_L = shifted(a) + shifted(b);
  return out;
}

LinkShape to_shape(const urdf::Geometry& g, const Isometry3& T_F_S, const std::string& source,
                   const std::string& link, const char* what) {
  LinkShape s;
  s.T_L_S = T_F_S;
  const std::string element = "link " + in_quotes(link);
  switch (g.type) {
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(g);
      s.kind = LinkShape::Kind::kSphere;
      s.size_m = Vec3(sphere.radius, 0.0, 0.0);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(g);
      s.kind = LinkShape::Kind::kCylinder;
      s.size_m = Vec3(cyl.radius, cyl.length, 0.0);
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(g);
      s.kind = LinkShape::Kind::kBox;
      s.size_m = Vec3(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::MESH:
    default:
      fail(source, element, std::string(what) + ": mesh geometry not supported, use primitives");
  }
  if (!s.size_m.allFinite() || (s.size_m.array() < 0.0).any()) {
    fail(source, element, std::string(what) + ": negative or non-finite shape size");
  }
  return s;
}

// One rigid body of the chain: the base group or a movable joint's child link group.
struct Body {
  Inertial inertial;
  std::vector<LinkShape> collision;
  std::vector<LinkShape> visual;
};

// Adds URDF link `link` (at T_F_L in the body frame F) to body.
void add_link(const urdf::Link& link, const Isometry3& T_F_L, const std::string& source,
              Body& body) {
  if (link.inertial) {
    if (!(link.inertial->mass >= 0.0) || !std::isfinite(link.inertial->mass)) {
      fail(source, "link " + in_quotes(link.name),
           "negative or non-finite mass " + number(link.inertial->mass));
    }
    body.inertial = combine(body.inertial, inertial_in(*link.inertial, T_F_L));
  }
  for (const auto& c : link.collision_array) {
    if (c && c->geometry) {
      body.collision.push_back(
          to_shape(*c->geometry, T_F_L * to_isometry(c->origin), source, link.name, "collision"));
    }
  }
  for (const auto& v : link.visual_array) {
    if (v && v->geometry) {
      body.visual.push_back(
          to_shape(*v->geometry, T_F_L * to_isometry(v->origin), source, link.name, "visual"));
    }
  }
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

}  // namespace

SerialChain parse_urdf_chain(const std::string& urdf_xml, const std::string& source,
                             const std::string& camera_link) {
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(urdf_xml, source);
  // urdfdom links hold their children by shared_ptr: a joint loop (which it accepts) would keep
  // the links alive forever. Cut every link's ties when done, whatever the outcome.
  struct TieCutter {
    const urdf::ModelInterfaceSharedPtr& model;
    ~TieCutter() {
      for (auto& [name, link] : model->links_) {
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
    }
  } cut_ties{model};
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) fail(source, "robot", "no root link");
  const urdf::LinkConstSharedPtr camera = model->getLink(camera_link);
  if (!camera) fail(source, "link " + in_quotes(camera_link), "not found");

  // The joints on the path root -> camera, and every joint's type.
  // urdfdom accepts some joint loops (a link its own ancestor): walking up must end in as many
  // steps as there are links.
  std::set<std::string> on_path;
  std::size_t steps = 0;
  for (urdf::LinkConstSharedPtr l = camera; l && l->parent_joint; l = l->getParent()) {
    if (++steps > model->links_.size())
      fail(source, "link " + in_quotes(camera_link), "its joints form a loop: not a tree");
    on_path.insert(l->parent_joint->name);
  }

  SerialChain chain;
  chain.robot_name = model->getName();
  chain.source = source;
  chain.base_link = root->name;
  chain.camera_link = camera_link;

  // Depth-first over the tree from the root. A link belongs to the body of the nearest movable
  // joint above it (the base body, index -1, above the first); T_F_L is its frame in that body.
  std::vector<Body> bodies(1);  // bodies[0] = base, bodies[i + 1] = joint i's
  struct Visit {
    urdf::LinkConstSharedPtr link;
    int body;  // index into bodies
    Isometry3 T_F_L;
  };
  std::vector<Visit> stack{{root, 0, Isometry3::Identity()}};
  std::set<std::string> visited;
  bool camera_seen = false;
  while (!stack.empty()) {
    const Visit v = stack.back();
    stack.pop_back();
    const urdf::Link& link = *v.link;
    if (!visited.insert(link.name).second)
      fail(source, "link " + in_quotes(link.name), "reached twice: the joints form a loop");
    add_link(link, v.T_F_L, source, bodies[static_cast<std::size_t>(v.body)]);
    if (link.name == camera_link) {
      camera_seen = true;
      chain.T_last_camera = v.T_F_L;
    }
    std::string movable_on_path;
    std::vector<std::string> movable_off_path;
    for (const auto& j : link.child_joints) {
      const bool movable = j->type != urdf::Joint::FIXED;
      if (on_path.count(j->name) != 0 && movable) movable_on_path = j->name;
      if (on_path.count(j->name) == 0 && movable) movable_off_path.push_back(j->name);
    }
    if (!movable_off_path.empty()) {
      if (!movable_on_path.empty()) {
        fail(source, "link " + in_quotes(link.name),
             "two movable child joints (" + in_quotes(movable_on_path) + ", " +
                 in_quotes(movable_off_path.front()) + "): not one chain to the camera " +
                 in_quotes(camera_link));
      }
      fail(source, "link " + in_quotes(link.name),
           "movable child joint " + in_quotes(movable_off_path.front()) +
               " is off the path to the camera " + in_quotes(camera_link) +
               ": not one chain to the camera");
    }
    // Children in reverse so that the stack visits them in the URDF's order.
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it) {
      const urdf::Joint& j = **it;
      const std::string element = "joint " + in_quotes(j.name);
      const urdf::LinkConstSharedPtr child = model->getLink(j.child_link_name);
      if (!child)
        fail(source, element, "child link " + in_quotes(j.child_link_name) + " not found");
      const Isometry3 T_F_J = v.T_F_L * to_isometry(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::FIXED) {
        stack.push_back({child, v.body, T_F_J});
        continue;
      }
      if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::PRISMATIC) {
        fail(source, element,
             std::string(type_name(j.type)) +
                 " joint not supported (an arm's joints are revolute or prismatic with limits, "
                 "or fixed)");
      }
      if (j.mimic) fail(source, element, "mimic joints not supported");
      if (!j.limits) fail(source, element, "no <limit>");
      const double lower = j.limits->lower, upper = j.limits->upper;
      if (!std::isfinite(lower) || !std::isfinite(upper)) {
        fail(source, element, "non-finite limit");
      }
      if (lower > upper) {
        fail(source, element, "lower limit " + number(lower) + " above upper " + number(upper));
      }
      const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
      if (!axis.allFinite() || !(axis.norm() > 1e-9)) fail(source, element, "zero axis");
      ChainJoint cj;
      cj.name = j.name;
      cj.child_link = j.child_link_name;
      cj.type = j.type == urdf::Joint::REVOLUTE ? JointType::kRevolute : JointType::kPrismatic;
      cj.T_parent_joint = T_F_J;
      cj.axis_J = axis.normalized();
      cj.lower = lower;
      cj.upper = upper;
      cj.velocity_limit = j.limits->velocity;
      cj.effort_limit = j.limits->effort;
      cj.damping = j.dynamics ? j.dynamics->damping : 0.0;
      if (static_cast<int>(bodies.size()) - 1 != chain.dof() ||
          v.body != static_cast<int>(bodies.size()) - 1) {
        // Movable joints are on the path only, so they come in chain order.
        fail(source, element, "internal: movable joint out of chain order");
      }
      chain.joints.push_back(std::move(cj));
      bodies.emplace_back();
      stack.push_back({child, static_cast<int>(bodies.size()) - 1, Isometry3::Identity()});
    }
  }
  if (!camera_seen) fail(source, "link " + in_quotes(camera_link), "not reached from the root");
  if (chain.joints.empty()) {
    fail(source, "link " + in_quotes(camera_link),
         "no movable joint between the root " + in_quotes(root->name) + " and it");
  }

  chain.base_inertial = bodies[0].inertial;
  chain.base_collision = std::move(bodies[0].collision);
  chain.base_visual = std::move(bodies[0].visual);
  for (std::size_t i = 0; i < chain.joints.size(); ++i) {
    chain.joints[i].inertial = bodies[i + 1].inertial;
    chain.joints[i].collision = std::move(bodies[i + 1].collision);
    chain.joints[i].visual = std::move(bodies[i + 1].visual);
  }
  return chain;
}

SerialChain load_urdf_chain(const std::filesystem::path& file, const std::string& camera_link) {
  const std::string source = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(source, "file", std::string("cannot be read: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(source, "file", "read error");
  return parse_urdf_chain(text.str(), source, camera_link);
}

}  // namespace vantage::robot
