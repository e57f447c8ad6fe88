#include "sim/coupling/moving_grains.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/core/core.hpp"
#include "sim/coupling/geometry.hpp"

namespace je::coupling {

using lbm::kCx;
using lbm::kCy;
using lbm::kQ;
using lbm::kW;

namespace {
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kReleasing = kNone - 1;
constexpr std::size_t kMaxWarnings = 100;

inline double feq(int i, double rho, double ux, double uy) {
  const double cu = kCx[i] * ux + kCy[i] * uy;
  return kW[i] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy));
}

template <class T>
inline void moments(T* const* src, std::size_t c, double& rho, double& jx, double& jy) {
  rho = jx = jy = 0;
  for (int i = 0; i < kQ; ++i) {
    const double f = src[i][c];
    rho += f;
    jx += kCx[i] * f;
    jy += kCy[i] * f;
  }
}

double segment_distance(const Segment& s, double px, double py) {
  const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((px - s.x0) * dx + (py - s.y0) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (s.x0 + t * dx), py - (s.y0 + t * dy));
}
}  // namespace

template <class T>
MovingGrains<T>::MovingGrains(const Grid& g, MovingGrainsOptions opt)
    : grid_(g), opt_(std::move(opt)), owner_(g.cells_with_halo(), kNone) {
  links_.grid = g;
}

template <class T>
void MovingGrains<T>::guard(const BodyMotion& m) const {
  for (std::size_t b = 0; b < m.size(); ++b) {
    const double d = std::hypot(grid_.image_dx(m.x[b] - prev_x_[b]),
                                grid_.image_dy(m.y[b] - prev_y_[b]));
    const double v = std::hypot(m.ux[b], m.uy[b]);
    const double worst = std::max(d, v);
    if (worst > opt_.max_cells_per_step) {
      const LatticeScale& s = opt_.scale;
      char msg[768];
      std::snprintf(msg, sizeof msg,
                    "coupling: grain %zu moved %.3g cells in one LBM step (speed %.3g m/s), above "
                    "the limit of %.3g cells/step (%.3g m/s at dx = %.3g m, dt = %.3g s). The "
                    "solid map and links cannot follow it (missed cover/uncover, force spikes). "
                    "Likely cause: grain ejected by an overlap (contact stiffness, DEM time step) "
                    "or a flow faster than the lattice resolves. Fix: raise lattice_speed "
                    "(smaller dt), or reduce dx, or check the DEM contact parameters.",
                    b, worst, s.velocity_si(worst), opt_.max_cells_per_step,
                    s.velocity_si(opt_.max_cells_per_step), s.dx, s.dt);
      throw InstabilityError(msg);
    }
  }
}

template <class T>
void MovingGrains<T>::report_edges(const BodyMotion& m) {
  for (std::size_t b = 0; b < m.size(); ++b) {
    if (warned_[b] || warnings_.size() >= kMaxWarnings) continue;
    std::string why;
    if (clipped_[b]) why = "extends beyond a closed domain edge (cells outside skipped)";
    for (const Segment& s : opt_.inlets)
      if (segment_distance(s, m.x[b], m.y[b]) < m.r[b]) why = "overlaps an inlet segment";
    if (why.empty()) continue;
    warned_[b] = 1;
    char at[96];
    std::snprintf(at, sizeof at, " at (%.4g, %.4g) m", opt_.scale.length_si(m.x[b]),
                  opt_.scale.length_si(m.y[b]));
    warnings_.push_back("coupling: grain " + std::to_string(b) + at + " " + why);
  }
}

template <class T>
void MovingGrains<T>::initialise(lbm::Lattice<T>& lat, const BodyMotion& m) {
  ensure(lat.nx() == grid_.nx && lat.ny() == grid_.ny, "MovingGrains: lattice size differs");
  const std::size_t n = m.size();
  covered_.assign(n, {});
  scratch_.assign(n, {});
  grain_links_.assign(n, {});
  clipped_.assign(n, 0);
  warned_.assign(n, 0);
  pending_.resize(n);
  prev_x_ = m.x;
  prev_y_ = m.y;
  mark_and_link(lat, m, true);
}

template <class T>
void MovingGrains<T>::update(lbm::Lattice<T>& lat, const BodyMotion& m) {
  ensure(m.size() == covered_.size(), "MovingGrains::update: grain count changed");
  guard(m);
  mark_and_link(lat, m, false);
  prev_x_ = m.x;
  prev_y_ = m.y;
}

