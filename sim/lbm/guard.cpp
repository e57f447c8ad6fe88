#include "sim/lbm/guard.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace je::lbm {

namespace {
struct RowWorst {
  bool finite = true;
  int x_bad = -1;
  double mach = -1, rmin = 1e300, rmax = -1e300;
  int x_mach = -1;
};
}  // namespace

template <class T>
GuardReport check(const Lattice<T>& lat, double mach_limit) {
  const int nx = lat.nx(), ny = lat.ny();
  std::vector<RowWorst> rows(ny);
  const double inv_cs = std::sqrt(3.0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y) {
    RowWorst w;
    for (int x = 0; x < nx; ++x) {
      const std::size_t c = lat.idx(x, y);
      if (lat.flags()[c] != kFluid) continue;
      double rho = 0, jx = 0, jy = 0;
      for (int q = 0; q < kQ; ++q) {
        const double f = lat.src(q)[c];
        rho += f;
        jx += kCx[q] * f;
        jy += kCy[q] * f;
      }
      if (!std::isfinite(rho) || !std::isfinite(jx) || !std::isfinite(jy) || rho <= 0) {
        if (w.finite) w.x_bad = x;
        w.finite = false;
        continue;
      }
      const double ma = std::sqrt(jx * jx + jy * jy) / rho * inv_cs;
      if (ma > w.mach) {
        w.mach = ma;
        w.x_mach = x;
      }
      w.rmin = std::min(w.rmin, rho);
      w.rmax = std::max(w.rmax, rho);
    }
    rows[y] = w;
  }
  GuardReport r;
  r.rho_min = 1e300;
  r.rho_max = -1e300;
  for (int y = 0; y < ny; ++y) {
    const RowWorst& w = rows[y];
    if (!w.finite && r.finite) {
      r.finite = false;
      r.x = w.x_bad;
      r.y = y;
    }
    if (w.mach > r.max_mach) {
      r.max_mach = w.mach;
      if (r.finite) {
        r.x = w.x_mach;
        r.y = y;
      }
    }
    r.rho_min = std::min(r.rho_min, w.rmin);
    r.rho_max = std::max(r.rho_max, w.rmax);
  }
  r.ok = r.finite && r.max_mach < mach_limit;
  return r;
}

std::string GuardReport::diagnosis() const {
  std::ostringstream s;
  if (!finite) {
    s << "LBM: non-finite or non-positive density at cell (" << x << ", " << y << "). "
      << "Likely cause: grid Reynolds number u dx/nu too high for the collision model (tau "
      << "close to 1/2; with TRT or MRT magic s_q the slowly relaxed odd moments make the "
      << "velocity inlet unstable first), Mach too high (last max Ma " << max_mach
      << "), or an inlet started without a ramp. Fix: refine dx (lower u dx/nu), raise tau "
      << "(coarser dt), use MRT with its default s_q rather than TRT near tau = 1/2, lower the "
      << "lattice velocity, or ramp the inlet.";
  } else if (!ok) {
    s << "LBM: local Mach number " << max_mach << " at cell (" << x << ", " << y
      << ") exceeds the guard's limit " << kGuardMachLimit
      << " (compressibility error ~ Ma^2, blow-up near Ma 0.4-0.5). "
      << "Fix: reduce the lattice velocity (smaller dt, i.e. larger lattice_speed), or "
      << "refine dx.";
  } else {
    s << "LBM: ok, max Ma " << max_mach << ", rho in [" << rho_min << ", " << rho_max << "]";
  }
  return s.str();
}

template GuardReport check<float>(const Lattice<float>&, double);
template GuardReport check<double>(const Lattice<double>&, double);

}  // namespace je::lbm
