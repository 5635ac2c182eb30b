// Random but valid multi-room scenes (`vantage scene generate --rooms N --seed S --out FILE`), so
// that experiments can run on many layouts, and the checks that make them valid.
//
// Layout: the rooms tile a rectangle in rows (ceil(sqrt(N)) per row, the last row split evenly),
// each full-row room 2.6-4 m wide and deep, one height of 2.6-3 m; 10 cm interior walls with
// 0.8-0.9 m doorways under 2.1 m lintels, on a random spanning tree of the room adjacency plus
// one more door when the layout has a cycle. Furniture per room: tables, cabinets and shelves
// with cubbies (against a wall or free-standing, at least 0.5 m from each other and 1 m clear of
// every doorway), small objects (`moved: true`) on their tops. The text is a scene file in the
// format load_scene reads (scene.hpp).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "vantage/sim/scene.hpp"

namespace vantage::sim {

struct SceneGeneratorConfig {
  int rooms = 4;           // 1 .. 64
  std::uint64_t seed = 1;  // the same seed and room count give the same text
};

struct GeneratedScene {
  std::string yaml;         // the scene file
  std::vector<Aabb> rooms;  // each room's floor-to-ceiling box, world frame (inside the walls)
};

// Throws std::invalid_argument for a room count outside 1 .. 64, and std::logic_error when the
// result fails scene_problems() (a generator bug: it never writes an invalid scene).
GeneratedScene generate_scene(const SceneGeneratorConfig& config);

// What makes a scene invalid for a robot of radius clearance_m, one line each (empty: valid):
//  - an object that rests on nothing: its bottom neither on the floor nor on another object's top
//    under its centre, and its top not at the ceiling (a lintel hangs from it);
//  - a room whose free space the robot cannot reach from the start pose (a flood fill over cells
//    of cell_m whose ball of clearance_m is clear of every solid's box, inflated by the
//    clearance; at least half a room's free cells must be reached).
std::vector<std::string> scene_problems(const Scene& scene, std::span<const Aabb> rooms,
                                        double clearance_m = 0.1, double cell_m = 0.1);

// `vantage scene generate`: writes the scene atomically to `out`; prints a summary to `out_stream`
// and a one-line error to `err`. Returns the process exit code (0, or 2 for bad arguments or a
// file that cannot be written).
int scene_generate_command(int rooms, std::uint64_t seed, const std::filesystem::path& out,
                           std::ostream& out_stream, std::ostream& err);

}  // namespace vantage::sim