template <class T>
void MovingGrains<T>::mark_and_link(lbm::Lattice<T>& lat, const BodyMotion& m, bool first) {
  const Grid& g = grid_;
  std::uint8_t* flags = lat.flags();
  T* src[kQ];
  for (int i = 0; i < kQ; ++i) src[i] = lat.src(i);
  const long n = long(m.size());

  // 1. New cover per grain (parallel, read-only on shared state).
#pragma omp parallel for schedule(dynamic, 16) if (n > 32)
  for (long b = 0; b < n; ++b) {
    auto& cov = scratch_[b];
    cov.clear();
    const double X = m.x[b], Y = m.y[b], r = m.r[b];
    bool clipped = false;
    for (int y = int(std::floor(Y - r - 0.5)); y <= int(std::ceil(Y + r - 0.5)); ++y)
      for (int x = int(std::floor(X - r - 0.5)); x <= int(std::ceil(X + r - 0.5)); ++x) {
        const double dx = x + 0.5 - X, dy = y + 0.5 - Y;
        if (dx * dx + dy * dy >= r * r) continue;
        int wx = x, wy = y;
        if (!g.wrap(wx, wy)) { clipped = true; continue; }
        const std::size_t c = g.idx(wx, wy);
        if (flags[c] == lbm::kSolid && owner_[c] == kNone) continue;  // static geometry
        cov.push_back(std::uint32_t(c));
      }
    std::sort(cov.begin(), cov.end());
    clipped_[b] = clipped;
  }

  // 2. Releases (serial, grain order): old cover minus new cover.
  released_.clear();
  for (long b = 0; b < n; ++b) {
    const auto& now = scratch_[b];
    for (std::uint32_t c : covered_[b]) {
      if (std::binary_search(now.begin(), now.end(), c)) continue;
      if (owner_[c] != std::uint32_t(b)) continue;
      owner_[c] = kReleasing;
      flags[c] = lbm::kFluid;
      released_.push_back({c, std::uint32_t(b)});
    }
  }
  // 3. Covers (serial): fluid cells entering a grain give it their momentum (Aidun 1998).
  for (long b = 0; b < n; ++b) {
    auto& now = scratch_[b];
    std::size_t kept = 0;
    for (std::uint32_t c : now) {
      if (owner_[c] == std::uint32_t(b)) { now[kept++] = c; continue; }
      if (owner_[c] == kReleasing) {  // handed from one grain to another: no fluid in between
        owner_[c] = std::uint32_t(b);
        flags[c] = lbm::kSolid;
        now[kept++] = c;
        continue;
      }
      if (owner_[c] != kNone || flags[c] != lbm::kFluid) continue;  // another grain's cell
      if (!first) {
        double rho, jx, jy;
        moments(src, c, rho, jx, jy);
        const double rx = g.image_dx(g.cell_x(c) + 0.5 - m.x[b]);
        const double ry = g.image_dy(g.cell_y(c) + 0.5 - m.y[b]);
        pending_.fx[b] += jx;
        pending_.fy[b] += jy;
        pending_.tz[b] += rx * jy - ry * jx;
      }
      owner_[c] = std::uint32_t(b);
      flags[c] = lbm::kSolid;
      now[kept++] = c;
    }
    now.resize(kept);
    std::swap(covered_[b], now);
  }
  // 4. Refill released nodes (serial; neighbours still releasing are not used as sources).
  for (const Released& rel : released_) {
    const std::uint32_t c = rel.cell, b = rel.grain;
    if (owner_[c] != kReleasing) continue;  // re-covered by another grain
    const int x = g.cell_x(c), y = g.cell_y(c);
    const double rx = g.image_dx(x + 0.5 - m.x[b]), ry = g.image_dy(y + 0.5 - m.y[b]);
    const double uwx = m.ux[b] - m.omega[b] * ry, uwy = m.uy[b] + m.omega[b] * rx;
    double rho_sum = 0;
    int n_fluid = 0, best_q = -1;
    double best_dot = -1e300;
    const double rn = std::hypot(rx, ry);
    for (int i = 1; i < kQ; ++i) {
      int nx = x + kCx[i], ny = y + kCy[i];
      if (!g.wrap(nx, ny)) continue;
      const std::size_t nc = g.idx(nx, ny);
      if (flags[nc] != lbm::kFluid || owner_[nc] == kReleasing) continue;
      double rho, jx, jy;
      moments(src, nc, rho, jx, jy);
      rho_sum += rho;
      ++n_fluid;
      const double dot = (kCx[i] * rx + kCy[i] * ry) / (rn * std::hypot(kCx[i], kCy[i]) + 1e-300);
      if (dot > best_dot) { best_dot = dot; best_q = i; }
    }
    const double rho_bar = n_fluid ? rho_sum / n_fluid : 1.0;
    double fneq[kQ] = {};
    if (opt_.refill_nonequilibrium && best_q > 0) {
      int nx = x + kCx[best_q], ny = y + kCy[best_q];
      g.wrap(nx, ny);
      const std::size_t nc = g.idx(nx, ny);
      double rho, jx, jy;
      moments(src, nc, rho, jx, jy);
      for (int i = 0; i < kQ; ++i) fneq[i] = double(src[i][nc]) - feq(i, rho, jx / rho, jy / rho);
    }
    for (int i = 0; i < kQ; ++i) src[i][c] = T(feq(i, rho_bar, uwx, uwy) + fneq[i]);
    pending_.fx[b] -= rho_bar * uwx;
    pending_.fy[b] -= rho_bar * uwy;
    pending_.tz[b] -= rho_bar * (rx * uwy - ry * uwx);
  }
  for (const Released& rel : released_)
    if (owner_[rel.cell] == kReleasing) owner_[rel.cell] = kNone;

  // 5. Links per grain (parallel, read-only on flags/owner), then flattened in grain order.
#pragma omp parallel for schedule(dynamic, 16) if (n > 32)
  for (long b = 0; b < n; ++b) {
    auto& out = grain_links_[b];
    out.clear();
    const double X = m.x[b], Y = m.y[b], r = m.r[b];
    for (int y = int(std::floor(Y - r - 0.5)) - 1; y <= int(std::ceil(Y + r - 0.5)) + 1; ++y)
      for (int x = int(std::floor(X - r - 0.5)) - 1; x <= int(std::ceil(X + r - 0.5)) + 1; ++x) {
        int wx = x, wy = y;
        if (!g.wrap(wx, wy)) continue;
        const std::size_t c = g.idx(wx, wy);
        if (flags[c] != lbm::kFluid) continue;
        for (int q = 1; q < kQ; ++q) {
          int nx = wx + kCx[q], ny = wy + kCy[q];
          if (!g.wrap(nx, ny)) continue;
          if (owner_[g.idx(nx, ny)] != std::uint32_t(b)) continue;
          double d = circle_link_fraction(x + 0.5, y + 0.5, q, X, Y, r);
          if (!(d > 0)) d = 1.0;  // grazing link at round-off
          int bx = wx - kCx[q], by = wy - kCy[q];
          const bool second = g.wrap(bx, by) && flags[g.idx(bx, by)] == lbm::kFluid;
          out.push_back(Link{std::uint32_t(c), std::uint8_t(q), float(std::min(d, 1.0)),
                             std::uint32_t(b), second});
        }
      }
  }
  links_.links.clear();
  links_.body_begin.assign(1, 0);
  for (long b = 0; b < n; ++b) {
    links_.links.insert(links_.links.end(), grain_links_[b].begin(), grain_links_[b].end());
    links_.body_begin.push_back(std::uint32_t(links_.links.size()));
  }
  report_edges(m);
}

