#pragma once
// Small drivers shared by the lbm tests: a boundary + kernel + swap loop and profile helpers.
#include <cmath>
#include <vector>

#include "sim/lbm/boundary.hpp"
#include "sim/lbm/collision.hpp"
#include "sim/lbm/fields.hpp"

namespace je::lbm::test {

template <class T>
struct Run {
  Lattice<T> lat;
  CollisionParams p;
  StreamCollideFn<T> fn = nullptr;
  DomainBoundary<T> bc;
  SolidLinks<T> solids;
  std::vector<double> u_inlet;

  Run(int nx, int ny, const CollisionParams& params, const SideSpec& sides,
      std::vector<InletSpec> inlets = {})
      : lat(nx, ny), p(params), u_inlet(inlets.size(), 0.0) {
    fn = pick_stream_collide<T>(p);
    bc.build(nx, ny, sides, inlets, lat.flags());
  }
  void rebuild_solids() { solids.build(lat); }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      bc.apply(lat, u_inlet);
      solids.apply(lat);
      fn(lat, p);
      lat.swap();
    }
  }
  std::vector<float> ux() const {
    std::vector<float> u(std::size_t(lat.nx()) * lat.ny());
    macroscopic(lat, p, nullptr, u.data(), nullptr);
    return u;
  }
  std::vector<float> uy() const {
    std::vector<float> u(std::size_t(lat.nx()) * lat.ny());
    macroscopic(lat, p, nullptr, nullptr, u.data());
    return u;
  }
  std::vector<float> rho() const {
    std::vector<float> r(std::size_t(lat.nx()) * lat.ny());
    macroscopic(lat, p, r.data(), nullptr, nullptr);
    return r;
  }
};

// Velocity straight from the populations in double (macroscopic() rounds to float, too coarse
// for round-off checks).
template <class T>
inline void velocity_d(const Lattice<T>& lat, const CollisionParams& p, int x, int y, double& ux,
                       double& uy) {
  double rho = 0, jx = 0, jy = 0;
  for (int q = 0; q < kQ; ++q) {
    const double f = lat.src(q)[lat.idx(x, y)];
    rho += f;
    jx += kCx[q] * f;
    jy += kCy[q] * f;
  }
  ux = (jx - 0.5 * p.force_x) / rho;
  uy = (jy - 0.5 * p.force_y) / rho;
}

// Least-squares slope of log(err) against log(n).
inline double loglog_slope(const std::vector<double>& n, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = double(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

inline SideSpec periodic_x_walls_y() {
  SideSpec s;
  s.left = s.right = SideKind::Periodic;
  s.bottom = s.top = SideKind::Wall;
  return s;
}
inline SideSpec all_periodic() {
  SideSpec s;
  s.left = s.right = s.bottom = s.top = SideKind::Periodic;
  return s;
}

}  // namespace je::lbm::test
