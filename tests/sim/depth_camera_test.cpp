#include "vantage/sim/depth_camera.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "sim_test_util.hpp"
#include "vantage/testing/allocation_counter.hpp"

namespace vantage::sim {
namespace {

using testing::make_box_object;
using testing::make_sphere_object;

// A wall whose front face is the plane x = distance (camera at the origin looking along +x).
Scene plane_scene(double distance) {
  Scene s;
  s.bounds = {Vec3(-10, -10, -10), Vec3(10, 10, 10)};
  s.add_object(make_box_object("wall", Vec3(0.2, 20, 20), Vec3(distance + 0.1, 0, 0)));
  return s;
}

const Isometry3 kLookAlongX = optical_from_body(Isometry3::Identity());

TEST(DepthCamera, PlaneAtKnownDistanceIsExact) {
  const Scene s = plane_scene(2.0);
  const DepthCamera camera(s);
  DepthFrame f;
  camera.render(kLookAlongX, f);
  ASSERT_EQ(f.depth_m.size(), 640u * 480u);
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    ASSERT_NEAR(f.depth_m[i], 2.0, 1e-4) << i;
    ASSERT_EQ(f.object_id[i], 0);
  }
  // Unprojected pixels lie on the plane, in the world frame.
  const CameraIntrinsics& K = f.intrinsics;
  for (int v = 0; v < K.height_px; v += 37) {
    for (int u = 0; u < K.width_px; u += 41) {
      const Vec3 p_W = f.T_W_C * K.unproject(u, v, f.depth_at(u, v));
      EXPECT_NEAR(p_W.x(), 2.0, 1e-4);
    }
  }
}

TEST(DepthCamera, TiltedPlaneMatchesAnalyticDepth) {
  // Plane x = 2 seen by a camera yawed by 0.3 rad: z-depth = 2 / (cos(yaw) * ... ) per ray.
  const Scene s = plane_scene(2.0);
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.25));
  DepthFrame f;
  const Isometry3 T_W_C = optical_from_body(make_pose(Vec3(0, 0, 0.1), Vec3(0.1, 0.2, 0.3)));
  camera.render(T_W_C, f);
  const CameraIntrinsics& K = f.intrinsics;
  for (int v = 0; v < K.height_px; ++v) {
    for (int u = 0; u < K.width_px; ++u) {
      const Vec3 d_W = T_W_C.linear() * K.unproject(u, v, 1.0);  // ray with z-depth 1
      const double z = (2.0 - T_W_C.translation().x()) / d_W.x();
      const float got = f.depth_at(u, v);
      if (z >= K.min_range_m && z <= K.max_range_m) {
        ASSERT_NEAR(got, z, 1e-4) << u << "," << v;
      } else {
        ASSERT_EQ(got, 0.0f);
      }
    }
  }
}

TEST(DepthCamera, SphereSilhouette) {
  Scene s;
  s.bounds = {Vec3(-5, -5, -5), Vec3(5, 5, 5)};
  const double R = 0.3, D = 2.0;
  s.add_object(make_sphere_object("ball", R, Vec3(D, 0, 0)));
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.5));
  DepthFrame f;
  camera.render(kLookAlongX, f);
  const CameraIntrinsics& K = f.intrinsics;
  const double alpha = std::asin(R / D);  // half-angle of the silhouette cone
  const Vec3 center_C = kLookAlongX.inverse() * Vec3(D, 0, 0);
  int inside = 0;
  for (int v = 0; v < K.height_px; ++v) {
    for (int u = 0; u < K.width_px; ++u) {
      const Vec3 ray = K.unproject(u, v, 1.0).normalized();
      const double angle = std::acos(std::clamp(ray.dot(center_C.normalized()), -1.0, 1.0));
      const float z = f.depth_at(u, v);
      const int id = f.object_id[static_cast<std::size_t>(v) * K.width_px + u];
      if (angle < alpha * 0.99) {
        ASSERT_GT(z, 0.0f) << u << "," << v;
        ASSERT_EQ(id, 0);
        // Depth along the ray to the analytic sphere: the tessellation (7.5 deg facets) is at
        // most 1.3 mm inside the sphere radially, more along grazing rays near the rim.
        const double b = ray.dot(center_C), c = center_C.squaredNorm() - R * R;
        const double t = b - std::sqrt(b * b - c);
        if (angle < 0.8 * alpha) {
          ASSERT_GE(z, t * ray.z() - 1e-5);
          ASSERT_LT(z, t * ray.z() + 3e-3);
        }
        ++inside;
      } else if (angle > alpha * 1.005) {
        ASSERT_EQ(z, 0.0f) << u << "," << v;
        ASSERT_EQ(id, -1);
      }
    }
  }
  // Solid-angle check of the pixel count: pi (f tan alpha)^2 pixels, roughly.
  const double expected = std::numbers::pi * std::pow(K.fx_px * std::tan(alpha), 2);
  EXPECT_NEAR(inside, expected, 0.05 * expected);
}

