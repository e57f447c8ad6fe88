// Collision kernels: model equivalences, viscosity, precision, determinism, conservation.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "lbm_test_util.hpp"
#include "sim/core/core.hpp"
#include "sim/lbm/guard.hpp"

using namespace je::lbm;
using je::lbm::test::Run;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Taylor-Green vortex (docs/references.md §4): u = -U cos kx sin ky, v = U sin kx cos ky,
// p = -(U^2/4)(cos 2kx + cos 2ky), rho = 1 + 3 p.
template <class T>
void init_taylor_green(Lattice<T>& lat, double U) {
  const double k = 2 * kPi / lat.nx();
  init_equilibrium(lat, [&](int x, int y, double& rho, double& ux, double& uy) {
    const double X = x + 0.5, Y = y + 0.5;
    ux = -U * std::cos(k * X) * std::sin(k * Y);
    uy = U * std::sin(k * X) * std::cos(k * Y);
    rho = 1.0 - 3.0 * (U * U / 4) * (std::cos(2 * k * X) + std::cos(2 * k * Y));
  });
}

template <class T>
double kinetic_energy(const Lattice<T>& lat, const CollisionParams& p) {
  double e = 0;
  for (int y = 0; y < lat.ny(); ++y)
    for (int x = 0; x < lat.nx(); ++x) {
      double ux, uy;
      je::lbm::test::velocity_d(lat, p, x, y, ux, uy);
      e += ux * ux + uy * uy;
    }
  return e;
}

// nu from E(t) = E0 exp(-4 nu k^2 t) between t0 and t1.
template <class T>
double taylor_green_viscosity(const CollisionParams& p, int n, double U) {
  Run<T> r(n, n, p, je::lbm::test::all_periodic());
  init_taylor_green(r.lat, U);
  const double k = 2 * kPi / n;
  const int t0 = 100, t1 = 600;
  r.step(t0);
  const double e0 = kinetic_energy(r.lat, p);
  r.step(t1 - t0);
  const double e1 = kinetic_energy(r.lat, p);
  return -std::log(e1 / e0) / (4 * k * k * (t1 - t0));
}

template <class T>
double max_abs_diff(const Lattice<T>& a, const Lattice<T>& b) {
  double d = 0;
  for (int q = 0; q < kQ; ++q)
    for (int y = 0; y < a.ny(); ++y)
      for (int x = 0; x < a.nx(); ++x)
        d = std::max(d, std::abs(double(a.src(q)[a.idx(x, y)]) - double(b.src(q)[b.idx(x, y)])));
  return d;
}

}  // namespace

TEST_CASE("MRT with every rate 1/tau equals BGK to round-off", "[validation]") {
  // Lallemand & Luo 2000: with S = (1/tau) I the MRT collision is BGK (M f^eq of the
  // second-order equilibrium equals the LL moment equilibria, docs/references.md §1). Guo forcing
  // likewise ((I - S/2) m_F = (1 - 1/(2 tau)) M F_i). Tolerance: 1e-13 absolute on f ~ 0.1
  // after 300 steps (round-off only; any wrong matrix entry gives > 1e-5).
  for (double fx : {0.0, 1e-5}) {
    CollisionParams bgk;
    bgk.model = Collision::Bgk;
    bgk.tau = 0.7;
    bgk.force_x = fx;
    bgk.force_y = -0.5 * fx;
    CollisionParams mrt = bgk;
    mrt.model = Collision::Mrt;
    mrt.s_e = mrt.s_eps = mrt.s_q = 1.0 / bgk.tau;
    Run<double> a(48, 48, bgk, je::lbm::test::all_periodic());
    Run<double> b(48, 48, mrt, je::lbm::test::all_periodic());
    init_taylor_green(a.lat, 0.05);
    init_taylor_green(b.lat, 0.05);
    a.step(300);
    b.step(300);
    CHECK(max_abs_diff(a.lat, b.lat) < 1e-13);
  }
  // TRT with Lambda = (tau - 1/2)^2 has w- = w+: BGK again (Ginzburg et al. 2008).
  CollisionParams bgk;
  bgk.tau = 0.7;
  CollisionParams trt = bgk;
  trt.model = Collision::Trt;
  trt.trt_lambda = (bgk.tau - 0.5) * (bgk.tau - 0.5);
  Run<double> a(32, 32, bgk, je::lbm::test::all_periodic());
  Run<double> b(32, 32, trt, je::lbm::test::all_periodic());
  init_taylor_green(a.lat, 0.05);
  init_taylor_green(b.lat, 0.05);
  a.step(300);
  b.step(300);
  CHECK(max_abs_diff(a.lat, b.lat) < 1e-13);
}

