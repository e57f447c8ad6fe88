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
constexpr std::uint32_t kReleasing = std::numeric_limits<std::uint32_t>::max() - 1;
constexpr std::size_t kMaxWarnings = 100;
// dirty_ bits: links now; cover at the next update; (while marking) a cell released inside the
// grain's circle, which it may take over, so its cover is recomputed at the next update.
constexpr std::uint8_t kDirtyNow = 1, kDirtyCover = 2, kReleasedInside = 4;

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
  links_.local_reference = true;
}

template <class T>
void MovingGrains<T>::guard(const BodyMotion& m) const {
  const double lim2 = opt_.max_cells_per_step * opt_.max_cells_per_step;
  for (std::size_t b = 0; b < m.size(); ++b) {
    const double ddx = grid_.image_dx(m.x[b] - prev_x_[b]), ddy = grid_.image_dy(m.y[b] - prev_y_[b]);
    const double d2 = ddx * ddx + ddy * ddy, v2 = m.ux[b] * m.ux[b] + m.uy[b] * m.uy[b];
    if (!(std::max(d2, v2) <= lim2)) {  // also catches NaN
      const double worst = std::sqrt(std::max(d2, v2));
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
  for (const std::uint32_t b : todo_) {  // only rebuilt grains can have changed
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
  dirty_.assign(n, 0);
  todo_.clear();
  todo_.reserve(n);
  built_x_.assign(n, 0.0);
  built_y_.assign(n, 0.0);
  built_r_.assign(n, 0.0);
  margin_.assign(n, 0.0);
  link_x_.assign(n, 0.0);
  link_y_.assign(n, 0.0);
  mark_.assign(n, 0);
  same_.assign(n, 0);
  full_.clear();
  full_.reserve(n);
  relink_.clear();
  relink_.reserve(n);
  pending_.resize(n);
  prev_x_ = m.x;
  prev_y_ = m.y;
  last_ux_ = prev_ux_ = m.ux;
  last_uy_ = prev_uy_ = m.uy;
  last_omega_ = prev_omega_ = m.omega;
  wall_ = m;
  links_.body_begin.reserve(n + 1);
  rebuild(lat, m, true);
}

template <class T>
const BodyMotion& MovingGrains<T>::wall_motion(const BodyMotion& m) {
  ensure(m.size() == prev_ux_.size(), "MovingGrains::wall_motion: grain count changed");
  const std::size_t n = m.size();
  if (wall_.size() != n) wall_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    wall_.x[b] = m.x[b];
    wall_.y[b] = m.y[b];
    wall_.r[b] = m.r[b];
    wall_.ux[b] = 0.5 * (m.ux[b] + prev_ux_[b]);
    wall_.uy[b] = 0.5 * (m.uy[b] + prev_uy_[b]);
    wall_.omega[b] = 0.5 * (m.omega[b] + prev_omega_[b]);
  }
  return wall_;
}

template <class T>
void MovingGrains<T>::update(lbm::Lattice<T>& lat, const BodyMotion& m) {
  ensure(m.size() == covered_.size(), "MovingGrains::update: grain count changed");
  guard(m);
  // Velocities of the cycle before this one: the refill below and the next links() use the
  // mean of the new end-of-cycle velocity and the previous one (wall_motion()).
  std::swap(prev_ux_, last_ux_);
  std::swap(prev_uy_, last_uy_);
  std::swap(prev_omega_, last_omega_);
  std::copy(m.ux.begin(), m.ux.end(), last_ux_.begin());
  std::copy(m.uy.begin(), m.uy.end(), last_uy_.begin());
  std::copy(m.omega.begin(), m.omega.end(), last_omega_.begin());
  wall_motion(m);
  rebuild(lat, m, false);
  std::copy(m.x.begin(), m.x.end(), prev_x_.begin());
  std::copy(m.y.begin(), m.y.end(), prev_y_.begin());
}

// A cell changed state (or owner): the links of every grain owning a cell within 2 cells
// (fluid node at distance 1, Bouzidi second node at distance 2) must be rebuilt. A released
// cell whose centre lies inside such a grain's circle also gets that grain's cover recomputed
// at the next update (it takes the cell over then); any other neighbour keeps its cover.
template <class T>
void MovingGrains<T>::mark_neighbours_dirty(std::uint32_t cell, bool released, const BodyMotion& m) {
  const Grid& g = grid_;
  const int cx = g.cell_x(cell), cy = g.cell_y(cell);
  const std::uint32_t n = std::uint32_t(dirty_.size());
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      int x = cx + dx, y = cy + dy;
      if (!g.wrap(x, y)) continue;
      const std::uint32_t o = owner_[g.idx(x, y)];
      if (o >= n) continue;
      dirty_[o] |= kDirtyNow;
      if (released && !(dirty_[o] & kReleasedInside)) {
        const double px = g.image_dx(cx + 0.5 - m.x[o]), py = g.image_dy(cy + 0.5 - m.y[o]);
        if (px * px + py * py < m.r[o] * m.r[o]) dirty_[o] |= kReleasedInside;
      }
    }
}

template <class T>
void MovingGrains<T>::rebuild(lbm::Lattice<T>& lat, const BodyMotion& m, bool first) {
  const Grid& g = grid_;
  std::uint8_t* flags = lat.flags();
  T* src[kQ];
  for (int i = 0; i < kQ; ++i) src[i] = lat.src(i);
  const std::size_t n = m.size();

  // 0. Which grains: cover (and links) rebuilt where a cell centre may have crossed the circle
  //    (moved at least the margin since the cover was built), the radius changed, or a
  //    neighbour changed a cell near them in the last update; links only re-fractioned
  //    (relink_of) where the grain moved beyond the relink tolerance since its links were
  //    computed but its cover cannot have changed.
  todo_.clear();
  relink_.clear();
  const double tol2 = opt_.relink_tolerance * opt_.relink_tolerance;
  for (std::size_t b = 0; b < n; ++b) {
    const std::uint8_t was = dirty_[b];
    dirty_[b] = 0;
    bool need = first || (was & kDirtyCover) || m.r[b] != built_r_[b] || opt_.relink_tolerance <= 0;
    if (!need) {
      const double ddx = g.image_dx(m.x[b] - built_x_[b]), ddy = g.image_dy(m.y[b] - built_y_[b]);
      const double d2 = ddx * ddx + ddy * ddy;
      need = !(d2 <= 0) && !(d2 < margin_[b] * margin_[b]);  // also NaN
    }
    if (need) {
      todo_.push_back(std::uint32_t(b));
      continue;
    }
    const double ddx = g.image_dx(m.x[b] - link_x_[b]), ddy = g.image_dy(m.y[b] - link_y_[b]);
    if (!(ddx * ddx + ddy * ddy <= tol2)) relink_.push_back(std::uint32_t(b));
  }
  const long nt = long(todo_.size());

  // 1. New cover per grain to rebuild (parallel only for many grains; per-grain buffers).
#pragma omp parallel for schedule(dynamic, 8) if (todo_.size() > opt_.parallel_grains)
  for (long k = 0; k < nt; ++k) {
    const std::uint32_t b = todo_[k];
    clipped_[b] = cover_of(b, m, flags);
    built_x_[b] = m.x[b];
    built_y_[b] = m.y[b];
    built_r_[b] = m.r[b];
  }

  // 2. Releases (serial, grain order): old cover minus new cover.
  released_.clear();
  for (const std::uint32_t b : todo_) {
    const auto& now = scratch_[b];
    same_[b] = now == covered_[b];
    if (same_[b]) continue;  // same cells: nothing released, nothing covered (3.)
    for (std::uint32_t c : covered_[b]) {
      if (std::binary_search(now.begin(), now.end(), c)) continue;
      if (owner_[c] != b) continue;
      owner_[c] = kReleasing;
      flags[c] = lbm::kFluid;
      released_.push_back({c, b});
    }
  }
  for (const Released& rel : released_) mark_neighbours_dirty(rel.cell, true, m);
  // 3. Covers (serial): fluid cells entering a grain give it their momentum (Aidun 1998).
  for (const std::uint32_t b : todo_) {
    auto& now = scratch_[b];
    if (same_[b]) continue;  // all its cells are already its own
    std::size_t kept = 0;
    for (std::uint32_t c : now) {
      if (owner_[c] == b) { now[kept++] = c; continue; }
      if (owner_[c] == kReleasing) {  // handed from one grain to another: no fluid in between
        owner_[c] = b;
        flags[c] = lbm::kSolid;
        now[kept++] = c;
        mark_neighbours_dirty(c, false, m);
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
      owner_[c] = b;
      flags[c] = lbm::kSolid;
      now[kept++] = c;
      if (!first) mark_neighbours_dirty(c, false, m);
    }
    now.resize(kept);
    std::swap(covered_[b], now);
  }
  // 4. Refill released nodes (serial; neighbours still releasing are not used as sources), with
  //    the wall velocity the links see (wall_: two-cycle mean, see the header).
  const BodyMotion& w = first ? m : wall_;
  for (const Released& rel : released_) {
    const std::uint32_t c = rel.cell, b = rel.grain;
    if (owner_[c] != kReleasing) continue;  // re-covered by another grain
    const int x = g.cell_x(c), y = g.cell_y(c);
    const double rx = g.image_dx(x + 0.5 - m.x[b]), ry = g.image_dy(y + 0.5 - m.y[b]);
    const double uwx = w.ux[b] - w.omega[b] * ry, uwy = w.uy[b] + w.omega[b] * rx;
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

  // 5. Links: rebuilt (links_of) for the grains whose cover changed and for those next to a
  //    changed cell; re-fractioned only (relink_of) for the grains whose cover was recomputed
  //    but came out the same (the margin is a lower bound, so most recomputed covers do) and
  //    for those of step 0 that moved beyond the tolerance. Parallel only for many grains
  //    (per-grain buffers; read-only on flags/owner). A grain marked only by a neighbour
  //    recomputes its cover next update (a cell released inside its circle by another grain is
  //    then taken over).
  // todo_[0, nt): the grains of step 0, in grain order (sorted).
  full_.clear();
  for (long k = 0; k < nt; ++k) {
    const std::uint32_t b = todo_[k];
    mark_[b] = 1;  // recomputed cover
    if (first || !same_[b]) {
      full_.push_back(b);
      mark_[b] = 2;  // links rebuilt
    }
  }
  for (std::size_t b = 0; b < n; ++b)
    if (dirty_[b] & kDirtyNow) {
      if (!mark_[b]) {
        dirty_[b] = (dirty_[b] & kReleasedInside) ? kDirtyCover : 0;
      } else {
        dirty_[b] = 0;
      }
      if (mark_[b] != 2) {
        full_.push_back(std::uint32_t(b));
        mark_[b] = 2;
      }
    }
  for (long k = 0; k < nt; ++k) {
    const std::uint32_t b = todo_[k];
    if (mark_[b] == 1) relink_.push_back(b);  // same cover, no changed cell near it
  }
  std::size_t nr = 0;
  for (const std::uint32_t b : relink_)  // relinks of grains whose links are rebuilt: dropped
    if (mark_[b] != 2) relink_[nr++] = b;
  relink_.resize(nr);
  for (const std::uint32_t b : todo_) mark_[b] = same_[b] = 0;
  for (const std::uint32_t b : full_) mark_[b] = 0;
  const long nl = long(full_.size()), nrl = long(nr);
  rebuilt_ = full_.size() + relink_.size();
  const bool par = full_.size() + relink_.size() > opt_.parallel_grains;
#pragma omp parallel if (par)
  {
#pragma omp for schedule(dynamic, 8) nowait
    for (long k = 0; k < nl; ++k) {
      const std::uint32_t b = full_[k];
      links_of(b, m, flags);
      link_x_[b] = m.x[b];
      link_y_[b] = m.y[b];
    }
#pragma omp for schedule(dynamic, 32)
    for (long k = 0; k < nrl; ++k) relink_of(relink_[k], m);
  }
  n_links_ = 0;
  for (const auto& v : grain_links_) n_links_ += v.size();
  links_stale_ = true;
  report_edges(m);
}

template <class T>
const LinkSet& MovingGrains<T>::links() const {
  if (!links_stale_) return links_;
  links_.links.clear();
  links_.body_begin.assign(1, 0);
  for (const auto& v : grain_links_) {
    for (const GrainLink& l : v)
      links_.links.push_back(
          Link{l.cell, l.q, l.delta, std::uint32_t(links_.body_begin.size() - 1), l.second_fluid});
    links_.body_begin.push_back(std::uint32_t(links_.links.size()));
  }
  links_stale_ = false;
  return links_;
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
  for (const auto& v : grain_links_) b += v.capacity() * sizeof(GrainLink);
  b += (covered_.capacity() + scratch_.capacity()) * sizeof(std::vector<std::uint32_t>);
  b += grain_links_.capacity() * sizeof(std::vector<GrainLink>);
  b += clipped_.capacity() + warned_.capacity() + dirty_.capacity() +
       (todo_.capacity() + relink_.capacity() + full_.capacity()) * sizeof(std::uint32_t) +
       mark_.capacity() + same_.capacity() +
       released_.capacity() * sizeof(Released);
  for (const auto* v : {&built_x_, &built_y_, &built_r_, &margin_, &link_x_, &link_y_, &prev_x_, &prev_y_, &last_ux_,
                        &last_uy_, &last_omega_, &prev_ux_, &prev_uy_, &prev_omega_})
    b += v->capacity() * sizeof(double);
  b += wall_.bytes_allocated() + pending_.bytes_allocated() + links_.bytes_allocated();
  for (const auto& w : warnings_) b += w.capacity();
  return b;
}

template class MovingGrains<float>;
template class MovingGrains<double>;

}  // namespace je::coupling
