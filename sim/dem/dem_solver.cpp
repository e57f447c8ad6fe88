#include "sim/dem/dem_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace je::dem {

namespace {

constexpr std::size_t kBlock = 4096;  // fixed reduction blocks (thread-count independent)
// Below this many items a loop runs on one thread: a parallel region costs ~1-5 us, more than
// the work. Results do not depend on it (every loop is thread-count independent).
constexpr std::size_t kParallelMin = 1024;

// The box sides become planes once, at construction, so the per-disk loop has no per-side
// option test.
std::vector<DemSolver::Plane> planes_of(const Walls& w) {
  std::vector<DemSolver::Plane> p;
  if (w.left) p.push_back({-1, 0, 0});
  if (w.right) p.push_back({1, 0, w.lx});
  if (w.bottom) p.push_back({0, -1, 0});
  if (w.top) p.push_back({0, 1, w.ly});
  return p;
}

}  // namespace

DemSolver::DemSolver(Disks& disks, DemConfig cfg)
    : d_(&disks), cfg_(std::move(cfg)),
      grain_law_(pick_contact_law(cfg_.grain)), wall_law_(pick_contact_law(cfg_.wall)),
      planes_(planes_of(cfg_.walls)), n_walls_(planes_.size() + cfg_.walls.segments.size()) {
  grain_history_ = std::visit([](auto law) { return decltype(law)::kHasHistory; }, grain_law_);
  wall_history_ = std::visit([](auto law) { return decltype(law)::kHasHistory; }, wall_law_);
  validate(cfg_.grain, "grains.contact");
  validate(cfg_.wall, "walls.contact");
  validate(cfg_.walls);
  if (!(cfg_.skin_fraction >= 0)) throw InputError("", "grains.skin_fraction", "skin must be >= 0");
}

void DemSolver::step(double dt) {
  update_neighbours();
  compute_contacts(dt);
  integrate(dt);
}

void DemSolver::rebuild() {
  const Disks& d = *d_;
  const std::size_t n = d.size();
  // Tangential-spring history survives the rebuild, keyed by (min, max) index (xi is
  // invariant under swapping i and j). A changed disk count invalidates indices: drop it.
  std::vector<std::pair<std::uint64_t, double>> old;
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  if (xb_.size() == n) {
    const auto op = cells_.pairs();
    for (std::size_t k = 0; k < xi_.size() && k < op.size(); ++k)
      if (xi_[k] != 0) old.emplace_back(key(op[k].i, op[k].j), xi_[k]);
    std::sort(old.begin(), old.end());
  }
  if (wall_history_ && wall_xi_.size() != n * n_walls_) wall_xi_.assign(n * n_walls_, 0.0);
  double rmin = n ? d.r[0] : 0;
  for (std::size_t i = 0; i < n; ++i) rmin = std::min(rmin, d.r[i]);
  skin_ = cfg_.skin_fraction * rmin;
  cells_.build(d.x, d.y, d.r, skin_);
  xb_ = d.x;
  yb_ = d.y;
  {
    const auto np = cells_.pairs();
    xi_.assign(grain_history_ ? np.size() : 0, 0.0);  // no history without the spring law
    if (!old.empty())
      for (std::size_t k = 0; k < np.size(); ++k) {
        const std::uint64_t kk = key(np[k].i, np[k].j);
        auto it = std::lower_bound(old.begin(), old.end(), std::make_pair(kk, -HUGE_VAL));
        if (it != old.end() && it->first == kk) xi_[k] = it->second;
      }
  }
  // CSR of each disk's pairs, in pair order (the fixed summation order).
  const auto pairs = cells_.pairs();
  csr_start_.assign(n + 1, 0);
  for (const Pair& p : pairs) {
    ++csr_start_[p.i + 1];
    ++csr_start_[p.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) csr_start_[i + 1] += csr_start_[i];
  csr_.resize(2 * pairs.size());
  std::vector<std::uint32_t> fill(csr_start_.begin(), csr_start_.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    csr_[fill[pairs[k].i]++] = static_cast<std::uint32_t>(k << 1);
    csr_[fill[pairs[k].j]++] = static_cast<std::uint32_t>((k << 1) | 1u);
  }
  pfx_.resize(pairs.size());
  pfy_.resize(pairs.size());
  pti_.resize(pairs.size());
  ptj_.resize(pairs.size());
  force_rebuild_ = false;
  ++rebuilds_;
}

void DemSolver::update_neighbours() {
  const Disks& d = *d_;
  const std::size_t n = d.size();
  stats_.rebuilt = false;
  if (force_rebuild_ || xb_.size() != n || skin_ <= 0) {
    rebuild();
    stats_.rebuilt = true;
    return;
  }
  // Verlet criterion: rebuild when a disk moved more than skin/2 (two disks then could have
  // closed the skin between them).
  double m2 = 0;
  const double* x = d.x.data();
  const double* y = d.y.data();
#pragma omp parallel for schedule(static) reduction(max : m2) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - xb_[i], dy = y[i] - yb_[i];
    m2 = std::max(m2, dx * dx + dy * dy);
  }
  if (!(m2 < 0.25 * skin_ * skin_)) {  // also catches NaN
    rebuild();
    stats_.rebuilt = true;
  }
}