TEST_CASE("Taylor-Green 64^2: measured viscosity within 0.1 % for BGK, TRT, MRT", "[validation]") {
  // Reference: Taylor-Green decay E ~ exp(-4 nu k^2 t) (docs/references.md §4), nu = (tau - 1/2)/3.
  // Tolerance |nu_eff/nu - 1| < 1e-3 at N = 64, U = 0.01 (Ma 0.017).
  for (Collision m : {Collision::Bgk, Collision::Trt, Collision::Mrt}) {
    CollisionParams p;
    p.model = m;
    p.tau = 0.8;
    const double nu = (p.tau - 0.5) / 3;
    const double nu_eff = taylor_green_viscosity<double>(p, 64, 0.01);
    INFO("model " << int(m) << " nu_eff/nu - 1 = " << nu_eff / nu - 1);
    CHECK(std::abs(nu_eff / nu - 1) < 1e-3);
  }
}

TEST_CASE("Float kernels match double on Taylor-Green", "[validation]") {
  // Reference: the double run of the same case. Float keeps f to ~6e-8 relative; the velocity
  // is a difference of O(0.1) populations, so after 500 steps |u_f - u_d| / U ~ 1e-5.
  // Tolerance 5e-5 of U.
  for (Collision m : {Collision::Bgk, Collision::Trt, Collision::Mrt}) {
    CollisionParams p;
    p.model = m;
    p.tau = 0.8;
    const double U = 0.05;
    Run<double> d(64, 64, p, je::lbm::test::all_periodic());
    Run<float> f(64, 64, p, je::lbm::test::all_periodic());
    init_taylor_green(d.lat, U);
    init_taylor_green(f.lat, U);
    d.step(500);
    f.step(500);
    double err = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        double a, b, c, e;
        je::lbm::test::velocity_d(d.lat, p, x, y, a, b);
        je::lbm::test::velocity_d(f.lat, p, x, y, c, e);
        err = std::max({err, std::abs(a - c), std::abs(b - e)});
      }
    INFO("model " << int(m) << " max |u_float - u_double| / U = " << err / U);
    CHECK(err / U < 5e-5);
  }
}

TEST_CASE("1 and 2 OpenMP threads give identical bits", "[validation]") {
  // Determinism contract (architecture.md): rows are owned by one thread, no reductions in
  // the kernel, so the populations must match bit for bit. Forced MRT + solids + walls, on
  // 200 x 180 cells (above the kernel's 32k-cell threshold for going parallel).
  auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    CollisionParams p;
    p.model = Collision::Mrt;
    p.tau = 0.6;
    p.force_x = 1e-5;
    Run<double> r(200, 180, p, je::lbm::test::periodic_x_walls_y());
    mark_solid(r.lat, [](double x, double y) { return std::hypot(x - 20, y - 20) < 6; });
    r.rebuild_solids();
    init_taylor_green(r.lat, 0.02);
    r.step(60);
    std::vector<double> out;
    for (int q = 0; q < kQ; ++q)
      out.insert(out.end(), r.lat.src(q), r.lat.src(q) + r.lat.cells_with_halo());
    const double mass = total_mass(r.lat);
    out.push_back(mass);
    omp_set_num_threads(saved);
    return out;
  };
  const auto a = run(1), b = run(2);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

TEST_CASE("Mass is conserved to 1e-12 over 1e4 steps (periodic and closed box)", "[validation]") {
  // Reference: exact mass conservation of collision (sum f* = sum f) and of streaming with
  // periodic wrap / half-way bounce-back (every population that leaves comes back).
  // Tolerance 1e-12 relative (double round-off accumulation over 1e4 steps of 32^2 cells).
  {
    CollisionParams p;
    p.model = Collision::Trt;
    p.tau = 0.7;
    Run<double> r(32, 32, p, je::lbm::test::all_periodic());
    init_taylor_green(r.lat, 0.05);
    const double m0 = total_mass(r.lat);
    r.step(10000);
    CHECK(std::abs(total_mass(r.lat) / m0 - 1) < 1e-12);
  }
  {
    CollisionParams p;
    p.model = Collision::Mrt;
    p.tau = 0.6;
    Run<double> r(32, 32, p, SideSpec{});  // all walls
    mark_solid(r.lat, [](double x, double y) { return x > 10 && x < 16 && y > 12 && y < 20; });
    r.rebuild_solids();
    init_taylor_green(r.lat, 0.05);
    const double m0 = total_mass(r.lat);
    r.step(10000);
    CHECK(std::abs(total_mass(r.lat) / m0 - 1) < 1e-12);
    CHECK(check(r.lat).finite);
  }
}

