#pragma once
// [SECTION] Walls: rigid, immovable boundaries for the grains (infinite mass, zero velocity).
// The domain sides x = 0, x = Lx, y = 0, y = Ly, each on/off, plus arbitrary straight segments
// (round-capped: the closest point may be an end point). Same contact law as grain-grain with
// j = wall: 1/m_j = 1/I_j = 0, lever arm R_j = 0, R_eff = R_i.
// Cost per step: 4 comparisons per disk for the sides, one closest-point test per disk and
// segment (segments are meant to be few: nozzles, steps).
#include <vector>

#include "sim/core/core.hpp"

namespace je::dem {

struct WallSegment {
  Vec2 a, b;  // end points (m)
};

struct Walls {
  double lx = 0, ly = 0;  // domain size (m); a side wall at lx / ly needs lx / ly > 0
  bool left = false, right = false, bottom = false, top = false;
  std::vector<WallSegment> segments;

  static Walls box(double lx, double ly, bool left, bool right, bool bottom, bool top) {
    Walls w;
    w.lx = lx;
    w.ly = ly;
    w.left = left;
    w.right = right;
    w.bottom = bottom;
    w.top = top;
    return w;
  }
  bool any() const { return left || right || bottom || top || !segments.empty(); }
};

// Throws InputError for a right/top wall without a positive lx/ly or a zero-length segment.
void validate(const Walls& w);

}  // namespace je::dem
