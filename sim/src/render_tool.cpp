#include "vantage/sim/render_tool.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <vector>

#include "vantage/common/file_io.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim {

bool parse_pose_csv(const std::string& text, Isometry3& T_W_B) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string field = text.substr(start, end - start);
    field.erase(0, field.find_first_not_of(" \t"));
    field.erase(field.find_last_not_of(" \t") + 1);
    double v = 0.0;
    const char* first = field.data();
    const char* last = field.data() + field.size();
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (field.empty() || ec != std::errc() || ptr != last || !std::isfinite(v)) return false;
    values.push_back(v);
    start = end + 1;
  }
  if (values.size() != 6) return false;
  T_W_B = make_pose(Vec3(values[0], values[1], values[2]), Vec3(values[3], values[4], values[5]));
  return true;
}

int render_command(const std::filesystem::path& scene_file, const std::string& pose_csv,
                   const std::filesystem::path& out_dir, std::ostream& err) {
  Isometry3 T_W_B;
  if (!parse_pose_csv(pose_csv, T_W_B)) {
    err << "--pose: expected six comma-separated finite numbers x,y,z,roll,pitch,yaw (m, rad), "
           "got '"
        << pose_csv << "'\n";
    return 2;
  }
  try {
    const Scene scene = load_scene(scene_file);
    const DepthCamera camera(scene);
    DepthFrame frame;
    camera.render(optical_from_body(T_W_B), frame);
    const CameraIntrinsics& K = camera.intrinsics();
    std::vector<Rgb8> depth_rgb(frame.depth_m.size());
    std::vector<std::uint16_t> depth_mm(frame.depth_m.size());
    for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
      const double z = frame.depth_m[i];
      if (z > 0.0) {
        depth_rgb[i] = turbo_colormap((z - K.min_range_m) / (K.max_range_m - K.min_range_m));
        depth_mm[i] = static_cast<std::uint16_t>(std::clamp(std::lround(z * 1000.0), 1L, 65535L));
      } else {
        depth_rgb[i] = {0, 0, 0};
        depth_mm[i] = 0;
      }
    }
    std::filesystem::create_directories(out_dir);
    write_png_rgb8(out_dir / "depth.png", K.width_px, K.height_px, depth_rgb);
    write_png_rgb8(out_dir / "color.png", K.width_px, K.height_px, frame.color);
    write_png_gray16(out_dir / "depth_mm.png", K.width_px, K.height_px, depth_mm);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace vantage::sim