void DemSolver::compute_contacts(double dt) {
  std::visit([&](auto law) { contacts_impl<decltype(law)>(dt); }, grain_law_);
}

template <class Law>
void DemSolver::contacts_impl(double dt) {
  Disks& d = *d_;
  const std::size_t n = d.size();
  const auto pairs = cells_.pairs();
  const std::size_t np = pairs.size();
  fcx_.resize(n);
  fcy_.resize(n);
  tcz_.resize(n);
  const double* x = d.x.data();
  const double* y = d.y.data();
  const double* vx = d.vx.data();
  const double* vy = d.vy.data();
  const double* w = d.omega.data();
  const double* r = d.r.data();
  const double* im = d.inv_mass.data();
  const double* ii = d.inv_inertia.data();
  const ContactParams gp = cfg_.grain;
  const ContactParams wp = cfg_.wall;
  const std::vector<WallSegment>& segs = cfg_.walls.segments;
  double max_ratio = 0;
  std::size_t ncontacts = 0;

  // 1) Pair forces into the per-pair buffer (each pair written by exactly one thread).
#pragma omp parallel for schedule(static) reduction(max : max_ratio) reduction(+ : ncontacts) \
    if (np > kParallelMin)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pairs[k].i, j = pairs[k].j;
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double d2 = dx * dx + dy * dy;
    const double rs = r[i] + r[j];
    if (d2 >= rs * rs) {
      pfx_[k] = pfy_[k] = pti_[k] = ptj_[k] = 0;
      if constexpr (Law::kHasHistory) xi_[k] = 0;
      continue;
    }
    const double dist = std::sqrt(d2);
    const double inv = dist > 0 ? 1.0 / dist : 0.0;
    PairInput c;
    c.nx = dist > 0 ? dx * inv : 1.0;
    c.ny = dy * inv;
    c.delta = rs - dist;
    c.dvx = vx[i] - vx[j];
    c.dvy = vy[i] - vy[j];
    c.omega_i = w[i];
    c.omega_j = w[j];
    c.r_i = r[i] - 0.5 * c.delta;  // lever arms to the mid-overlap contact point
    c.r_j = r[j] - 0.5 * c.delta;
    c.r_eff = r[i] * r[j] / rs;
    c.inv_m_i = im[i];
    c.inv_m_j = im[j];
    c.inv_i_i = ii[i];
    c.inv_i_j = ii[j];
    if constexpr (Law::kHasHistory) c.xi = xi_[k];
    const PairForce f = Law::evaluate(gp, c, dt);
    if constexpr (Law::kHasHistory) xi_[k] = f.xi;
    pfx_[k] = f.fx;
    pfy_[k] = f.fy;
    pti_[k] = f.tz_i;
    ptj_[k] = f.tz_j;
    max_ratio = std::max(max_ratio, c.delta / std::min(r[i], r[j]));
    ++ncontacts;
  }

  // 2) Per disk: its pairs in fixed order, then its own wall contacts (disk-owned writes).
  std::visit(
      [&](auto wall_law) {
        using WallLaw = decltype(wall_law);
#pragma omp parallel for schedule(static) reduction(max : max_ratio) reduction(+ : ncontacts) \
    if (n > kParallelMin)
        for (std::size_t i = 0; i < n; ++i) {
          double fx = 0, fy = 0, tz = 0;
          for (std::uint32_t e = csr_start_[i]; e < csr_start_[i + 1]; ++e) {
            const std::uint32_t k = csr_[e] >> 1;
            if (csr_[e] & 1u) {
              fx -= pfx_[k];
              fy -= pfy_[k];
              tz += ptj_[k];
            } else {
              fx += pfx_[k];
              fy += pfy_[k];
              tz += pti_[k];
            }
          }
          PairInput c;
          c.dvx = vx[i];
          c.dvy = vy[i];
          c.omega_i = w[i];
          c.omega_j = 0;
          c.r_i = r[i];
          c.r_j = 0;
          c.r_eff = r[i];
          c.inv_m_i = im[i];
          c.inv_m_j = 0;
          c.inv_i_i = ii[i];
          c.inv_i_j = 0;
          // (no history: wall_xi_ is empty, its data() null, and null + offset is undefined)
          double* wxi = WallLaw::kHasHistory ? wall_xi_.data() + i * n_walls_ : nullptr;
          std::size_t wk = 0;  // wall index: planes, then segments
          // clang 14 does not capture into this OpenMP region (inside a generic lambda) what only
          // the lambda below names ("reference to local variable declared in enclosing function"):
          // name it here
          const ContactParams& wall_params = wp;
          const double step = dt;
          auto add = [&](double nx, double ny, double delta) {
            c.nx = nx;
            c.ny = ny;
            c.delta = delta;
            c.r_i = r[i] - 0.5 * delta;
            if constexpr (WallLaw::kHasHistory) c.xi = wxi[wk];
            const PairForce f = WallLaw::evaluate(wall_params, c, step);
            if constexpr (WallLaw::kHasHistory) wxi[wk] = f.xi;
            fx += f.fx;
            fy += f.fy;
            tz += f.tz_i;
            max_ratio = std::max(max_ratio, delta / r[i]);
            ++ncontacts;
          };
          for (const Plane& p : planes_) {
            const double delta = r[i] - (p.c - (p.nx * x[i] + p.ny * y[i]));
            if (delta > 0)
              add(p.nx, p.ny, delta);
            else if constexpr (WallLaw::kHasHistory)
              wxi[wk] = 0;
            ++wk;
          }
          for (const WallSegment& s : segs) {
            const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
            const double px = x[i] - s.a.x, py = y[i] - s.a.y;
            const double t = std::clamp((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0);
            const double cx = s.a.x + t * ex - x[i], cy = s.a.y + t * ey - y[i];
            const double dist2 = cx * cx + cy * cy;
            if (dist2 < r[i] * r[i] && dist2 > 0) {
              const double dist = std::sqrt(dist2);
              add(cx / dist, cy / dist, r[i] - dist);
            } else if constexpr (WallLaw::kHasHistory) {
              wxi[wk] = 0;
            }
            ++wk;
          }
          fcx_[i] = fx;
          fcy_[i] = fy;
          tcz_[i] = tz;
        }
      },
      wall_law_);

  stats_.max_overlap_ratio = max_ratio;
  stats_.contacts = ncontacts;
  if (!(max_ratio <= cfg_.max_overlap_ratio))
    throw InstabilityError(
        "DEM instability: overlap/R = " + std::to_string(max_ratio) + " exceeds " +
        std::to_string(cfg_.max_overlap_ratio) +
        " (dem.compute_contacts). Likely cause: DEM time step too large for kn/m* (stability "
        "needs dt < 2/sqrt(kn/m*_min); use recommended_dt() = t_c/50), kn too small for the "
        "load, or grains launched into each other. Fix: reduce dt (more sub-cycles) or raise kn.");
}

