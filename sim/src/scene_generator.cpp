#include "vantage/sim/scene_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <iomanip>
#include <numeric>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "vantage/common/file_io.hpp"

namespace vantage::sim {

namespace {

constexpr double kWall = 0.1;          // interior wall thickness
constexpr double kLintel = 2.1;        // doorway height
constexpr double kDoorMargin = 0.35;   // doorway edge to a wall's end
constexpr double kDoorClear = 1.0;     // furniture keeps this far from a doorway, both sides
constexpr double kFurnitureGap = 0.5;  // between two pieces (narrower gaps hide their floor)

// Rounds to centimetres so that the file reads cleanly; sizes whose halves place something are
// rounded to 2 cm, so that the halves are whole centimetres too and contacts stay exact.
double cm(double v) {
  return std::round(v * 100.0) / 100.0;
}
double cm2(double v) {
  return 2.0 * std::round(v * 50.0) / 100.0;
}

struct Rect {
  double x0, x1, y0, y1;
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  Rect grown(double d) const { return {x0 - d, x1 + d, y0 - d, y1 + d}; }
};

class Writer {
 public:
  void box(const std::string& name, const Vec3& size, const Vec3& center, const Vec3& color,
           bool moved = false) {
    os_ << "  - {name: " << name << ", shape: box, size_m: [" << v3(size) << "], position_m: ["
        << v3(center) << "], color: [" << v3(color) << "]" << (moved ? ", moved: true" : "")
        << "}\n";
  }
  void cylinder(const std::string& name, double r, double h, const Vec3& center,
                const Vec3& color) {
    os_ << "  - {name: " << name << ", shape: cylinder, radius_m: " << cm(r)
        << ", height_m: " << cm(h) << ", position_m: [" << v3(center) << "], color: [" << v3(color)
        << "], moved: true}\n";
  }
  void sphere(const std::string& name, double r, const Vec3& center, const Vec3& color) {
    os_ << "  - {name: " << name << ", shape: sphere, radius_m: " << cm(r) << ", position_m: ["
        << v3(center) << "], color: [" << v3(color) << "], moved: true}\n";
  }
  std::ostringstream& os() { return os_; }

 private:
  static std::string v3(const Vec3& v) {
    std::ostringstream s;
    // Millimetres: centres of centimetre-sized pieces fall on half centimetres.
    const auto mm = [](double x) { return std::round(x * 1000.0) / 1000.0; };
    s << std::setprecision(6) << mm(v.x()) << ", " << mm(v.y()) << ", " << mm(v.z());
    return s.str();
  }
  std::ostringstream os_;
};

struct Door {
  bool vertical_wall;  // in a wall x = const (else y = const)
  double at;           // the wall's coordinate
  double lo, hi;       // the opening along the wall
};

class Generator {
 public:
  explicit Generator(const SceneGeneratorConfig& c) : rooms_wanted_(c.rooms), rng_(c.seed) {}

  GeneratedScene run() {
    layout();
    place_doors();
    Writer w;
    write_header(w);
    write_walls(w);
    for (std::size_t r = 0; r < rooms_.size(); ++r) furnish(w, r);
    const Rect& first = rooms_.front();
    w.os() << "start_pose: {position_m: [" << cm(0.5 * (first.x0 + first.x1)) << ", "
           << cm(0.5 * (first.y0 + first.y1)) << ", 1.3], rpy_rad: [0.0, 0.3, "
           << cm(uniform(-3.1, 3.1)) << "]}\n";
    GeneratedScene out;
    out.yaml = w.os().str();
    for (const Rect& r : rooms_)
      out.rooms.push_back(Aabb{Vec3(r.x0, r.y0, 0.0), Vec3(r.x1, r.y1, height_)});
    return out;
  }

 private:
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  void layout() {
    const int n = rooms_wanted_;
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int rows = (n + cols - 1) / cols;
    std::vector<double> widths(cols), depths(rows);
    for (double& w : widths) w = cm2(uniform(2.6, 4.0));
    for (double& d : depths) d = cm2(uniform(2.6, 4.0));
    height_ = cm2(uniform(2.6, 3.0));
    width_ = std::accumulate(widths.begin(), widths.end(), 0.0);
    depth_ = std::accumulate(depths.begin(), depths.end(), 0.0);
    double y = -0.5 * depth_;
    for (int r = 0; r < rows; ++r) {
      const int in_row = r + 1 < rows ? cols : n - (rows - 1) * cols;
      double x = -0.5 * width_;
      for (int c = 0; c < in_row; ++c) {
        const double w = in_row == cols ? widths[c] : cm2(width_ / in_row);
        rooms_.push_back({x, x + w, y, y + depths[r]});
        x += w;
      }
      y += depths[r];
    }
    rooms_.back().x1 = 0.5 * width_;  // exact, whatever the rounding
  }