TEST(DepthCamera, ProjectUnprojectIdentity) {
  const CameraIntrinsics K;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uu(0, 639), vv(0, 479), zz(0.5, 4.0);
  for (int i = 0; i < 1000; ++i) {
    const double u = uu(rng), v = vv(rng), z = zz(rng);
    const Vec3 p = K.unproject(u, v, z);
    const Eigen::Vector2d px = K.project(p);
    EXPECT_NEAR(px.x(), u, 1e-9);
    EXPECT_NEAR(px.y(), v, 1e-9);
    EXPECT_NEAR(p.z(), z, 1e-12);
  }
}

TEST(DepthCamera, RangeLimitsAndNonReturningObjects) {
  Scene s;
  s.bounds = {Vec3(-10, -10, -10), Vec3(10, 10, 10)};
  // Front faces at x = 0.3, 4.5 and 1.5, apart in y so that none hides another.
  s.add_object(make_box_object("near", Vec3(0.2, 0.1, 0.1), Vec3(0.4, -0.1, 0)));
  s.add_object(make_box_object("far", Vec3(0.2, 0.4, 0.4), Vec3(4.6, 1.0, 0)));
  SceneObject glass = make_box_object("glass", Vec3(0.2, 0.4, 0.4), Vec3(1.6, 0.0, 0.0));
  glass.returns_depth = false;
  s.add_object(glass);
  const DepthCamera camera(s);
  DepthFrame f;
  camera.render(kLookAlongX, f);
  auto pixel_of = [&](const Vec3& p_W) {
    const Eigen::Vector2d px = f.intrinsics.project(kLookAlongX.inverse() * p_W);
    return static_cast<std::size_t>(std::lround(px.y())) * f.intrinsics.width_px +
           static_cast<std::size_t>(std::lround(px.x()));
  };
  const std::size_t near = pixel_of(Vec3(0.3, -0.1, 0)), far = pixel_of(Vec3(4.5, 1.0, 0)),
                    glass_px = pixel_of(Vec3(1.5, 0, 0));
  EXPECT_EQ(f.object_id[near], 0);
  EXPECT_EQ(f.depth_m[near], 0.0f);  // closer than 0.5 m
  EXPECT_EQ(f.object_id[far], 1);
  EXPECT_EQ(f.depth_m[far], 0.0f);  // farther than 4 m
  EXPECT_EQ(f.object_id[glass_px], 2);
  EXPECT_EQ(f.depth_m[glass_px], 0.0f);                                  // returns_depth: false
  EXPECT_NE(f.color[glass_px], (std::array<std::uint8_t, 3>{0, 0, 0}));  // still visible in color
}

TEST(DepthCamera, NoiseHasTheModelsMeanAndStddev) {
  const Scene s = plane_scene(2.0);
  NoiseConfig noise;
  noise.enabled = true;
  const DepthCamera camera(s, CameraIntrinsics(), noise);
  DepthFrame f;
  camera.render(kLookAlongX, f, /*noise_seed=*/11);
  const double sigma = noise.sigma_m(2.0);
  EXPECT_NEAR(sigma, 0.0012 + 0.0019 * 1.6 * 1.6, 1e-12);
  double sum = 0, sum2 = 0;
  for (float z : f.depth_m) {
    sum += z - 2.0;
    sum2 += (z - 2.0) * (z - 2.0);
  }
  const double n = static_cast<double>(f.depth_m.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(stddev, sigma, 0.01 * sigma);
  // Same seed, same frame; another seed, another frame.
  DepthFrame g;
  camera.render(kLookAlongX, g, 11);
  EXPECT_EQ(f.depth_m, g.depth_m);
  camera.render(kLookAlongX, g, 12);
  EXPECT_NE(f.depth_m, g.depth_m);
}

TEST(DepthCamera, GaussianFromCounterIsStandardNormal) {
  double sum = 0, sum2 = 0, sum4 = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double x = gaussian_from_counter(5, static_cast<std::uint64_t>(i));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);  // kurtosis of a normal
}

