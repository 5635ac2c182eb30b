// `vantage render --scene FILE --pose x,y,z,roll,pitch,yaw --out DIR`: renders a scene with the
// default depth camera (no noise) from a body pose and writes three PNGs into DIR:
//   depth.png     depth colormapped (turbo, near = blue, far = red, min..max range; black = no
//                 reading)
//   color.png     the Lambert-shaded color view
//   depth_mm.png  16-bit depth in millimetres (0 = no reading), the usual RGB-D convention
// The pose is the camera body pose (x forward, y left, z up), metres and radians.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "vantage/common/geometry.hpp"

namespace vantage::sim {

// Returns the process exit code: 0 on success, 2 for a malformed pose, 1 for a scene or I/O
// error; errors are one line on `err`. Creates out_dir when missing.
int render_command(const std::filesystem::path& scene, const std::string& pose_csv,
                   const std::filesystem::path& out_dir, std::ostream& err);

// Parses "x,y,z,roll,pitch,yaw" (six finite numbers) into a body pose; false when malformed.
bool parse_pose_csv(const std::string& text, Isometry3& T_W_B);

}  // namespace vantage::sim
