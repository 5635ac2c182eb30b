#include "vantage/sim/render_tool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "sim_test_util.hpp"
#include "vantage/common/file_io.hpp"

namespace vantage::sim {
namespace {

using testing::scene_path;
using testing::TempDir;

TEST(RenderTool, WritesThreePngsForEverySimenvAndTheMeshScene) {
  TempDir dir("render");
  for (const char* file : {"simenv0.yaml", "simenv1.yaml", "simenv2.yaml", "mesh_demo.yaml"}) {
    SCOPED_TRACE(file);
    std::ostringstream err;
    const auto out = dir.path() / file;
    ASSERT_EQ(render_command(scene_path(file), "0.0,-0.6,1.2,0,0.3,1.5708", out, err), 0)
        << err.str();
    EXPECT_EQ(err.str(), "");
    int w = 0, h = 0;
    const auto color = read_png_rgb8(out / "color.png", w, h);
    EXPECT_EQ(w, 640);
    EXPECT_EQ(h, 480);
    const auto depth = read_png_rgb8(out / "depth.png", w, h);
    EXPECT_EQ(depth.size(), 640u * 480u);
    EXPECT_TRUE(std::filesystem::file_size(out / "depth_mm.png") > 1000);
    // Not a blank image: the color view shows several distinct colors.
    std::set<Rgb8> distinct(color.begin(), color.end());
    EXPECT_GT(distinct.size(), 10u);
  }
}

TEST(RenderTool, ParsesPoses) {
  Isometry3 T;
  ASSERT_TRUE(parse_pose_csv("1, 2 ,3,0,0,1.5707963267948966", T));
  EXPECT_TRUE(T.translation().isApprox(Vec3(1, 2, 3)));
  EXPECT_NEAR(T.linear().col(0).y(), 1.0, 1e-12);  // yaw 90 deg: forward is +y
  for (const char* bad :
       {"", "1,2,3", "1,2,3,4,5,6,7", "1,2,3,a,5,6", "1,2,3,nan,0,0", "1,,3,0,0,0"}) {
    EXPECT_FALSE(parse_pose_csv(bad, T)) << bad;
  }
}

TEST(RenderTool, ErrorsAreOneLineWithAnExitCode) {
  TempDir dir("render-bad");
  std::ostringstream err;
  EXPECT_EQ(render_command(scene_path("simenv1.yaml"), "0,0,1", dir.path(), err), 2);
  const std::string msg = err.str();
  EXPECT_NE(msg.find("--pose"), std::string::npos);
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1);
  std::ostringstream err2;
  EXPECT_EQ(render_command(dir.path() / "missing.yaml", "0,0,1,0,0,0", dir.path(), err2), 1);
  const std::string msg2 = err2.str();
  EXPECT_NE(msg2.find("missing.yaml"), std::string::npos) << msg2;
  EXPECT_EQ(std::count(msg2.begin(), msg2.end(), '\n'), 1);
}

}  // namespace
}  // namespace vantage::sim