TEST_CASE("Near tau = 1/2, MRT stays finite where BGK blows up", "[validation]") {
  // Double shear layer (Minion & Brown 1997 setup) at tau = 0.501 on 64^2, U = 0.1
  // (Re = U N / nu = 19200 on an under-resolved grid). BGK's unresolved modes grow (the
  // known BGK instability near tau = 1/2; measured: non-finite after ~500 steps); LL2000 MRT
  // damps the ghost moments with s_e, s_eps, s_q away from 2 and survives (measured max Ma
  // 0.24 after 4000 steps). At tau = 0.505 both survive this case. Pass: BGK non-finite within
  // 2000 steps, MRT finite with max Mach < 0.5 after 2000 steps.
  auto shear = [](Collision m) {
    CollisionParams p;
    p.model = m;
    p.tau = 0.501;
    const int n = 64;
    Run<double> r(n, n, p, je::lbm::test::all_periodic());
    init_equilibrium(r.lat, [&](int x, int y, double& rho, double& ux, double& uy) {
      const double X = (x + 0.5) / n, Y = (y + 0.5) / n;
      ux = 0.1 * (Y <= 0.5 ? std::tanh(80 * (Y - 0.25)) : std::tanh(80 * (0.75 - Y)));
      uy = 0.1 * 0.05 * std::sin(2 * kPi * (X + 0.25));
      rho = 1;
    });
    GuardReport g;
    for (int i = 0; i < 20; ++i) {
      r.step(100);
      g = check(r.lat);
      if (!g.finite) break;
    }
    return g;
  };
  const GuardReport bgk = shear(Collision::Bgk);
  const GuardReport mrt = shear(Collision::Mrt);
  INFO("BGK: " << bgk.diagnosis());
  INFO("MRT: " << mrt.diagnosis());
  CHECK_FALSE(bgk.finite);
  CHECK(mrt.finite);
  CHECK(mrt.max_mach < 0.5);
}

TEST_CASE("pick_stream_collide refuses tau <= 1/2 and rates outside (0,2)", "[unit]") {
  CollisionParams p;
  p.tau = 0.5;
  CHECK_THROWS_AS(pick_stream_collide<double>(p), je::InputError);
  p.tau = 0.6;
  p.model = Collision::Mrt;
  p.s_q = 2.1;
  CHECK_THROWS_AS(pick_stream_collide<float>(p), je::InputError);
  p.magic_sq = true;  // replaces s_q: 8(2 - 1/0.6)/(8 - 1/0.6) = 0.421
  CHECK_NOTHROW(pick_stream_collide<float>(p));
  CHECK(mrt_s_q(p) == Approx(8 * (2 - 1 / 0.6) / (8 - 1 / 0.6)));
}

namespace {

// Perturbed populations on every slot (halo and ghost slots included), deterministic.
template <class T>
void fill_perturbed(Lattice<T>& lat) {
  for (int y = -1; y <= lat.ny(); ++y)
    for (int x = -1; x <= lat.nx(); ++x)
      for (int q = 0; q < kQ; ++q) {
        const double s = std::sin(0.37 * x + 0.71 * q) * std::cos(0.23 * y + 1.3 * q);
        lat.src(q)[lat.idx(x, y)] = T(kW[q] * (1 + 0.02 * s));
        lat.dst(q)[lat.idx(x, y)] = T(-1);
      }
}

// Plain scalar BGK + Guo forcing of one cell in double (the textbook form, Guo, Zheng & Shi
// 2002, PRE 65:046308): f*_i = f_i - (f_i - f^eq_i)/tau + (1 - 1/(2 tau)) w_i [3(c_i - u) +
// 9 (c_i.u) c_i].F, u = (sum f c + F/2)/rho.
void bgk_reference(const double* f, const CollisionParams& p, double* out) {
  double rho = 0, jx = 0, jy = 0;
  for (int q = 0; q < kQ; ++q) {
    rho += f[q];
    jx += kCx[q] * f[q];
    jy += kCy[q] * f[q];
  }
  const double ux = (jx + 0.5 * p.force_x) / rho, uy = (jy + 0.5 * p.force_y) / rho;
  for (int q = 0; q < kQ; ++q) {
    const double cu = kCx[q] * ux + kCy[q] * uy;
    const double feq = kW[q] * rho * (1 + 3 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy));
    const double src = (1 - 0.5 / p.tau) * kW[q] *
                       (3 * ((kCx[q] - ux) * p.force_x + (kCy[q] - uy) * p.force_y) +
                        9 * cu * (kCx[q] * p.force_x + kCy[q] * p.force_y));
    out[q] = f[q] - (f[q] - feq) / p.tau + src;
  }
}

