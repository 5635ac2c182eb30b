#include "vantage/sim/scene_generator.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "vantage/common/file_io.hpp"

namespace vantage::sim {
namespace {

TEST(SceneGeneratorTest, EveryGeneratedSceneLoadsAndIsValid) {
  for (int rooms : {1, 2, 3, 4, 5, 7, 9}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const GeneratedScene g = generate_scene({rooms, seed});
      const Scene scene = load_scene_from_string(g.yaml, "generated");
      EXPECT_EQ(g.rooms.size(), static_cast<std::size_t>(rooms));
      EXPECT_TRUE(scene_problems(scene, g.rooms).empty())
          << rooms << " rooms, seed " << seed << ": " << scene_problems(scene, g.rooms).front();
      // Rooms tile the bounds.
      double area = 0.0;
      for (const Aabb& r : g.rooms) area += r.size_m().x() * r.size_m().y();
      EXPECT_NEAR(area, scene.bounds.size_m().x() * scene.bounds.size_m().y(), 1e-6);
      std::size_t moved = 0;
      for (const SceneObject& o : scene.objects) moved += o.moved;
      if (rooms >= 4) {
        EXPECT_GT(moved, 0u) << "objects on surfaces";
      }
    }
  }
}

TEST(SceneGeneratorTest, TheSameSeedGivesTheSameSceneAndAnotherSeedAnother) {
  EXPECT_EQ(generate_scene({5, 3}).yaml, generate_scene({5, 3}).yaml);
  EXPECT_NE(generate_scene({5, 3}).yaml, generate_scene({5, 4}).yaml);
}

TEST(SceneGeneratorTest, TheChecksFindAFloatingObjectAndAClosedRoom) {
  // Two rooms, the wall between them without a doorway, and a box in mid-air.
  const std::string text = R"(name: closed
bounds_m: {min: [-2, -1, 0], max: [2, 1, 2.5]}
room: {center_m: [0, 0, 1.25], size_m: [4, 2, 2.5]}
objects:
  - {name: wall, shape: box, size_m: [0.1, 2, 2.5], position_m: [0, 0, 1.25]}
  - {name: floating, shape: box, size_m: [0.2, 0.2, 0.2], position_m: [-1, 0, 1.0]}
start_pose: {position_m: [-1, 0.5, 1.3], rpy_rad: [0, 0, 0]}
)";
  const Scene scene = load_scene_from_string(text, "closed.yaml");
  const std::vector<Aabb> rooms = {Aabb{Vec3(-2, -1, 0), Vec3(-0.05, 1, 2.5)},
                                   Aabb{Vec3(0.05, -1, 0), Vec3(2, 1, 2.5)}};
  const std::vector<std::string> problems = scene_problems(scene, rooms);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("'floating' rests on nothing"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("room 1 cannot be reached"), std::string::npos) << problems[1];
}

TEST(SceneGeneratorTest, TheApartmentIsValid) {
  const Scene scene = load_scene(VANTAGE_SOURCE_DIR "/config/scenes/apartment.yaml");
  const std::vector<Aabb> rooms = {
      Aabb{Vec3(-5, -5, 0), Vec3(-0.05, 1.45, 3)}, Aabb{Vec3(-5, 1.55, 0), Vec3(-0.05, 5, 3)},
      Aabb{Vec3(0.05, -5, 0), Vec3(5, -0.05, 3)}, Aabb{Vec3(0.05, 0.05, 0), Vec3(5, 5, 3)}};
  const std::vector<std::string> problems = scene_problems(scene, rooms);
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(SceneGeneratorTest, TheCommandWritesTheFileOrNamesTheBadArgument) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "vantage_gen_test.yaml";
  std::ostringstream o, e;
  ASSERT_EQ(scene_generate_command(3, 2, out, o, e), 0) << e.str();
  EXPECT_EQ(read_file(out), generate_scene({3, 2}).yaml);
  EXPECT_NE(o.str().find("3 rooms"), std::string::npos);
  std::filesystem::remove(out);
  std::ostringstream o2, e2;
  EXPECT_EQ(scene_generate_command(0, 2, out, o2, e2), 2);
  EXPECT_NE(e2.str().find("rooms: expected a count in 1 .. 64"), std::string::npos) << e2.str();
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace vantage::sim
