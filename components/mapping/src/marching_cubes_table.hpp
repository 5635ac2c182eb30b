// Marching-cubes triangulation table, generated at start-up from the cube's topology (no
// hand-typed table). Private to the mapping library.
//
// Corners: id = dx + 2 dy + 4 dz for offsets (dx, dy, dz) in {0, 1}^3. Edges: id = 4 * axis +
// (the two other axes' offsets, lower axis first as bit 0); an edge's first corner is its minimum.
// A configuration is the 8-bit mask of corners whose value is negative (< 0).
//
// Construction: on each face, crossing edges are joined by segments that separate the negative
// corners (so the rule depends on signs only and two cubes sharing a face agree on it); each
// segment is directed with the positive side on its left seen from outside the cube; segments
// chain into closed loops on the cube's surface, and each loop is triangulated as a fan. The loops
// give triangles counter-clockwise seen from the positive side.
#pragma once

#include <array>
#include <cstdint>

namespace vantage::mapping::detail {

struct McCase {
  std::uint8_t triangle_count = 0;
  std::array<std::array<std::uint8_t, 3>, 12> triangles{};  // cube edge ids
};

struct McEdge {
  std::uint8_t corner_a;  // minimum corner
  std::uint8_t corner_b;
  std::uint8_t axis;
};

const std::array<McCase, 256>& mc_cases();
const std::array<McEdge, 12>& mc_edges();

}  // namespace vantage::mapping::detail
