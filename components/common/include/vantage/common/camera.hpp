// The pinhole depth camera model and the frame it produces. Thread safety: plain values.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "vantage/common/geometry.hpp"

namespace vantage {

// Pinhole intrinsics in pixels; the Kinect-like defaults of the paper's simulation.
// Pixel (u, v) has its centre at integer coordinates; u right, v down (optical frame).
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 525.0;
  double fy_px = 525.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
  double min_range_m = 0.5;  // z-depth below this gives no reading
  double max_range_m = 4.0;  // z-depth above this gives no reading

  // Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
  // Optical-frame point at z-depth z_m through pixel (u, v).
  Vec3 unproject(double u_px, double v_px, double z_m) const {
    return {(u_px - cx_px) / fx_px * z_m, (v_px - cy_px) / fy_px * z_m, z_m};
  }
  // Pixel coordinates of an optical-frame point with p_C.z() > 0.
  Eigen::Vector2d project(const Vec3& p_C) const {
    return {fx_px * p_C.x() / p_C.z() + cx_px, fy_px * p_C.y() / p_C.z() + cy_px};
  }
  // Scales the image size and focal lengths by `factor` (e.g. 0.25 for 160 x 120), keeping the
  // field of view.
  CameraIntrinsics scaled(double factor) const;
  std::size_t pixel_count() const { return static_cast<std::size_t>(width_px) * height_px; }
};

// A depth sensor's noise, sigma_z(z) = base + quadratic * (z - offset)^2 (m): a Kinect-like
// model. The simulated camera draws its noise from it; change detection weighs residuals by it.
struct DepthNoiseModel {
  double sigma_base_m = 0.0012;
  double sigma_quadratic_per_m2 = 0.0019;  // 1/m: sigma grows with (z - offset)^2
  double sigma_offset_m = 0.4;
  // Sigma (m) at z-depth z_m.
  double sigma_m(double z_m) const {
    const double d = z_m - sigma_offset_m;
    return sigma_base_m + sigma_quadratic_per_m2 * d * d;
  }
};

// One depth image with its pose. depth_m is row-major (index v * width + u), z-depth in metres,
// 0 where there is no reading. color and object_id are either empty or one entry per pixel.
struct DepthFrame {
  CameraIntrinsics intrinsics;
  Isometry3 T_W_C = Isometry3::Identity();  // optical frame -> world
  double stamp_s = 0.0;                     // capture time (virtual or real), seconds
  std::uint64_t sequence = 0;               // frame counter of the producing camera
  std::vector<float> depth_m;
  std::vector<std::array<std::uint8_t, 3>> color;  // linear RGB, 0..255
  std::vector<std::int32_t> object_id;             // -1: no hit; else the scene object index

  float depth_at(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * intrinsics.width_px + u];
  }
};

using DepthFramePtr = std::shared_ptr<const DepthFrame>;

}  // namespace vantage