void DemSolver::integrate(double dt) {
  const bool g = cfg_.gravity.x != 0 || cfg_.gravity.y != 0, damped = cfg_.local_damping > 0;
  if (g && damped) integrate_impl<true, true>(dt);
  else if (g) integrate_impl<true, false>(dt);
  else if (damped) integrate_impl<false, true>(dt);
  else integrate_impl<false, false>(dt);
}

template <bool Gravity, bool Damped>
void DemSolver::integrate_impl(double dt) {
  Disks& d = *d_;
  const std::size_t n = d.size();
  ensure(fcx_.size() == n, "DemSolver::integrate before compute_contacts");
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  ke_blocks_.assign(nb, 0.0);
  const double gx = cfg_.gravity.x, gy = cfg_.gravity.y, alpha = cfg_.local_damping;
  auto sgn = [](double v) { return double((v > 0) - (v < 0)); };
  double* x = d.x.data();
  double* y = d.y.data();
  double* vx = d.vx.data();
  double* vy = d.vy.data();
  double* th = d.theta.data();
  double* w = d.omega.data();
  const double* im = d.inv_mass.data();
  const double* ii = d.inv_inertia.data();
  const double* fex = d.fx_ext.data();
  const double* fey = d.fy_ext.data();
  const double* tez = d.tz_ext.data();
  const double* fcx = fcx_.data();
  const double* fcy = fcy_.data();
  const double* tcz = tcz_.data();
  // Symplectic Euler: v(n+1) = v(n) + a(x(n), v(n)) dt; x(n+1) = x(n) + v(n+1) dt.
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    double ke = 0;
    for (std::size_t i = i0; i < i1; ++i) {
      double ax = (fcx[i] + fex[i]) * im[i];
      double ay = (fcy[i] + fey[i]) * im[i];
      if constexpr (Gravity) {
        ax += gx;
        ay += gy;
      }
      double aw = (tcz[i] + tez[i]) * ii[i];
      if constexpr (Damped) {  // on the total load per unit mass (DemConfig::local_damping)
        ax -= alpha * std::abs(ax) * sgn(vx[i]);
        ay -= alpha * std::abs(ay) * sgn(vy[i]);
        aw -= alpha * std::abs(aw) * sgn(w[i]);
      }
      vx[i] += ax * dt;
      vy[i] += ay * dt;
      w[i] += aw * dt;
      x[i] += vx[i] * dt;
      y[i] += vy[i] * dt;
      th[i] += w[i] * dt;
      const double m = im[i] > 0 ? 1.0 / im[i] : 0.0;
      const double inertia = ii[i] > 0 ? 1.0 / ii[i] : 0.0;
      ke += 0.5 * (m * (vx[i] * vx[i] + vy[i] * vy[i]) + inertia * w[i] * w[i]);
    }
    ke_blocks_[b] = ke;
  }
  double ke = 0;
  for (double v : ke_blocks_) ke += v;
  stats_.kinetic_energy = ke;
  if (!std::isfinite(ke))
    throw InstabilityError(
        "DEM instability: non-finite kinetic energy after dem.integrate. Likely cause: a "
        "non-finite external load from the coupling, or an exploding contact (dt above the "
        "stability bound 2/sqrt(kn/m*_min)). Fix: check the hydrodynamic loads; reduce dt.");
}