  // The opening between rooms a and b, or none when they share too little wall.
  std::optional<Door> shared_wall(std::size_t a, std::size_t b) const {
    const Rect &p = rooms_[a], &q = rooms_[b];
    const double need = 0.9 + 2 * kDoorMargin;
    if (std::abs(p.x1 - q.x0) < 1e-9 || std::abs(q.x1 - p.x0) < 1e-9) {
      const double lo = std::max(p.y0, q.y0), hi = std::min(p.y1, q.y1);
      if (hi - lo >= need) return Door{true, std::abs(p.x1 - q.x0) < 1e-9 ? p.x1 : p.x0, lo, hi};
    }
    if (std::abs(p.y1 - q.y0) < 1e-9 || std::abs(q.y1 - p.y0) < 1e-9) {
      const double lo = std::max(p.x0, q.x0), hi = std::min(p.x1, q.x1);
      if (hi - lo >= need) return Door{false, std::abs(p.y1 - q.y0) < 1e-9 ? p.y1 : p.y0, lo, hi};
    }
    return std::nullopt;
  }

  void place_doors() {
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    for (std::size_t a = 0; a < rooms_.size(); ++a)
      for (std::size_t b = a + 1; b < rooms_.size(); ++b)
        if (shared_wall(a, b)) edges.emplace_back(a, b);
    std::shuffle(edges.begin(), edges.end(), rng_);
    std::vector<std::size_t> parent(rooms_.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto root = [&](std::size_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    bool extra = false;
    for (const auto& [a, b] : edges) {
      const bool joins = root(a) != root(b);
      if (!joins && extra) continue;
      if (joins) {
        parent[root(a)] = root(b);
      } else {
        extra = true;  // one loop: the robot need not retrace every step
      }
      Door d = *shared_wall(a, b);
      const double width = cm2(uniform(0.8, 0.9));
      const double start = cm(uniform(d.lo + kDoorMargin, d.hi - kDoorMargin - width));
      d.lo = start;
      d.hi = start + width;
      doors_.push_back(d);
    }
  }

  void write_header(Writer& w) {
    w.os() << "# Generated by `vantage scene generate --rooms " << rooms_wanted_
           << "` (sim/scene_generator.hpp): " << rooms_.size() << " rooms, " << doors_.size()
           << " doorways.\nname: generated_" << rooms_wanted_ << "_rooms\n"
           << "bounds_m: {min: [" << cm(-0.5 * width_) << ", " << cm(-0.5 * depth_)
           << ", 0.0], max: [" << cm(0.5 * width_) << ", " << cm(0.5 * depth_) << ", " << height_
           << "]}\nroom:\n  center_m: [0.0, 0.0, " << 0.5 * height_ << "]\n  size_m: ["
           << cm(width_) << ", " << cm(depth_) << ", " << height_
           << "]\n  wall_color: [0.88, 0.86, 0.80]\n  floor_color: [0.58, 0.47, 0.36]\n"
           << "  ceiling_color: [0.95, 0.95, 0.93]\nobjects:\n";
  }

  // A wall line from lo to hi at `at`, cut by the doors on it into solid segments and lintels.
  void wall_line(Writer& w, bool vertical, double at, double lo, double hi) {
    std::vector<std::pair<double, double>> openings;
    for (const Door& d : doors_)
      if (d.vertical_wall == vertical && std::abs(d.at - at) < 1e-9 && d.lo >= lo - 1e-9 &&
          d.hi <= hi + 1e-9)
        openings.emplace_back(d.lo, d.hi);
    std::sort(openings.begin(), openings.end());
    const Vec3 color(0.88, 0.86, 0.80);
    const auto piece = [&](double a, double b, double z0, double z1) {
      const std::string name = "wall_" + std::to_string(walls_++);
      const double c = 0.5 * (a + b), len = b - a;
      if (vertical)
        w.box(name, Vec3(kWall, len, z1 - z0), Vec3(at, c, 0.5 * (z0 + z1)), color);
      else
        w.box(name, Vec3(len, kWall, z1 - z0), Vec3(c, at, 0.5 * (z0 + z1)), color);
    };
    double from = lo;
    for (const auto& [a, b] : openings) {
      if (a - from > 1e-6) piece(from, a, 0.0, height_);
      piece(a, b, kLintel, height_);
      from = b;
    }
    if (hi - from > 1e-6) piece(from, hi, 0.0, height_);
  }

  void write_walls(Writer& w) {
    // Walls between rows span the width; walls inside a row stop at the walls between rows.
    std::vector<double> row_lines;
    for (std::size_t r = 0; r < rooms_.size(); ++r)
      if (rooms_[r].y0 > -0.5 * depth_ + 1e-9) row_lines.push_back(rooms_[r].y0);
    std::sort(row_lines.begin(), row_lines.end());
    row_lines.erase(std::unique(row_lines.begin(), row_lines.end(),
                                [](double a, double b) { return std::abs(a - b) < 1e-9; }),
                    row_lines.end());
    for (double y : row_lines) wall_line(w, false, y, -0.5 * width_, 0.5 * width_);
    for (std::size_t r = 0; r < rooms_.size(); ++r) {
      const Rect& room = rooms_[r];
      if (room.x1 >= 0.5 * width_ - 1e-9) continue;  // the outer wall
      const double lo = room.y0 > -0.5 * depth_ + 1e-9 ? room.y0 + 0.5 * kWall : room.y0;
      const double hi = room.y1 < 0.5 * depth_ - 1e-9 ? room.y1 - 0.5 * kWall : room.y1;
      wall_line(w, true, room.x1, lo, hi);
    }
  }

  // The room's floor inside its walls.
  Rect inner(std::size_t r) const {
    Rect in = rooms_[r];
    if (in.x0 > -0.5 * width_ + 1e-9) in.x0 += 0.5 * kWall;
    if (in.x1 < 0.5 * width_ - 1e-9) in.x1 -= 0.5 * kWall;
    if (in.y0 > -0.5 * depth_ + 1e-9) in.y0 += 0.5 * kWall;
    if (in.y1 < 0.5 * depth_ - 1e-9) in.y1 -= 0.5 * kWall;
    return in;
  }

  bool free_for_furniture(const Rect& f, const std::vector<Rect>& placed) const {
    for (const Rect& p : placed)
      if (f.grown(kFurnitureGap - 1e-6).overlaps(p)) return false;
    for (const Door& d : doors_) {
      const Rect zone = d.vertical_wall
                            ? Rect{d.at - kDoorClear, d.at + kDoorClear, d.lo - 0.2, d.hi + 0.2}
                            : Rect{d.lo - 0.2, d.hi + 0.2, d.at - kDoorClear, d.at + kDoorClear};
      if (f.overlaps(zone)) return false;
    }
    return true;
  }

  // Small objects on a top (z = top_z) of footprint f.
  void objects_on(Writer& w, const std::string& base, const Rect& f, double top_z) {
    const int count = pick(3);
    std::vector<Rect> used;
    for (int i = 0; i < count; ++i) {
      const int kind = pick(3);
      const double r = cm(uniform(0.04, 0.08));  // a radius: its centre is on a cm
      const double half = kind == 2 ? r * 1.5 : r;
      if (f.x1 - f.x0 < 2 * half + 0.1 || f.y1 - f.y0 < 2 * half + 0.1) continue;
      const double x = cm(uniform(f.x0 + half + 0.05, f.x1 - half - 0.05));
      const double y = cm(uniform(f.y0 + half + 0.05, f.y1 - half - 0.05));
      const Rect foot{x - half, x + half, y - half, y + half};
      if (std::any_of(used.begin(), used.end(),
                      [&](const Rect& u) { return foot.grown(0.05).overlaps(u); }))
        continue;
      used.push_back(foot);
      const Vec3 color(uniform(0.1, 0.95), uniform(0.1, 0.95), uniform(0.1, 0.95));
      const std::string name = base + "_item" + std::to_string(i);
      if (kind == 0) {
        const double h = cm2(uniform(0.1, 0.25));
        w.cylinder(name, r, h, Vec3(x, y, top_z + 0.5 * h), color);
      } else if (kind == 1) {
        w.sphere(name, r, Vec3(x, y, top_z + r), color);
      } else {
        const double h = cm2(uniform(0.08, 0.2));
        w.box(name, Vec3(2 * half, 2 * half, h), Vec3(x, y, top_z + 0.5 * h), color, true);
      }
    }
  }

  void furnish(Writer& w, std::size_t r) {
    const Rect in = inner(r);
    std::vector<Rect> placed;
    const int pieces = 1 + pick(3);
    for (int p = 0, tries = 0; p < pieces && tries < 40; ++tries) {
      const int kind = pick(3);  // 0 table, 1 cabinet, 2 shelf
      const double sx = cm2(kind == 0 ? uniform(0.8, 1.4) : uniform(0.5, 1.2));
      const double sy = cm2(kind == 0 ? uniform(0.5, 0.9) : 0.4);
      // Cabinets and shelves stand against the room's south or north wall; tables stand free.
      double x0 = 0, y0 = 0;
      if (kind == 0) {
        if (in.x1 - in.x0 < sx + 1.4 || in.y1 - in.y0 < sy + 1.4) continue;
        x0 = cm(uniform(in.x0 + 0.7, in.x1 - 0.7 - sx));
        y0 = cm(uniform(in.y0 + 0.7, in.y1 - 0.7 - sy));
      } else {
        if (in.x1 - in.x0 < sx + 1.0) continue;
        x0 = cm(uniform(in.x0 + 0.5, in.x1 - 0.5 - sx));
        y0 = pick(2) == 0 ? in.y0 : in.y1 - sy;
      }
      const Rect f{x0, x0 + sx, y0, y0 + sy};
      if (!free_for_furniture(f, placed)) continue;
      placed.push_back(f);
      const std::string base = "room" + std::to_string(r) + "_" +
                               (kind == 0   ? "table"
                                : kind == 1 ? "cabinet"
                                            : "shelf") +
                               std::to_string(p++);
      const Vec3 color(uniform(0.3, 0.8), uniform(0.2, 0.6), uniform(0.1, 0.4));
      const double cx = 0.5 * (f.x0 + f.x1), cy = 0.5 * (f.y0 + f.y1);
      if (kind == 0) {
        const double h = cm2(uniform(0.65, 0.78));
        w.box(base + "_top", Vec3(sx, sy, 0.04), Vec3(cx, cy, h - 0.02), color);
        int leg = 1;
        for (double lx : {f.x0 + 0.05, f.x1 - 0.05})
          for (double ly : {f.y0 + 0.05, f.y1 - 0.05})
            w.box(base + "_leg" + std::to_string(leg++), Vec3(0.04, 0.04, h - 0.04),
                  Vec3(lx, ly, 0.5 * (h - 0.04)), color);
        objects_on(w, base, f, h);
      } else if (kind == 1) {
        const double h = cm2(uniform(0.5, 1.8));
        w.box(base, Vec3(sx, sy, h), Vec3(cx, cy, 0.5 * h), color);
        if (h < 1.2) objects_on(w, base, f, h);
      } else {
        // Sides, a divider and 3 boards 0.45 m apart: cubbies open toward the room.
        const double top = 0.02 + 2 * 0.45 + 0.02;
        for (double x : {f.x0 + 0.02, cx, f.x1 - 0.02})
          w.box(base + "_side" + std::to_string(static_cast<int>(std::round((x - f.x0) * 100))),
                Vec3(0.04, sy, top), Vec3(x, cy, 0.5 * top), color);
        for (int b = 0; b < 3; ++b)
          w.box(base + "_board" + std::to_string(b), Vec3(sx, sy, 0.04),
                Vec3(cx, cy, 0.02 + 0.45 * b), color);
        const Rect cubby{f.x0 + 0.04, cx - 0.02, f.y0, f.y1};
        objects_on(w, base + "_cubby", cubby, 0.04);
      }
    }
  }

  int rooms_wanted_;
  std::mt19937_64 rng_;
  double width_ = 0, depth_ = 0, height_ = 0;
  std::vector<Rect> rooms_;
  std::vector<Door> doors_;
  int walls_ = 0;
};

}  // namespace

GeneratedScene generate_scene(const SceneGeneratorConfig& config) {
  if (config.rooms < 1 || config.rooms > 64) {
    throw std::invalid_argument("rooms: expected a count in 1 .. 64 (got " +
                                std::to_string(config.rooms) + ")");
  }
  GeneratedScene scene = Generator(config).run();
  const Scene loaded = load_scene_from_string(scene.yaml, "generated scene");
  const std::vector<std::string> problems = scene_problems(loaded, scene.rooms);
  if (!problems.empty()) {
    throw std::logic_error("seed " + std::to_string(config.seed) +
                           " gave an invalid scene: " + problems.front());
  }
  return scene;
}

std::vector<std::string> scene_problems(const Scene& scene, std::span<const Aabb> rooms,
                                        double clearance_m, double cell_m) {
  std::vector<std::string> problems;
  constexpr double kTouch = 0.005;  // m: resting contact tolerance
  const double ceiling = scene.bounds.max_m.z();
  for (const SceneObject& o : scene.objects) {
    if (o.is_room()) continue;
    const double bottom = o.bounds_W.min_m.z(), top = o.bounds_W.max_m.z();
    if (bottom < kTouch || top > ceiling - kTouch) continue;
    // On another object's top, or fastened to the side of one that stands on the floor (a shelf
    // board between its sides).
    const Aabb& b = o.bounds_W;
    const bool rests =
        std::any_of(scene.objects.begin(), scene.objects.end(), [&](const SceneObject& s) {
          if (&s == &o || s.is_room()) return false;
          const Aabb& t = s.bounds_W;
          const bool xy_overlap = b.min_m.x() < t.max_m.x() && t.min_m.x() < b.max_m.x() &&
                                  b.min_m.y() < t.max_m.y() && t.min_m.y() < b.max_m.y();
          if (xy_overlap && std::abs(t.max_m.z() - bottom) < kTouch) return true;
          const bool touches = ((b.min_m.array() - kTouch) <= t.max_m.array()).all() &&
                               ((t.min_m.array() - kTouch) <= b.max_m.array()).all();
          return touches && t.min_m.z() < kTouch && t.max_m.z() > bottom + kTouch;
        });
    if (!rests) problems.push_back("object '" + o.name + "' rests on nothing");
  }
  // Flood fill over cells whose centre keeps clearance_m from every solid and from the bounds.
  const Vec3 lo = scene.bounds.min_m, size = scene.bounds.size_m();
  const int nx = static_cast<int>(size.x() / cell_m), ny = static_cast<int>(size.y() / cell_m),
            nz = static_cast<int>(size.z() / cell_m);
  const auto center = [&](int x, int y, int z) -> Vec3 {
    return lo + Vec3((x + 0.5) * cell_m, (y + 0.5) * cell_m, (z + 0.5) * cell_m);
  };
  std::vector<std::uint8_t> state(static_cast<std::size_t>(nx) * ny * nz, 0);  // 1 free, 2 reached
  const auto index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * ny + y) * nx + x;
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const Vec3 p = center(x, y, z);
        if (!scene.bounds.contains(p - Vec3::Constant(clearance_m)) ||
            !scene.bounds.contains(p + Vec3::Constant(clearance_m)))
          continue;
        const bool blocked =
            std::any_of(scene.objects.begin(), scene.objects.end(), [&](const SceneObject& o) {
              return !o.is_room() && o.bounds_W.contains(p, clearance_m);
            });
        if (!blocked) state[index(x, y, z)] = 1;
      }
  const Vec3 start = scene.start_pose.translation();
  const int sx = static_cast<int>((start.x() - lo.x()) / cell_m),
            sy = static_cast<int>((start.y() - lo.y()) / cell_m),
            sz = static_cast<int>((start.z() - lo.z()) / cell_m);
  if (sx < 0 || sy < 0 || sz < 0 || sx >= nx || sy >= ny || sz >= nz ||
      state[index(sx, sy, sz)] != 1) {
    problems.push_back("the start pose is not in free space");
    return problems;
  }
  std::deque<std::array<int, 3>> queue{{sx, sy, sz}};
  state[index(sx, sy, sz)] = 2;
  while (!queue.empty()) {
    const auto [x, y, z] = queue.front();
    queue.pop_front();
    const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& d : step) {
      const int a = x + d[0], b = y + d[1], c = z + d[2];
      if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
      std::uint8_t& s = state[index(a, b, c)];
      if (s != 1) continue;
      s = 2;
      queue.push_back({a, b, c});
    }
  }
  for (std::size_t r = 0; r < rooms.size(); ++r) {
    std::size_t free = 0, reached = 0;
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const std::uint8_t s = state[index(x, y, z)];
          if (s == 0 || !rooms[r].contains(center(x, y, z))) continue;
          ++free;
          reached += s == 2;
        }
    if (free == 0 || 2 * reached < free) {
      std::ostringstream what;
      what << "room " << r << " cannot be reached from the start (" << reached << " of " << free
           << " free cells)";
      problems.push_back(what.str());
    }
  }
  return problems;
}

int scene_generate_command(int rooms, std::uint64_t seed, const std::filesystem::path& out,
                           std::ostream& out_stream, std::ostream& err) {
  try {
    const GeneratedScene scene = generate_scene({rooms, seed});
    write_file_atomically(out, scene.yaml);
    out_stream << "scene: " << out.string() << " (" << scene.rooms.size() << " rooms, seed " << seed
               << ")\n";
    return 0;
  } catch (const std::exception& e) {
    err << "vantage scene generate: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace vantage::sim
