// Fuzz target: a URDF robot description, as the arm reads it (urdfdom, then the chain to the
// link "camera"). Contract: a chain whose joints have finite limits (lower <= upper) and unit
// axes, or RobotDescriptionError with one line.
#include <cmath>

#include "fuzz_support.hpp"
#include "vantage/robot/serial_chain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_value_or<robot::RobotDescriptionError>(
      [&] {
        const robot::SerialChain chain = robot::parse_urdf_chain(text, "fuzz.urdf", "camera");
        for (const robot::ChainJoint& j : chain.joints) {
          if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || j.lower > j.upper)
            fuzz::violated("urdf: joint " + j.name + " has bad limits");
          if (!j.axis_J.allFinite() || std::abs(j.axis_J.norm() - 1.0) > 1e-9)
            fuzz::violated("urdf: joint " + j.name + " has no unit axis");
          if (!j.T_parent_joint.matrix().allFinite())
            fuzz::violated("urdf: joint " + j.name + " has a non-finite origin");
        }
      },
      "urdf");
  return 0;
}
