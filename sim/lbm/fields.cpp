#include "sim/lbm/fields.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace je::lbm {

namespace {

inline void feq(double rho, double ux, double uy, double* out) {
  const double usq = 1.5 * (ux * ux + uy * uy);
  for (int q = 0; q < kQ; ++q) {
    const double cu = kCx[q] * ux + kCy[q] * uy;
    out[q] = kW[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - usq);
  }
}

template <class T>
inline void moments_at(const Lattice<T>& lat, std::size_t c, double& rho, double& jx,
                       double& jy) {
  rho = jx = jy = 0;
  for (int q = 0; q < kQ; ++q) {
    const double f = lat.src(q)[c];
    rho += f;
    jx += kCx[q] * f;
    jy += kCy[q] * f;
  }
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

template <class T>
void init_equilibrium(Lattice<T>& lat, double rho, double ux, double uy) {
  double f[kQ];
  feq(rho, ux, uy, f);
  const std::size_t n = lat.cells_with_halo();
  for (int pass = 0; pass < 2; ++pass) {
    for (int q = 0; q < kQ; ++q)
      for (std::size_t c = 0; c < n; ++c) lat.src(q)[c] = T(f[q]);
    lat.swap();
  }
}

template <class T>
void init_equilibrium(Lattice<T>& lat, const InitFn& fn) {
  init_equilibrium(lat, 1.0, 0.0, 0.0);
  double f[kQ];
  for (int pass = 0; pass < 2; ++pass) {
    for (int y = 0; y < lat.ny(); ++y)
      for (int x = 0; x < lat.nx(); ++x) {
        double rho = 1, ux = 0, uy = 0;
        fn(x, y, rho, ux, uy);
        feq(rho, ux, uy, f);
        for (int q = 0; q < kQ; ++q) lat.src(q)[lat.idx(x, y)] = T(f[q]);
      }
    lat.swap();
  }
}

template <class T>
void macroscopic(const Lattice<T>& lat, const CollisionParams& p, float* rho, float* ux,
                 float* uy) {
  const int nx = lat.nx(), ny = lat.ny();
  const double hfx = 0.5 * p.force_x, hfy = 0.5 * p.force_y;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::size_t c = lat.idx(x, y), o = std::size_t(y) * nx + x;
      if (lat.flags()[c] != kFluid) {
        if (rho) rho[o] = kNaN;
        if (ux) ux[o] = kNaN;
        if (uy) uy[o] = kNaN;
        continue;
      }
      double r, jx, jy;
      moments_at(lat, c, r, jx, jy);
      // Post-collision moments carry rho u + F/2; subtract the other half.
      if (rho) rho[o] = float(r);
      if (ux) ux[o] = float((jx - hfx) / r);
      if (uy) uy[o] = float((jy - hfy) / r);
    }
}

void vorticity(int nx, int ny, const std::uint8_t* flags, const float* ux, const float* uy,
               float* w) {
  const int s = nx + 2;
  auto fluid = [&](int x, int y) {
    return x >= 0 && x < nx && y >= 0 && y < ny && flags[std::size_t(y + 1) * s + x + 1] == kFluid;
  };
  auto at = [&](const float* a, int x, int y) { return double(a[std::size_t(y) * nx + x]); };
  // d a / d axis with central differences when both neighbours are fluid, one-sided otherwise.
  auto deriv = [&](const float* a, int x, int y, int dx, int dy) {
    const bool up = fluid(x + dx, y + dy), dn = fluid(x - dx, y - dy);
    if (up && dn) return 0.5 * (at(a, x + dx, y + dy) - at(a, x - dx, y - dy));
    if (up) return at(a, x + dx, y + dy) - at(a, x, y);
    if (dn) return at(a, x, y) - at(a, x - dx, y - dy);
    return 0.0;
  };
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::size_t o = std::size_t(y) * nx + x;
      if (!fluid(x, y)) {
        w[o] = kNaN;
        continue;
      }
      w[o] = float(deriv(uy, x, y, 1, 0) - deriv(ux, x, y, 0, 1));
    }
}

