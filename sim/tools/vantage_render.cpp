// vantage_render --scene FILE --pose x,y,z,roll,pitch,yaw --out DIR
// Standalone form of `vantage render` (see vantage/sim/render_tool.hpp).
#include <iostream>
#include <string>

#include "vantage/sim/render_tool.hpp"

int main(int argc, char** argv) {
  std::string scene, pose, out;
  const char* usage = "usage: vantage_render --scene FILE --pose x,y,z,roll,pitch,yaw --out DIR\n";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << usage;
      return 0;
    }
    std::string* target = arg == "--scene"  ? &scene
                          : arg == "--pose" ? &pose
                          : arg == "--out"  ? &out
                                            : nullptr;
    if (target == nullptr) {
      std::cerr << "vantage_render: unknown argument '" << arg << "'\n" << usage;
      return 2;
    }
    if (i + 1 >= argc) {
      std::cerr << "vantage_render: " << arg << ": expected a value\n" << usage;
      return 2;
    }
    *target = argv[++i];
  }
  if (scene.empty() || pose.empty() || out.empty()) {
    std::cerr << "vantage_render: --scene, --pose and --out are required\n" << usage;
    return 2;
  }
  return vantage::sim::render_command(scene, pose, out, std::cerr);
}
