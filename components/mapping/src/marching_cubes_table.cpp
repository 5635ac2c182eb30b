#include "marching_cubes_table.hpp"

#include <cassert>
#include <stdexcept>
#include <vector>

namespace vantage::mapping::detail {

namespace {

int corner_id(int dx, int dy, int dz) {
  return dx + 2 * dy + 4 * dz;
}

// Edge id from its axis and its minimum corner.
int edge_id(int axis, int dx, int dy, int dz) {
  switch (axis) {
    case 0:
      return 0 + dy + 2 * dz;
    case 1:
      return 4 + dx + 2 * dz;
    default:
      return 8 + dx + 2 * dy;
  }
}

std::array<McEdge, 12> make_edges() {
  std::array<McEdge, 12> edges{};
  for (int axis = 0; axis < 3; ++axis)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        int d[3] = {0, 0, 0};
        const int o1 = (axis + 1) % 3 < (axis + 2) % 3 ? (axis + 1) % 3 : (axis + 2) % 3;
        const int o2 = 3 - axis - o1;
        d[o1] = a;
        d[o2] = b;
        const int e = edge_id(axis, d[0], d[1], d[2]);
        int db[3] = {d[0], d[1], d[2]};
        db[axis] = 1;
        edges[e] = {static_cast<std::uint8_t>(corner_id(d[0], d[1], d[2])),
                    static_cast<std::uint8_t>(corner_id(db[0], db[1], db[2])),
                    static_cast<std::uint8_t>(axis)};
      }
  return edges;
}

// The four corners of each face, counter-clockwise seen from outside the cube, and the edge
// between corner i and corner i+1.
struct Face {
  std::array<int, 4> corners;
  std::array<int, 4> edges;
};

std::array<Face, 6> make_faces() {
  std::array<Face, 6> faces{};
  int f = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;  // e_b x e_c = e_axis
    for (int side = 0; side < 2; ++side) {
      // CCW around +e_axis in (b, c): (0,0) (1,0) (1,1) (0,1); reversed for the -e_axis face.
      std::array<std::array<int, 2>, 4> bc = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
      if (side == 0) bc = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
      Face face{};
      std::array<std::array<int, 3>, 4> pos{};
      for (int i = 0; i < 4; ++i) {
        pos[i][axis] = side;
        pos[i][b] = bc[i][0];
        pos[i][c] = bc[i][1];
        face.corners[i] = corner_id(pos[i][0], pos[i][1], pos[i][2]);
      }
      for (int i = 0; i < 4; ++i) {
        const auto& p = pos[i];
        const auto& q = pos[(i + 1) % 4];
        int ax = 0;
        while (p[ax] == q[ax]) ++ax;
        const int mn[3] = {std::min(p[0], q[0]), std::min(p[1], q[1]), std::min(p[2], q[2])};
        face.edges[i] = edge_id(ax, mn[0], mn[1], mn[2]);
      }
      faces[f++] = face;
    }
  }
  return faces;
}

std::array<McCase, 256> make_cases() {
  const std::array<Face, 6> faces = make_faces();
  std::array<McCase, 256> cases{};
  for (int mask = 0; mask < 256; ++mask) {
    auto neg = [&](int corner) { return ((mask >> corner) & 1) != 0; };
    std::array<int, 12> next;
    next.fill(-1);
    for (const Face& face : faces) {
      for (int i = 0; i < 4; ++i) {
        // Start at an edge walked from a positive to a negative corner; end at the first edge
        // after it walked from a negative to a positive corner (isolates the negative run).
        if (neg(face.corners[i]) || !neg(face.corners[(i + 1) % 4])) continue;
        for (int k = 1; k < 4; ++k) {
          const int j = (i + k) % 4;
          if (neg(face.corners[j]) && !neg(face.corners[(j + 1) % 4])) {
            if (next[face.edges[i]] != -1) throw std::logic_error("marching cubes: bad table");
            next[face.edges[i]] = face.edges[j];
            break;
          }
        }
      }
    }
    McCase& mc = cases[mask];
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
      if (next[start] == -1 || used[start]) continue;
      std::vector<int> loop;
      for (int e = start; !used[e]; e = next[e]) {
        used[e] = true;
        loop.push_back(e);
        if (next[e] == -1) throw std::logic_error("marching cubes: open loop");
      }
      for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
        mc.triangles[mc.triangle_count++] = {static_cast<std::uint8_t>(loop[0]),
                                             static_cast<std::uint8_t>(loop[k]),
                                             static_cast<std::uint8_t>(loop[k + 1])};
      }
    }
  }
  return cases;
}

}  // namespace

const std::array<McCase, 256>& mc_cases() {
  static const std::array<McCase, 256> cases = make_cases();
  return cases;
}

const std::array<McEdge, 12>& mc_edges() {
  static const std::array<McEdge, 12> edges = make_edges();
  return edges;
}

}  // namespace vantage::mapping::detail