// The solid fix-up pass against the same kernel without solids, for one variant.
template <class T>
void check_solid_fixup(Collision m, bool forced) {
  const int nx = 203, ny = 171;  // odd width: vector body plus epilogue; > 32k cells: threaded
  CollisionParams p;
  p.model = m;
  p.tau = 0.62;
  if (forced) {
    p.force_x = 1e-5;
    p.force_y = -3e-6;
  }
  auto fn = pick_stream_collide<T>(p);
  Lattice<T> with(nx, ny), without(nx, ny);
  fill_perturbed(with);
  fill_perturbed(without);
  auto solid = [](int x, int y) {
    return std::hypot(x - 50.0, y - 40.0) < 17 || (y >= 100 && (x / 7 + y / 5) % 3 == 0) ||
           (y == 150);  // a disk, a patchy band of rows, one fully solid row
  };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (solid(x, y)) with.flags()[with.idx(x, y)] = kSolid;
  Lattice<T> streamed(nx, ny);  // the streaming-store variant, same flags
  fill_perturbed(streamed);
  for (std::size_t c = 0; c < with.cells_with_halo(); ++c) streamed.flags()[c] = with.flags()[c];
  fn(with, p);
  fn(without, p);
  long bad_nt = 0;
  if (auto nt = pick_stream_collide_streaming<T>(p)) {
    nt(streamed, p);
    for (int q = 0; q < kQ; ++q)
      bad_nt += std::memcmp(streamed.dst(q), with.dst(q), with.cells_with_halo() * sizeof(T)) != 0;
  }
  CHECK(bad_nt == 0);
  long bad_fluid = 0, bad_solid = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::size_t c = with.idx(x, y);
      for (int q = 0; q < kQ; ++q) {
        const T got = with.dst(q)[c];
        if (solid(x, y)) {
          // Stream only: the pulled value src_q(x - c_q), bit for bit.
          const T pulled = with.src(q)[with.idx(x - kCx[q], y - kCy[q])];
          bad_solid += std::memcmp(&got, &pulled, sizeof(T)) != 0;
        } else {
          const T ref = without.dst(q)[c];
          bad_fluid += std::memcmp(&got, &ref, sizeof(T)) != 0;
        }
      }
    }
  INFO("model " << int(m) << " forced " << forced << " sizeof(T) " << sizeof(T));
  CHECK(bad_solid == 0);
  CHECK(bad_fluid == 0);
}

}  // namespace

TEST_CASE("Solid cells are streamed only, fluid cells get the same bits as without solids",
          "[unit]") {
  // The bulk loop computes every cell as fluid and a fix-up pass stores the pulled values into
  // solid cells (rows with solids only). Pass: every solid slot equals its pulled source value
  // and every fluid slot equals the all-fluid run's value, bit for bit, for all 12 variants; the
  // streaming-store variant writes the same bits everywhere.
  for (Collision m : {Collision::Bgk, Collision::Trt, Collision::Mrt})
    for (bool forced : {false, true}) {
      check_solid_fixup<double>(m, forced);
      check_solid_fixup<float>(m, forced);
    }
}

TEST_CASE("Fused BGK kernel matches a plain scalar BGK + Guo step", "[validation]") {
  // Reference: the textbook per-cell BGK with Guo forcing in double (bgk_reference above), on
  // perturbed populations (|f/w - 1| <= 2 %). The kernel reorders the sums (pair halves, shared
  // terms), so only round-off may differ. Tolerance: 1e-14 absolute in double (f ~ 0.1-0.4,
  // a few ulps), 2e-7 in float (a few float ulps of 0.44).
  for (bool forced : {false, true}) {
    CollisionParams p;
    p.tau = 0.62;
    if (forced) {
      p.force_x = 1e-5;
      p.force_y = -3e-6;
    }
    auto run = [&](auto tag, double tol) {
      using T = decltype(tag);
      Lattice<T> lat(67, 45);
      fill_perturbed(lat);
      for (int x = 0; x < 67; x += 9) lat.flags()[lat.idx(x, 20)] = kSolid;
      pick_stream_collide<T>(p)(lat, p);
      double err = 0;
      for (int y = 0; y < lat.ny(); ++y)
        for (int x = 0; x < lat.nx(); ++x) {
          if (lat.flags()[lat.idx(x, y)] != kFluid) continue;
          double f[kQ], out[kQ];
          for (int q = 0; q < kQ; ++q) f[q] = lat.src(q)[lat.idx(x - kCx[q], y - kCy[q])];
          bgk_reference(f, p, out);
          for (int q = 0; q < kQ; ++q)
            err = std::max(err, std::abs(double(lat.dst(q)[lat.idx(x, y)]) - out[q]));
        }
      INFO("forced " << forced << " sizeof(T) " << sizeof(T) << " max |f* - ref| = " << err);
      CHECK(err < tol);
    };
    run(double{}, 1e-14);
    run(float{}, 2e-7);
  }
}