template <class T>
void MovingGrains<T>::take_bookkeeping(BodyForces& f) {
  ensure(f.size() == pending_.size(), "take_bookkeeping: force array size differs");
  for (std::size_t b = 0; b < f.size(); ++b) {
    f.fx[b] += pending_.fx[b];
    f.fy[b] += pending_.fy[b];
    f.tz[b] += pending_.tz[b];
  }
  pending_.zero();
}

template <class T>
std::size_t MovingGrains<T>::bytes_allocated() const {
  std::size_t b = owner_.capacity() * sizeof(std::uint32_t);
  for (const auto& v : covered_) b += v.capacity() * sizeof(std::uint32_t);
  for (const auto& v : scratch_) b += v.capacity() * sizeof(std::uint32_t);
  for (const auto& v : grain_links_) b += v.capacity() * sizeof(Link);
  b += (covered_.capacity() + scratch_.capacity()) * sizeof(std::vector<std::uint32_t>);
  b += grain_links_.capacity() * sizeof(std::vector<Link>);
  b += clipped_.capacity() + warned_.capacity() + released_.capacity() * sizeof(Released);
  b += (prev_x_.capacity() + prev_y_.capacity()) * sizeof(double);
  b += pending_.bytes_allocated() + links_.bytes_allocated();
  for (const auto& w : warnings_) b += w.capacity();
  return b;
}

template class MovingGrains<float>;
template class MovingGrains<double>;

}  // namespace je::coupling
