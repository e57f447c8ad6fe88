#include "sim/coupling/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/core/core.hpp"

namespace je::coupling {

using lbm::kCx;
using lbm::kCy;
using lbm::kQ;

Shape disk_shape(double cx, double cy, double r) {
  Shape s;
  s.box = {int(std::floor(cx - r - 0.5)), int(std::ceil(cx + r - 0.5)),
           int(std::floor(cy - r - 0.5)), int(std::ceil(cy + r - 0.5))};
  s.inside = [=](double x, double y) {
    return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r;
  };
  s.fraction = [=](double x, double y, int q) {
    return circle_link_fraction(x, y, q, cx, cy, r);
  };
  return s;
}

Shape half_plane_shape(const Grid& g, double px, double py, double nx, double ny) {
  Shape s;
  s.box = {0, g.nx - 1, 0, g.ny - 1};
  s.inside = [=](double x, double y) { return (x - px) * nx + (y - py) * ny < 0; };
  s.fraction = [=](double x, double y, int q) {
    const double cn = kCx[q] * nx + kCy[q] * ny;
    if (cn >= 0) return -1.0;
    const double t = ((px - x) * nx + (py - y) * ny) / cn;
    return (t > 0 && t <= 1) ? t : -1.0;
  };
  return s;
}

LinkSet build_static_links(const Grid& g, std::uint8_t* flags, std::span<const Shape> shapes,
                           std::vector<std::string>* warnings) {
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // Set-up only scratch (4 B/cell, freed on return): which shape owns each solid cell.
  std::vector<std::uint32_t> owner(g.cells_with_halo(), kNone);
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Shape& sh = shapes[s];
    bool clipped = false;
    for (int y = sh.box.y0; y <= sh.box.y1; ++y)
      for (int x = sh.box.x0; x <= sh.box.x1; ++x) {
        if (!sh.inside(x + 0.5, y + 0.5)) continue;
        int wx = x, wy = y;
        if (!g.wrap(wx, wy)) { clipped = true; continue; }
        const std::size_t i = g.idx(wx, wy);
        if (owner[i] != kNone) continue;
        if (flags[i] == lbm::kSolid) continue;  // pre-existing solid (another builder)
        owner[i] = std::uint32_t(s);
        flags[i] = lbm::kSolid;
      }
    if (clipped && warnings)
      warnings->push_back("shape " + std::to_string(s) +
                          " extends beyond a closed domain edge; the part outside is cut off");
  }
  LinkSet ls;
  ls.grid = g;
  ls.body_begin.assign(1, 0);
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Shape& sh = shapes[s];
    // Candidate fluid cells: the box grown by one; along a periodic axis at most one period,
    // so no (x_f, q) is visited twice.
    int x0 = sh.box.x0 - 1, x1 = sh.box.x1 + 1, y0 = sh.box.y0 - 1, y1 = sh.box.y1 + 1;
    if (g.periodic_x && x1 - x0 + 1 > g.nx) x1 = x0 + g.nx - 1;
    if (g.periodic_y && y1 - y0 + 1 > g.ny) y1 = y0 + g.ny - 1;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        int wx = x, wy = y;
        if (!g.wrap(wx, wy)) continue;
        const std::size_t i = g.idx(wx, wy);
        if (flags[i] != lbm::kFluid) continue;
        for (int q = 1; q < kQ; ++q) {
          int nx = x + kCx[q], ny = y + kCy[q];
          if (!sh.inside(nx + 0.5, ny + 0.5)) continue;
          if (!g.wrap(nx, ny)) continue;
          if (owner[g.idx(nx, ny)] != s) continue;
          double d = sh.fraction(x + 0.5, y + 0.5, q);
          if (!(d > 0)) d = 1.0;  // round-off at a grazing link: wall at the solid centre
          int bx = x - kCx[q], by = y - kCy[q];
          const bool second = g.wrap(bx, by) && flags[g.idx(bx, by)] == lbm::kFluid;
          ls.links.push_back(Link{std::uint32_t(i), std::uint8_t(q), float(std::min(d, 1.0)),
                                  std::uint32_t(s), second});
        }
      }
    ls.body_begin.push_back(std::uint32_t(ls.links.size()));
    if (warnings && ls.count(s) == 0)
      warnings->push_back("shape " + std::to_string(s) + " has no fluid link (too small or buried)");
  }
  return ls;
}

LinkSet build_fixed_disks(const Grid& g, std::uint8_t* flags, const BodyMotion& m,
                          std::vector<std::string>* warnings) {
  std::vector<Shape> shapes;
  shapes.reserve(m.size());
  for (std::size_t b = 0; b < m.size(); ++b) shapes.push_back(disk_shape(m.x[b], m.y[b], m.r[b]));
  return build_static_links(g, flags, shapes, warnings);
}

}  // namespace je::coupling
