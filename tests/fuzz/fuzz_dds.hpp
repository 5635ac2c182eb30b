// What the DDS fuzz targets share: the joint names and camera the controller is configured
// with, and the receive path (Cyclone's normalizer, then its reader) of one payload.
#pragma once

#include <string>
#include <vector>

#include "cdr.hpp"
#include "fuzz_support.hpp"
#include "vantage/common/camera.hpp"
#include "vantage/robot_io/ros2_messages.hpp"

namespace vantage::fuzz {

// The arm the robot-state and trajectory targets expect (the seeds use these names).
inline const std::vector<std::string> kJointNames = {"j1", "j2", "j3"};

// A small camera, so that the fuzzer can afford whole images.
inline CameraIntrinsics fuzz_camera() {
  CameraIntrinsics c;
  c.width_px = 8;
  c.height_px = 6;
  c.fx_px = c.fy_px = 6.0;
  c.cx_px = 3.5;
  c.cy_px = 2.5;
  c.min_range_m = 0.1;
  c.max_range_m = 5.0;
  return c;
}

// A decode's result: "" (taken) or one line.
inline void check_decode(const std::string& error, std::string_view source) {
  if (error.empty()) {
    last_verdict = "accepted";
  } else {
    check_error_line(error, source);
  }
}

}  // namespace vantage::fuzz
