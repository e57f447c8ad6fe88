// Domain boundaries: walls, moving walls, inlets, outlets; wall shear stress.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "lbm_test_util.hpp"
#include "sim/core/core.hpp"
#include "sim/lbm/guard.hpp"

using namespace je::lbm;
using je::lbm::test::Run;

namespace {

// Force-driven Poiseuille between half-way walls at y = 0 and y = N:
// u(y) = F/(2 rho nu) y (N - y), u_max = F N^2 / (8 nu). Returns the L2 relative error at the
// cell centres after `diffusive_times` N^2/nu steps, starting from the analytic profile.
double poiseuille_force_error(const CollisionParams& base, int n, double u_max,
                              double diffusive_times = 3.0) {
  CollisionParams p = base;
  const double nu = (p.tau - 0.5) / 3;
  p.force_x = 8 * nu * u_max / (double(n) * n);
  const auto exact = [&](double y) { return p.force_x / (2 * nu) * y * (n - y); };
  Run<double> r(2, n, p, je::lbm::test::periodic_x_walls_y());
  init_equilibrium(r.lat, [&](int, int y, double& rho, double& ux, double& uy) {
    rho = 1;
    ux = exact(y + 0.5);
    uy = 0;
  });
  r.step(int(diffusive_times * n * n / nu));
  double num = 0, den = 0;
  for (int y = 0; y < n; ++y) {
    double ux, uy;
    je::lbm::test::velocity_d(r.lat, p, 0, y, ux, uy);
    num += (ux - exact(y + 0.5)) * (ux - exact(y + 0.5));
    den += exact(y + 0.5) * exact(y + 0.5);
  }
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("Force-driven Poiseuille: BGK second order, TRT 3/16 and magic MRT exact",
          "[validation]") {
  // References: He, Zou, Luo & Dembo 1997 (J. Stat. Phys. 87:115): half-way bounce-back BGK
  // Poiseuille error is O(h^2) with a tau-dependent wall slip; Ginzburg, Verhaeghe &
  // d'Humieres 2008: TRT Lambda = 3/16 (and MRT magic s_q) puts the wall exactly mid-link,
  // parabola exact to round-off. Diffusive scaling u_max = 0.05 * 8/N, tau = 0.8.
  // Tolerances: slope of log(L2) vs log(N) in [1.8, 2.2]; exact cases L2 < 1e-10.
  CollisionParams bgk;
  bgk.tau = 0.8;
  std::vector<double> ns, errs;
  for (int n : {8, 16, 32, 64}) {
    ns.push_back(n);
    errs.push_back(poiseuille_force_error(bgk, n, 0.05 * 8 / n));
  }
  const double slope = -je::lbm::test::loglog_slope(ns, errs);
  INFO("BGK L2 errors " << errs[0] << " " << errs[1] << " " << errs[2] << " " << errs[3]
                        << ", order " << slope);
  CHECK(slope > 1.8);
  CHECK(slope < 2.2);
  CHECK(errs[3] < 1e-3);

  CollisionParams trt = bgk;
  trt.model = Collision::Trt;
  trt.trt_lambda = 3.0 / 16;
  // Magic s_q is exact only with s_e = s_eps = s_nu (then MRT is TRT 3/16); with the LL
  // rates the energy moments see the quadratic |j|^2 equilibrium and the parabola is off by
  // O(Ma^2) (measured 1e-6 to 7e-6): bound 2e-5.
  CollisionParams mrt = bgk;
  mrt.model = Collision::Mrt;
  mrt.magic_sq = true;
  for (double tau : {0.6, 1.5}) {
    trt.tau = mrt.tau = tau;
    CollisionParams mrt_trt = mrt;
    mrt_trt.s_e = mrt_trt.s_eps = 1.0 / tau;
    const double et = poiseuille_force_error(trt, 16, 0.05, 8.0);
    const double emt = poiseuille_force_error(mrt_trt, 16, 0.05, 8.0);
    const double em = poiseuille_force_error(mrt, 16, 0.05, 8.0);
    INFO("tau " << tau << ": TRT 3/16 L2 " << et << ", magic MRT (s_e = s_eps = s_nu) L2 "
                << emt << ", magic MRT (LL s_e, s_eps) L2 " << em);
    CHECK(et < 1e-10);
    CHECK(emt < 1e-10);
    CHECK(em < 2e-5);
  }
}

TEST_CASE("Couette flow with a moving wall is exact to round-off", "[validation]") {
  // Reference: half-way bounce-back with the wall term -6 w_i rho0 c_i.u_w reproduces the
  // linear Couette profile u = U (y + 1/2)/N exactly (docs/references.md §4). BGK and TRT, tau 0.8.
  // Tolerance: 1e-11 relative to U after 10 N^2/nu steps from the exact profile. (MRT with the
  // LL rates s_e, s_eps != s_nu: 1.3e-6, an O(Ma^2) effect of the |j|^2 energy equilibrium.)
  for (Collision m : {Collision::Bgk, Collision::Trt}) {
    CollisionParams p;
    p.model = m;
    p.tau = 0.8;
    const int n = 16;
    const double U = 0.05, nu = (p.tau - 0.5) / 3;
    SideSpec s = je::lbm::test::periodic_x_walls_y();
    s.wall_tangential_velocity[3] = U;  // top lid moves along +x
    Run<double> r(2, n, p, s);
    init_equilibrium(r.lat, [&](int, int y, double& rho, double& ux, double& uy) {
      rho = 1;
      ux = U * (y + 0.5) / n;
      uy = 0;
    });
    r.step(int(10 * n * n / nu));
    double err = 0;
    for (int y = 0; y < n; ++y) {
      double ux, uy;
      je::lbm::test::velocity_d(r.lat, p, 1, y, ux, uy);
      err = std::max({err, std::abs(ux - U * (y + 0.5) / n), std::abs(uy)});
    }
    INFO("max error / U = " << err / U);
    CHECK(err / U < 1e-11);
  }
}

TEST_CASE("Inlet-driven Poiseuille: second order, inflow = outflow", "[validation]") {
  // Channel N high, 3N long: Poiseuille velocity inlet over the whole left side (peak U,
  // moving-wall bounce-back), convective outlet on the right, walls top/bottom, BGK tau 0.9.
  // References: analytic parabola u = U 4s(1-s) (fully developed, mid-channel column) and
  // mass conservation. Diffusive scaling U = 0.01 * 8/N, N = 8, 16, 32 (64 costs > 5 s).
  // Measured: L2 7.3e-3, 1.8e-3, 4.6e-4 (order 2.00; 1.4e-2, 3.7e-3, 9.3e-4 while the
  // diagonal links took the profile at the cell centre); +4000 steps for the outlet's pressure
  // anchor to settle. The profile compared is the mass flux rho u_x = rho0 U 4s(1-s): the
  // zero-gradient part of the outlet does not carry the Poiseuille pressure gradient, so the
  // level sits above rho0 by ~grad(rho)/k (measured at the outlet: 1.1 %, 0.21 %, 0.04 % for
  // N = 8, 16, 32); the flux is fixed by the inlet. Tolerances: order in [1.7, 2.4];
  // column fluxes at x = 1 and x = 3N-2 equal to 0.1 %, and equal to the inflow the links
  // impose to 0.1 %: each link carries the profile where it crosses the side (centre for the
  // normal link, faces for the diagonals), which is Simpson's rule of the parabola on a
  // segment from face to face, i.e. exactly rho0 (2/3) U N.
  CollisionParams p;
  p.tau = 0.9;
  const double nu = (p.tau - 0.5) / 3;
  std::vector<double> ns, errs;
  for (int n : {8, 16, 32}) {
    const int L = 3 * n;
    const double U = 0.01 * 8 / n;
    SideSpec s;
    s.left = SideKind::Wall;
    s.right = SideKind::Outlet;
    Run<double> r(L, n, p, s, {InletSpec{0, 0.0, double(n), Profile::Poiseuille}});
    r.u_inlet[0] = U;
    const auto exact = [&](int y) {
      const double sn = (y + 0.5) / n;
      return U * 4 * sn * (1 - sn);
    };
    init_equilibrium(r.lat, [&](int, int y, double& rho, double& ux, double& uy) {
      rho = 1;
      ux = exact(y);
      uy = 0;
    });
    r.step(int(4.0 * n * n / nu) + 4000);
    double num = 0, den = 0;
    const double inflow = 2.0 / 3.0 * U * n;
    const auto rho = r.rho();
    for (int y = 0; y < n; ++y) {
      double ux, uy;
      je::lbm::test::velocity_d(r.lat, p, L / 2, y, ux, uy);
      const double jx = ux * rho[std::size_t(y) * L + L / 2];
      num += (jx - exact(y)) * (jx - exact(y));
      den += exact(y) * exact(y);
    }
    ns.push_back(n);
    errs.push_back(std::sqrt(num / den));
    const double f_in = mass_flux_column(r.lat, p, 1), f_out = mass_flux_column(r.lat, p, L - 2);
    INFO("N " << n << ": L2 " << errs.back() << ", flux in " << f_in << " out " << f_out
              << " imposed " << inflow);
    CHECK(std::abs(f_out / f_in - 1) < 1e-3);
    CHECK(std::abs(f_in / inflow - 1) < 1e-3);
    CHECK(check(r.lat).finite);
  }
  const double slope = -je::lbm::test::loglog_slope(ns, errs);
  INFO("L2 errors " << errs[0] << " " << errs[1] << " " << errs[2] << ", order " << slope);
  CHECK(slope > 1.7);
  CHECK(slope < 2.4);
}

TEST_CASE("Outlets tolerate backflow: force-driven channel between two outlets",
          "[validation]") {
  // Walls top/bottom, outlets left and right, body force +x: fluid ENTERS through the left
  // outlet (backflow) and leaves through the right one. Reference: force-driven Poiseuille
  // u_max = F N^2/(8 nu) (He et al. 1997), mass conservation. N = 16, length 32, TRT 3/16.
  // Pass: finite; column fluxes at x = 0 and x = 31 equal to 0.1 %; mid-channel flux profile
  // rho u_x within 5 % (L2) of rho0 times the parabola.
  CollisionParams p;
  p.model = Collision::Trt;
  p.trt_lambda = 3.0 / 16;
  p.tau = 0.8;
  const int n = 16, L = 32;
  const double nu = (p.tau - 0.5) / 3, U = 0.02;
  p.force_x = 8 * nu * U / (n * n);
  SideSpec s;
  s.left = s.right = SideKind::Outlet;
  // Two opposed outlets: only the pressure anchoring fixes the pressure difference between
  // them, so it sets how fast the adverse gradient of the start-up decays; kappa 0.01 here
  // (the left outlet, where fluid enters, is anchored more strongly by the backflow term).
  s.outlet_pressure_relaxation = 0.01;
  Run<double> r(L, n, p, s);
  init_equilibrium(r.lat, 1.0, 0.0, 0.0);
  r.step(int(4.0 * n * n / nu) + 4000);
  REQUIRE(check(r.lat).finite);
  const double f0 = mass_flux_column(r.lat, p, 0), f1 = mass_flux_column(r.lat, p, L - 1);
  const auto rho = r.rho();
  double num = 0, den = 0;
  for (int y = 0; y < n; ++y) {
    double ux, uy;
    je::lbm::test::velocity_d(r.lat, p, L / 2, y, ux, uy);
    const double sn = (y + 0.5) / n, ex = U * 4 * sn * (1 - sn);
    const double jx = ux * rho[std::size_t(y) * L + L / 2];
    num += (jx - ex) * (jx - ex);
    den += ex * ex;
  }
  INFO("flux in " << f0 << " out " << f1 << ", L2 " << std::sqrt(num / den));
  CHECK(f0 > 0);
  CHECK(std::abs(f1 / f0 - 1) < 1e-3);
  CHECK(std::sqrt(num / den) < 0.05);  // measured 1.8 %: remaining start-up gradient
}

TEST_CASE("Outlet lets a pressure pulse leave with small reflection", "[validation]") {
  // A Gaussian density pulse (amplitude A = 1e-3, sigma = 6) at the centre of a 240 x 4 box,
  // periodic in y, convective outlets left and right. Linear acoustics: it splits into two
  // pulses of A/2 moving at c_s that leave after ~ (120 + 4 sigma)/c_s = 250 steps.
  // Reference: a fixed-pressure outlet reflects the pulse with coefficient -1 (residual A/2).
  // Bound: residual max |rho - 1| at t = 330 below 8 % of A/2 (reflected wave fronts still
  // inside the box at that time; measured 3.7 % with the default anchor kappa = 0.005, 0.4 %
  // with kappa = 0; plain zero-gradient copying 18 %), and at least 70 % of the excess mass
  // has left (measured: the anchor over-drains it, excess -17 %). The corner links crossing
  // the periodic sides must stay outlet links (closing them as walls gave 38 % and 98 %).
  CollisionParams p;
  p.model = Collision::Mrt;
  p.tau = 0.8;
  SideSpec s;
  s.left = s.right = SideKind::Outlet;
  s.bottom = s.top = SideKind::Periodic;
  const int L = 240;
  Run<double> r(L, 4, p, s);
  const double A = 1e-3, sig = 6;
  init_equilibrium(r.lat, [&](int x, int, double& rho, double& ux, double& uy) {
    const double d = x + 0.5 - L / 2.0;
    rho = 1 + A * std::exp(-d * d / (2 * sig * sig));
    ux = uy = 0;
  });
  const double excess0 = total_mass(r.lat) - 4.0 * L;
  r.step(330);
  const auto rho = r.rho();
  double resid = 0;
  for (float v : rho) resid = std::max(resid, std::abs(double(v) - 1));
  const double excess = total_mass(r.lat) - 4.0 * L;
  INFO("residual " << resid / (A / 2) << " of A/2; mass excess left " << excess / excess0);
  CHECK(resid < 0.08 * A / 2);
  CHECK(std::abs(excess / excess0) < 0.3);
}

TEST_CASE("Impinging jet from a nozzle in the top wall runs stably with entrainment",
          "[validation]") {
  // Nozzle [50, 70) in the closed top wall of a 120 x 80 box, bottom wall, outlets left and
  // right (the wall jets leave there and the outlets see backflow from entrainment higher up).
  // Reference: mass conservation. Poiseuille peak 0.05, ramped over 500 steps, MRT tau 0.56.
  // Pass: finite, max Mach < 0.2, and after 6000 steps the net outflow through the side
  // columns x = 1 and x = 118 balances the inflow to 2 %.
  CollisionParams p;
  p.model = Collision::Mrt;
  p.tau = 0.56;
  SideSpec s;
  s.left = s.right = SideKind::Outlet;
  Run<double> r(120, 80, p, s, {InletSpec{3, 50.0, 70.0, Profile::Poiseuille}});
  init_equilibrium(r.lat, 1.0, 0.0, 0.0);
  const double U = 0.05;
  for (int t = 0; t < 6000; ++t) {
    r.u_inlet[0] = U * std::min(1.0, t / 500.0);
    r.step();
  }
  const GuardReport g = check(r.lat);
  INFO(g.diagnosis());
  REQUIRE(g.finite);
  CHECK(g.max_mach < 0.2);
  double inflow = 0;
  for (int x = 50; x < 70; ++x) {
    const double sn = (x + 0.5 - 50) / 20;
    inflow += U * 4 * sn * (1 - sn);
  }
  const double out = mass_flux_column(r.lat, p, 118) - mass_flux_column(r.lat, p, 1);
  INFO("inflow " << inflow << " net outflow " << out);
  CHECK(std::abs(out / inflow - 1) < 0.02);
}

namespace {

// Largest 2x2 checkerboard amplitude |p00 - p10 - p01 + p11| / 4 of the lattice pressure
// (rho - 1)/3 over all 2x2 blocks of fluid cells.
double max_checkerboard(const std::vector<float>& rho, int nx, int ny) {
  double m = 0;
  for (int y = 0; y + 1 < ny; ++y)
    for (int x = 0; x + 1 < nx; ++x) {
      auto pr = [&](int i, int j) { return (double(rho[std::size_t(j) * nx + i]) - 1.0) / 3.0; };
      m = std::max(m, std::abs(pr(x, y) - pr(x + 1, y) - pr(x, y + 1) + pr(x + 1, y + 1)) / 4);
    }
  return m;
}

}  // namespace

TEST_CASE("Free jet from a nozzle: no pressure checkerboard at the nozzle, inflow = outflow",
          "[validation]") {
  // The free_jet_ci lattice in lattice units: 130 x 109 cells, Poiseuille nozzle in the closed
  // top wall over [59.78, 70.65) (5 mm at dx = 0.46 mm, not aligned with the cells), peak
  // U = 0.06 (0.6 m/s at 10 m/s lattice speed), tau 0.5326 (nu 5e-5 m^2/s), outlets left,
  // right and bottom, smooth start 1 - exp(-t/217). 2,000 steps: the nozzle region is steady
  // after ~1,000 (measured: the amplitude changes < 0.1 % of 1/2 rho U^2 from 1,000 to 4,350).
  // Criterion (issue: the checkerboard next to the nozzle): largest 2x2 checkerboard amplitude
  // of the pressure anywhere in the fluid <= 2 % of 1/2 rho0 U^2 for the jet settings (TRT
  // Lambda = 1/4; MRT with the magic s_q). Measured 1.01 % and 1.28 % (before the inlet links
  // took the profile where they cross the wall: 1.7 % and 2.8 %). With s_q = 1.9 or BGK the
  // odd moments relax at ~2 and the amplitude is 9 % / 6.5 % (boundary.hpp); not asserted.
  // Mass: net outflow through the three open sides equals the inflow (2/3) U W to 1 %
  // (measured +0.2 % at 2,000 steps, the jet still filling the box).
  const int nx = 130, ny = 109;
  const double a = 59.78, b = 70.65, U = 0.06;
  for (int variant = 0; variant < 2; ++variant) {
    CollisionParams p;
    p.tau = 0.5326;
    if (variant == 0) {
      p.model = Collision::Trt;
      p.trt_lambda = 0.25;
    } else {
      p.model = Collision::Mrt;
      p.magic_sq = true;
    }
    SideSpec s;
    s.left = s.right = s.bottom = SideKind::Outlet;
    s.top = SideKind::Wall;
    Run<double> r(nx, ny, p, s, {InletSpec{3, a, b, Profile::Poiseuille}});
    init_equilibrium(r.lat, 1.0, 0.0, 0.0);
    for (int t = 0; t < 2000; ++t) {
      r.u_inlet[0] = U * (1 - std::exp(-t / 217.0));
      r.step();
    }
    const double q = 0.5 * U * U;
    const double cb = max_checkerboard(r.rho(), nx, ny) / q;
    const double inflow = r.u_inlet[0] * 2.0 / 3.0 * (b - a);
    const double out = mass_flux_column(r.lat, p, nx - 1) - mass_flux_column(r.lat, p, 0) -
                       mass_flux_row(r.lat, p, 0);
    INFO((variant == 0 ? "TRT 1/4" : "MRT magic s_q") << ": checkerboard " << cb
                                                       << " of 1/2 rho U^2, outflow/inflow "
                                                       << out / inflow);
    REQUIRE(check(r.lat).finite);
    CHECK(cb <= 0.02);
    CHECK(std::abs(out / inflow - 1) < 0.01);
  }
}

TEST_CASE("TRT nozzle jet near tau = 1/2: stable at the preflight's grid Reynolds limit 10",
          "[validation]") {
  // Issue: free_jet_ci with TRT and nu = 2.3e-5 m^2/s (tau 0.515, grid Re u dx/nu = 12) blew
  // up at t = 0.09 s while BGK ran at grid Re 18. Measured cause: not the bulk (periodic
  // uniform flow, shear layers and a sech^2 jet at the same tau, Lambda and U stay finite) and
  // not the outlets (a channel with a velocity sink instead fails alike), but the velocity
  // inlet where it meets the wall when the odd moments relax slowly (Lambda = 1/4 at tau 0.515:
  // 1/w- = 17): the first-cell velocity creeps above the imposed one (0.057 -> 0.097 in
  // 1,000 steps) and diverges; every inlet closure tried (local-density, equilibrium and
  // non-equilibrium bounce-back) does the same. BGK and MRT with s_q = 1.9 run this lattice to
  // grid Re 20. So the preflight's TRT limit is 10 (was 60). Reference: this measurement; the
  // free_jet_ci lattice as in the checkerboard test, 8,700 steps = 0.4 s of the scene.
  // Pass: grid Re 10 (U = 0.05) finite with max Mach < 0.2 at the end; grid Re 12 (U = 0.06)
  // non-finite before the end (the limit is needed; if this starts to pass, the inlet got
  // better and the limit in sim/units/preflight.cpp can be raised).
  const int nx = 130, ny = 109;
  CollisionParams p;
  p.model = Collision::Trt;
  p.tau = 0.515;
  p.trt_lambda = 0.25;
  const double nu = (p.tau - 0.5) / 3;
  for (double re : {10.0, 12.0}) {
    const double U = re * nu;
    SideSpec s;
    s.left = s.right = s.bottom = SideKind::Outlet;
    Run<double> r(nx, ny, p, s, {InletSpec{3, 59.78, 70.65, Profile::Poiseuille}});
    init_equilibrium(r.lat, 1.0, 0.0, 0.0);
    GuardReport g;
    int t = 0;
    for (; t < 8700 && g.finite; ++t) {
      r.u_inlet[0] = U * (1 - std::exp(-t / 217.0));
      r.step();
      if (t % 500 == 499) g = check(r.lat);
    }
    g = check(r.lat);
    INFO("grid Re " << re << ": stopped at step " << t << ", " << g.diagnosis());
    if (re <= 10.0) {
      REQUIRE(g.finite);
      CHECK(g.max_mach < 0.2);
    } else {
      CHECK_FALSE(g.finite);
    }
  }
}

TEST_CASE("Fixed obstacle rows cut by both outlets: jet cross flow stays finite and balanced",
          "[validation]") {
  // The jet_fixed_bed situation in small: nozzle [50, 70) in the closed top wall of a 120 x 60
  // box, bottom wall, outlets left and right, and three staggered rows of fixed disks (r = 3,
  // staircase, half-way bounce-back) on the bottom that span the whole width, so disks and
  // pores are cut by both open sides. The wall jets run along the obstacle surface into the
  // outlets, entrainment enters above them, the pores at the sides are nearly stagnant.
  // MRT tau 0.53 (the scene's 0.533), peak 0.06 ramped over 500 steps, 8000 steps.
  // Reference: mass conservation and the ambient pressure rho0 = 1.
  // Regression: the former outlet (inner value extrapolated with a filtered normal gradient)
  // pumped mass in here: mean rho - 1 = 0.08 at 2000 steps, 3.3 at 5000, Mach > 0.3.
  // Measured now: max Ma 0.106, mean rho - 1 = 3.5e-4, mass drift over the last 2000 steps
  // 0.07 % of the inflow, time-averaged net column outflow = inflow to 0.07 %.
  // Pass: finite, max Mach < 0.2, |mean rho - 1| < 2e-3, mass change over the last 2000 steps
  // below 1 % of the mass injected meanwhile, averaged net outflow through x = 0 and x = 119
  // equal to the inflow to 1 %.
  CollisionParams p;
  p.model = Collision::Mrt;
  p.tau = 0.53;
  const int nx = 120, ny = 60, steps = 8000, window = 2000;
  SideSpec s;
  s.left = s.right = SideKind::Outlet;
  const std::vector<InletSpec> nozzle{InletSpec{3, 50.0, 70.0, Profile::Poiseuille}};
  Run<double> r(nx, ny, p, s, nozzle);
  const double R = 3, pitch = 2 * R + 1.5;
  mark_solid(r.lat, [&](double x, double y) {
    for (int row = 0; row < 3; ++row) {
      const double yc = R + 0.5 + row * (2 * R + 0.8), off = (row % 2) * pitch / 2;
      for (double xc = -off; xc < nx + pitch; xc += pitch)
        if ((x - xc) * (x - xc) + (y - yc) * (y - yc) < R * R) return true;
    }
    return false;
  });
  r.rebuild_solids();
  r.bc.build(nx, ny, s, nozzle, r.lat.flags());  // links see the obstacles
  init_equilibrium(r.lat, 1.0, 0.0, 0.0);
  long fluid_cells = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) fluid_cells += r.lat.flags()[r.lat.idx(x, y)] == kFluid;
  const double U = 0.06;
  double inflow = 0;
  for (int x = 50; x < 70; ++x) {
    const double sn = (x + 0.5 - 50) / 20;
    inflow += U * 4 * sn * (1 - sn);
  }
  double mass_before = 0, out_sum = 0;
  for (int t = 1; t <= steps; ++t) {
    r.u_inlet[0] = U * std::min(1.0, t / 500.0);
    r.step();
    if (t == steps - window) mass_before = total_mass(r.lat);
    if (t > steps - window)
      out_sum += mass_flux_column(r.lat, p, nx - 1) - mass_flux_column(r.lat, p, 0);
    if (t % 1000 == 0) {
      const GuardReport g = check(r.lat);
      INFO("step " << t << ": " << g.diagnosis());
      REQUIRE(g.ok);
    }
  }
  const GuardReport g = check(r.lat);
  const double mass = total_mass(r.lat);
  const double mean_rho = mass / double(fluid_cells) - 1;
  const double drift = (mass - mass_before) / (window * inflow);
  const double out = out_sum / window;
  INFO(g.diagnosis() << "; mean rho - 1 " << mean_rho << ", mass drift " << drift
                     << " of the inflow, net outflow / inflow - 1 " << out / inflow - 1);
  REQUIRE(g.finite);
  CHECK(g.max_mach < 0.2);
  CHECK(std::abs(mean_rho) < 2e-3);
  CHECK(std::abs(drift) < 1e-2);
  CHECK(std::abs(out / inflow - 1) < 1e-2);
}

TEST_CASE("Wall shear stress from non-equilibrium populations matches Poiseuille",
          "[validation]") {
  // Force balance: sigma_xy(y) = F (N/2 - y) in force-driven Poiseuille, wall shear F N/2.
  // The stress from f^neq is exact for this linear stress profile (TRT 3/16 so the flow itself
  // is exact): tolerance 1e-4 of F N/2 on sxy at every cell centre. sxx should vanish; it is
  // ~1 % of tau_w near the walls (measured 8e-6 vs 7.8e-4; O(Ma^2) lattice error): bound 2 %.
  CollisionParams p;
  p.model = Collision::Trt;
  p.trt_lambda = 3.0 / 16;
  p.tau = 0.7;
  const int n = 16;
  const double nu = (p.tau - 0.5) / 3;
  p.force_x = 8 * nu * 0.05 / (n * n);
  Run<double> r(2, n, p, je::lbm::test::periodic_x_walls_y());
  init_equilibrium(r.lat, 1.0, 0.0, 0.0);
  r.step(int(6.0 * n * n / nu));
  r.bc.apply(r.lat, r.u_inlet);  // ghost slots current for the pulled stress
  std::vector<float> sxx(2 * n), sxy(2 * n);
  deviatoric_stress(r.lat, r.p, sxx.data(), sxy.data());
  const double tw = p.force_x * n / 2;
  double err = 0, exx = 0;
  for (int y = 0; y < n; ++y) {
    err = std::max(err, std::abs(sxy[2 * y] - p.force_x * (n / 2.0 - (y + 0.5))));
    exx = std::max(exx, std::abs(double(sxx[2 * y])));
  }
  INFO("max sxy error / tau_w = " << err / tw << ", max |sxx| / tau_w = " << exx / tw);
  CHECK(err / tw < 1e-4);
  CHECK(exx / tw < 2e-2);
}

TEST_CASE("Boundary link counts, memory and input errors", "[unit]") {
  DomainBoundary<double> b;
  SideSpec s;  // closed box
  b.build(10, 6, s, {InletSpec{3, 2.0, 6.0, Profile::Uniform}});
  // Closed box: 3 crossing directions per edge cell, 5 per corner cell (each (cell, q) one
  // link): 3 (2 nx + 2 ny - 8) + 4 * 5 = 6 nx + 6 ny - 4.
  CHECK(b.wall_links() + b.inlet_links() == 6 * 10 + 6 * 6 - 4);
  // 4 cells under the segment [2, 6) with 3 inlet links each, plus the diagonal of each
  // neighbour cell that crosses the side exactly at a segment end (counted at half speed).
  CHECK(b.inlet_links() == 4 * 3 + 2);
  CHECK(b.bytes_allocated() > 0);
  SideSpec bad;
  bad.left = SideKind::Periodic;
  CHECK_THROWS_AS(b.build(10, 6, bad, {}), je::InputError);
  CHECK_THROWS_AS(b.build(10, 6, s, {InletSpec{3, 2.0, 16.0, Profile::Uniform}}),
                  je::InputError);
}
