#include "vantage/common/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vantage {

namespace {
void check(bool ok, const char* field, const std::string& expected) {
  if (!ok) throw std::invalid_argument(std::string("camera.") + field + ": expected " + expected);
}
}  // namespace

void CameraIntrinsics::validate() const {
  check(width_px > 0 && width_px <= 16384, "width_px", "an integer in [1, 16384]");
  check(height_px > 0 && height_px <= 16384, "height_px", "an integer in [1, 16384]");
  check(std::isfinite(fx_px) && fx_px > 0, "fx_px", "a positive focal length in pixels");
  check(std::isfinite(fy_px) && fy_px > 0, "fy_px", "a positive focal length in pixels");
  check(std::isfinite(cx_px), "cx_px", "a finite principal point");
  check(std::isfinite(cy_px), "cy_px", "a finite principal point");
  check(std::isfinite(min_range_m) && min_range_m >= 0, "min_range_m", "a range >= 0 m");
  check(std::isfinite(max_range_m) && max_range_m > min_range_m, "max_range_m",
        "a finite range greater than min_range_m");
}

CameraIntrinsics CameraIntrinsics::scaled(double factor) const {
  CameraIntrinsics out = *this;
  out.width_px = std::max(1, static_cast<int>(std::lround(width_px * factor)));
  out.height_px = std::max(1, static_cast<int>(std::lround(height_px * factor)));
  out.fx_px = fx_px * factor;
  out.fy_px = fy_px * factor;
  // Pixel centres at integers: the image centre (w - 1) / 2 scales about the half-pixel offset.
  out.cx_px = (cx_px + 0.5) * factor - 0.5;
  out.cy_px = (cy_px + 0.5) * factor - 0.5;
  return out;
}

}  // namespace vantage