template <class T>
void deviatoric_stress(const Lattice<T>& lat, const CollisionParams& p, float* sxx, float* sxy) {
  const int nx = lat.nx(), ny = lat.ny();
  const double snu = 1.0 / p.tau, pre = 1.0 - 0.5 * snu;
  const double fx = p.force_x, fy = p.force_y;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::size_t o = std::size_t(y) * nx + x;
      if (lat.flags()[lat.idx(x, y)] != kFluid) {
        if (sxx) sxx[o] = kNaN;
        if (sxy) sxy[o] = kNaN;
        continue;
      }
      double f[kQ], rho = 0, jx = 0, jy = 0;
      for (int q = 0; q < kQ; ++q) {
        f[q] = lat.src(q)[lat.idx(x - kCx[q], y - kCy[q])];
        rho += f[q];
        jx += kCx[q] * f[q];
        jy += kCy[q] * f[q];
      }
      const double ux = (jx + 0.5 * fx) / rho, uy = (jy + 0.5 * fy) / rho;
      double e[kQ];
      feq(rho, ux, uy, e);
      double pxx = 0, pxy = 0;  // (Pi_xx - Pi_yy)/2 and Pi_xy of f^neq
      for (int q = 0; q < kQ; ++q) {
        const double ne = f[q] - e[q];
        pxx += 0.5 * (kCx[q] * kCx[q] - kCy[q] * kCy[q]) * ne;
        pxy += kCx[q] * kCy[q] * ne;
      }
      if (sxx) sxx[o] = float(-pre * (pxx + 0.5 * (fx * ux - fy * uy)));
      if (sxy) sxy[o] = float(-pre * (pxy + 0.5 * (fx * uy + ux * fy)));
    }
}

template <class T>
double total_mass(const Lattice<T>& lat) {
  const int nx = lat.nx(), ny = lat.ny();
  std::vector<double> rows(ny, 0.0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ny; ++y) {
    double s = 0;
    for (int x = 0; x < nx; ++x) {
      const std::size_t c = lat.idx(x, y);
      if (lat.flags()[c] != kFluid) continue;
      for (int q = 0; q < kQ; ++q) s += double(lat.src(q)[c]);
    }
    rows[y] = s;
  }
  double m = 0;
  for (double r : rows) m += r;
  return m;
}

template <class T>
double mass_flux_column(const Lattice<T>& lat, const CollisionParams& p, int x) {
  double s = 0;
  for (int y = 0; y < lat.ny(); ++y) {
    const std::size_t c = lat.idx(x, y);
    if (lat.flags()[c] != kFluid) continue;
    double r, jx, jy;
    moments_at(lat, c, r, jx, jy);
    s += jx - 0.5 * p.force_x;
  }
  return s;
}

template <class T>
double mass_flux_row(const Lattice<T>& lat, const CollisionParams& p, int y) {
  double s = 0;
  for (int x = 0; x < lat.nx(); ++x) {
    const std::size_t c = lat.idx(x, y);
    if (lat.flags()[c] != kFluid) continue;
    double r, jx, jy;
    moments_at(lat, c, r, jx, jy);
    s += jy - 0.5 * p.force_y;
  }
  return s;
}

#define JE_FIELDS_INST(T)                                                                   \
  template void init_equilibrium<T>(Lattice<T>&, double, double, double);                   \
  template void init_equilibrium<T>(Lattice<T>&, const InitFn&);                            \
  template void macroscopic<T>(const Lattice<T>&, const CollisionParams&, float*, float*,   \
                               float*);                                                     \
  template void deviatoric_stress<T>(const Lattice<T>&, const CollisionParams&, float*,     \
                                     float*);                                               \
  template double total_mass<T>(const Lattice<T>&);                                         \
  template double mass_flux_column<T>(const Lattice<T>&, const CollisionParams&, int);      \
  template double mass_flux_row<T>(const Lattice<T>&, const CollisionParams&, int);
JE_FIELDS_INST(float)
JE_FIELDS_INST(double)
#undef JE_FIELDS_INST

}  // namespace je::lbm