std::size_t DemSolver::bytes_allocated() const {
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return cells_.bytes_allocated() + cap(xb_) + cap(yb_) + cap(csr_start_) + cap(csr_) + cap(pfx_) +
         cap(pfy_) + cap(pti_) + cap(ptj_) + cap(fcx_) + cap(fcy_) + cap(tcz_) + cap(ke_blocks_) + cap(xi_) + cap(wall_xi_);
}

double kinetic_energy(const Disks& d) {
  const std::size_t n = d.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> blocks(nb, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < nb; ++b) {
    double ke = 0;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      const double m = d.inv_mass[i] > 0 ? 1.0 / d.inv_mass[i] : 0.0;
      const double inertia = d.inv_inertia[i] > 0 ? 1.0 / d.inv_inertia[i] : 0.0;
      ke += 0.5 * (m * (d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]) + inertia * d.omega[i] * d.omega[i]);
    }
    blocks[b] = ke;
  }
  double ke = 0;
  for (double v : blocks) ke += v;
  return ke;
}

double max_speed(const Disks& d) {
  const std::size_t n = d.size();
  double m2 = 0;
#pragma omp parallel for schedule(static) reduction(max : m2) if (n > kParallelMin)
  for (std::size_t i = 0; i < n; ++i) m2 = std::max(m2, d.vx[i] * d.vx[i] + d.vy[i] * d.vy[i]);
  return std::sqrt(m2);
}

}  // namespace je::dem
