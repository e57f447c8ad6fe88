#pragma once
// [SECTION] Exact link geometry and the builder of static (built-once) link lists.
//
// A link (x_f, q) joins a fluid cell centre x_f to the solid cell centre x_f + c_q; its wall
// fraction delta = |x_b - x_f| / |c_q| is the smallest t in (0,1] with x_f + t c_q on the
// surface (Bouzidi, Firdaouss & Lallemand 2001). For a disk of hydraulic radius r_h centred at
// X: |x_f + t c_q - X|^2 = r_h^2, smallest root. A cell is solid when its CENTRE is inside.
//
// The generic builder takes a Shape (inside test + intersection + bounding box), so off-lattice
// flat walls (Couette test), fixed disks (obstacles, fixed beds) and anything else share one
// code path. Static shapes are marked and linked once at set-up (full bounding-box sweeps are
// fine there; moving grains use MovingGrains instead).
// Cells outside a closed domain edge are skipped (the domain boundary owns those ghost slots);
// along a periodic axis shapes wrap. Where two shapes overlap, the first one owns the cell.
#include <cmath>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sim/coupling/body_motion.hpp"
#include "sim/coupling/link.hpp"

namespace je::coupling {

// Smallest t in (0,1] with |(xf, yf) + t c_q - (cx, cy)| = r; -1 if the link does not cross.
// Inline: the moving grains evaluate it for every link they (re)build (~100 per grain).
inline double circle_link_fraction(double xf, double yf, int q, double cx, double cy, double r) {
  const double ex = lbm::kCx[q], ey = lbm::kCy[q];
  const double px = xf - cx, py = yf - cy;
  const double a = ex * ex + ey * ey;
  const double b = ex * px + ey * py;
  const double c = px * px + py * py - r * r;
  const double disc = b * b - a * c;
  if (c <= 0 || disc < 0) return -1;  // starts inside (not a fluid->solid link) or misses
  const double t0 = (-b - std::sqrt(disc)) / a;  // entry point
  return (t0 > 0 && t0 <= 1) ? t0 : -1;
}

struct Box {  // lattice coordinates, inclusive cell range of candidate solid cells (unwrapped)
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;
};

struct Shape {
  Box box;
  std::function<bool(double, double)> inside;             // point (lattice coords) solid?
  std::function<double(double, double, int)> fraction;  // (x_f, y_f, q) -> delta in (0,1]
};

// Disk of radius r (lattice lengths) at (cx, cy).
Shape disk_shape(double cx, double cy, double r);
// Half plane: solid where (p - p0) . n < 0, n points into the fluid (need not be unit).
// Box: the whole domain of `grid`.
Shape half_plane_shape(const Grid& grid, double px, double py, double nx, double ny);

// Marks every shape's cells kSolid in `flags` (Lattice flags, with halo) and returns the links,
// body b = shape b. Warnings (shape partly outside a closed domain edge, shape without any
// link) are appended when `warnings` is non-null.
LinkSet build_static_links(const Grid& grid, std::uint8_t* flags, std::span<const Shape> shapes,
                           std::vector<std::string>* warnings = nullptr);

// Fixed disks (obstacles, fixed beds): shapes from `motion` (lattice units, r = hydraulic r).
LinkSet build_fixed_disks(const Grid& grid, std::uint8_t* flags, const BodyMotion& motion,
                          std::vector<std::string>* warnings = nullptr);

}  // namespace je::coupling