TEST(DepthCamera, SameFrameWhateverTheThreadCount) {
  const Scene s = load_scene(testing::scene_path("simenv2.yaml"));
  NoiseConfig noise;
  noise.enabled = true;
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.5), noise);
  const Isometry3 T_W_C = optical_from_body(s.start_pose);
  DepthFrame one, two;
  tbb::task_arena(1).execute([&] { camera.render(T_W_C, one, 99); });
  tbb::task_arena(2).execute([&] { camera.render(T_W_C, two, 99); });
  EXPECT_EQ(one.depth_m, two.depth_m);
  EXPECT_EQ(one.object_id, two.object_id);
  EXPECT_EQ(one.color, two.color);
}

TEST(DepthCamera, SteadyStateRenderDoesNotAllocate) {
  const Scene s = load_scene(testing::scene_path("simenv1.yaml"));
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.5));
  DepthFrame f;
  const Isometry3 T_W_C = optical_from_body(s.start_pose);
  camera.render(T_W_C, f);  // sizes the buffers
  camera.render(T_W_C, f);  // warms TBB
  // Every thread's allocations: TBB's workers render tiles too.
  const std::uint64_t before = vantage::testing::total_allocations();
  camera.render(T_W_C, f);
  EXPECT_EQ(vantage::testing::total_allocations() - before, 0u);
}

TEST(DepthCamera, SimenvViewShowsTablesAndObjects) {
  const Scene s = load_scene(testing::scene_path("simenv1.yaml"));
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.5));
  DepthFrame f;
  camera.render(optical_from_body(s.start_pose), f);
  std::vector<int> pixels(s.objects.size(), 0);
  int valid = 0;
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    ASSERT_GE(f.object_id[i], 0);  // inside a closed room every ray hits something
    ++pixels[static_cast<std::size_t>(f.object_id[i])];
    valid += f.depth_m[i] > 0.0f;
  }
  EXPECT_GT(pixels[s.find("can")], 100);
  EXPECT_GT(pixels[s.find("table_yellow_top")], 1000);
  EXPECT_GT(pixels[s.find("room_floor")], 100);
  EXPECT_GT(valid, static_cast<int>(0.9 * f.depth_m.size()));
}

TEST(DepthCamera, ObjAndPlyMeshesRender) {
  const Scene s = load_scene(testing::scene_path("mesh_demo.yaml"));
  const DepthCamera camera(s, CameraIntrinsics().scaled(0.5));
  DepthFrame f;
  // Look down at the table from above, between the two meshes.
  const Vec3 eye(0.375, 0.325, 1.6);
  Isometry3 T_W_C = Isometry3::Identity();
  T_W_C.linear() = look_rotation_optical(Vec3(0, 0, -1));
  T_W_C.translation() = eye;
  camera.render(T_W_C, f);
  const int pyramid = s.find("pyramid"), prism = s.find("prism");
  int seen_pyramid = 0, seen_prism = 0;
  float min_pyramid = 10.0f, min_prism = 10.0f;
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) {
    if (f.object_id[i] == pyramid) {
      ++seen_pyramid;
      min_pyramid = std::min(min_pyramid, f.depth_m[i]);
    }
    if (f.object_id[i] == prism) {
      ++seen_prism;
      min_prism = std::min(min_prism, f.depth_m[i]);
    }
  }
  EXPECT_GT(seen_pyramid, 200);
  EXPECT_GT(seen_prism, 200);
  EXPECT_NEAR(min_pyramid, 1.6 - 0.92, 6e-3);  // apex at z = 0.92
  EXPECT_NEAR(min_prism, 1.6 - 0.86, 1e-3);    // flat top at z = 0.86
}

}  // namespace
}  // namespace vantage::sim
