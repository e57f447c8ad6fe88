#include "sim/coupling/moving_grains.hpp"
// [SECTION] MovingGrains<T>: the per-grain geometry passes (new cover, links, re-fractioning),
// each read-only on shared state and writing only its grain's buffers, so update() may run them
// in parallel over grains (moving_grains.hpp).

#include <algorithm>
#include <cmath>

#include "sim/coupling/geometry.hpp"

namespace je::coupling {

using lbm::kCx;
using lbm::kCy;
using lbm::kQ;

// New cover of grain b into scratch_[b] (sorted), its clip state and margin (a lower bound of
// the distance of the nearest cell centre to the circle, over the box grown by one: cells
// further out are more than a cell away). Read-only on shared state.
template <class T>
bool MovingGrains<T>::cover_of(std::size_t b, const BodyMotion& m, const std::uint8_t* flags) {
  const Grid& g = grid_;
  auto& cov = scratch_[b];
  cov.clear();
  const double X = m.x[b], Y = m.y[b], r = m.r[b];
  bool clipped = false, sorted = true;
  // margin = min |d - r| = |d^2 - r^2| / (d + r) over the cells tested, exact (a sqrt) only for
  // the cells whose cheap lower bound |d^2 - r^2| / (2 r + 3) (d + r < 2 r + 3) is below the
  // current minimum, a few per grain. The exact distance lets a grain move ~(2 r + 3) / 2 r
  // times further (1.3-1.6x at r_h = 2.5-5) before its cover must be recomputed.
  double margin = 1e300;
  const double inv_sum = 1.0 / (2.0 * r + 3.0);
  const int x0 = int(std::floor(X - r - 0.5)), x1 = int(std::ceil(X + r - 0.5));
  const int y0 = int(std::floor(Y - r - 0.5)), y1 = int(std::ceil(Y + r - 0.5));
  for (int y = y0 - 1; y <= y1 + 1; ++y)
    for (int x = x0 - 1; x <= x1 + 1; ++x) {
      const double dx = x + 0.5 - X, dy = y + 0.5 - Y;
      const double d2 = dx * dx + dy * dy;
      const double gap = std::abs(d2 - r * r);
      if (gap * inv_sum < margin) margin = std::min(margin, gap / (std::sqrt(d2) + r));
      if (d2 >= r * r) continue;
      int wx = x, wy = y;
      if (!g.wrap(wx, wy)) { clipped = true; continue; }
      const std::size_t c = g.idx(wx, wy);
      if (flags[c] == lbm::kSolid && owner_[c] == kNone) continue;  // static geometry
      if (!cov.empty() && cov.back() >= c) sorted = false;            // wrapped
      cov.push_back(std::uint32_t(c));
    }
  if (!sorted) std::sort(cov.begin(), cov.end());
  margin_[b] = margin * (1.0 - 1e-12);  // the sqrt's rounding: stay a lower bound
  return clipped;
}

// Links of grain b from its covered cells: every (x_f, q) with x_f fluid and x_f + c_q a cell
// of b, each exactly once (x_f + c_q is unique). Read-only on shared state.
template <class T>
void MovingGrains<T>::links_of(std::size_t b, const BodyMotion& m, const std::uint8_t* flags) {
  const Grid& g = grid_;
  auto& out = grain_links_[b];
  out.clear();
  const double X = m.x[b], Y = m.y[b], r = m.r[b];
  // Fast path: the cells and their 2-neighbourhood inside the domain, no wrap (index offsets).
  const bool inner = X - r - 3 >= 0 && X + r + 3 < g.nx && Y - r - 3 >= 0 && Y + r + 3 < g.ny;
  const long stride = g.stride();
  for (std::uint32_t s : covered_[b]) {
    const int sy = int(s / std::uint32_t(stride)) - 1, sx = int(s - (sy + 1) * stride) - 1;
    for (int q = 1; q < kQ; ++q) {
      int fx = sx - kCx[q], fy = sy - kCy[q];
      std::size_t c;
      bool second = false;
      if (inner) {
        const long off = kCx[q] + kCy[q] * stride;
        c = std::size_t(long(s) - off);
        if (flags[c] != lbm::kFluid) continue;
        second = flags[std::size_t(long(c) - off)] == lbm::kFluid;
      } else {
        if (!g.wrap(fx, fy)) continue;  // beyond a closed edge: the domain boundary's
        c = g.idx(fx, fy);
        if (flags[c] != lbm::kFluid) continue;
        int bx = fx - kCx[q], by = fy - kCy[q];
        second = g.wrap(bx, by) && flags[g.idx(bx, by)] == lbm::kFluid;
      }
      double d = circle_link_fraction(g.image_dx(fx + 0.5 - X), g.image_dy(fy + 0.5 - Y), q, 0.0,
                                      0.0, r);
      if (!(d > 0)) d = 1.0;  // grazing link at round-off
      const float df = float(std::min(d, 1.0));
      // Bouzidi branch decided once (link.hpp, GrainLink); same test as the general fill's
      const std::uint8_t kind = double(df) < 0.5 ? (second ? 2 : 0) : 1;
      const std::uint32_t c2 = kind == 2 ? std::uint32_t(long(c) - g.offset(q)) : std::uint32_t(c);
      out.push_back(GrainLink{std::uint32_t(c), c2, std::uint16_t(fx), std::uint16_t(fy), df,
                              std::uint8_t(q), std::uint8_t(kind == 1 ? lbm::kOpp[q] : q), kind,
                              second});
    }
  }
}

// Grain b moved beyond the relink tolerance but not enough to change its cover (nor did any
// cell near it change): the same links (x_f, q), new wall fractions and Bouzidi branches at the
// new position. Writes only grain b's links.
template <class T>
void MovingGrains<T>::relink_of(std::size_t b, const BodyMotion& m) {
  const Grid& g = grid_;
  const double X = m.x[b], Y = m.y[b], r = m.r[b];
  const long stride = g.stride();
  for (GrainLink& l : grain_links_[b]) {
    // circle_link_fraction (geometry.hpp) and the grazing fallback to 1 written without
    // branches (the Bouzidi branch of neighbouring links is random: a mispredicted branch per
    // link cost more than the arithmetic). Same values.
    const int q = l.q;
    const double ex = lbm::kCx[q], ey = lbm::kCy[q];
    const double px = g.image_dx(l.x + 0.5 - X), py = g.image_dy(l.y + 0.5 - Y);
    const double a = ex * ex + ey * ey;
    const double bq = ex * px + ey * py;
    const double c = px * px + py * py - r * r;
    const double disc = bq * bq - a * c;
    // (...) / a with a = 1 (axes) or 2 (diagonals) as a product by 1 or 1/2: exact, same bits.
    const double t0 = (-bq - std::sqrt(std::max(disc, 0.0))) * (q >= 5 ? 0.5 : 1.0);
    const bool crosses = c > 0 && disc >= 0 && t0 > 0 && t0 <= 1;
    const float df = float(crosses ? t0 : 1.0);
    const bool lo = double(df) < 0.5, k2 = lo && l.second_fluid;
    l.delta = df;
    l.kind = std::uint8_t(k2 ? 2 : (lo ? 0 : 1));
    const long o = (long(lbm::kCx[q]) + long(lbm::kCy[q]) * stride) * long(k2);
    l.cell2 = std::uint32_t(long(l.cell) - o);
    l.q2 = std::uint8_t(lo ? q : lbm::kOpp[q]);
  }
  link_x_[b] = X;
  link_y_[b] = Y;
}

#define JE_MG_INSTANTIATE(T)                                                                  \
  template bool MovingGrains<T>::cover_of(std::size_t, const BodyMotion&, const std::uint8_t*); \
  template void MovingGrains<T>::links_of(std::size_t, const BodyMotion&, const std::uint8_t*); \
  template void MovingGrains<T>::relink_of(std::size_t, const BodyMotion&);
JE_MG_INSTANTIATE(float)
JE_MG_INSTANTIATE(double)
#undef JE_MG_INSTANTIATE

}  // namespace je::coupling
