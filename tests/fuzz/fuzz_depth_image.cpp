// Fuzz target: a camera info and a depth image as vantage_controller receives them (two XCDR1
// payloads, split by InputSplitter), through Cyclone's normalizer and reader, then
// decode_depth_image against the configured camera. Contract: a frame of the camera's size
// whose depths are 0 (no reading) or positive and finite, or a one-line rejection.
#include <cmath>

#include "fuzz_dds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vantage;
  using namespace vantage::robot_io;
  fuzz::InputSplitter in(data, size);
  const Received<RosCameraInfo> info(in.take_part(), sensor_msgs_msg_dds__CameraInfo__desc);
  const Received<RosImage> image(in.take_rest(), sensor_msgs_msg_dds__Image__desc);
  if (!info.valid() || !image.valid()) return 0;  // Cyclone drops it; no reader sees it
  const CameraIntrinsics camera = fuzz::fuzz_camera();
  DepthFrame frame;
  const std::string error = decode_depth_image(*image, *info, camera, frame);
  fuzz::check_decode(error, "depth image");
  if (error.empty()) {
    if (frame.depth_m.size() != static_cast<std::size_t>(camera.pixel_count()))
      fuzz::violated("depth image: accepted with the wrong size");
    for (const float d : frame.depth_m)
      if (!std::isfinite(d) || d < 0.0f) fuzz::violated("depth image: a bad depth was kept");
  }
  return 0;
}
