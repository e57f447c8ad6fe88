// Contact-law validation: restitution, contact duration, conservation, friction regimes.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "sim/dem/contact_params.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/time_step.hpp"

using namespace je;
using namespace je::dem;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.5e-3, kRho = 2230;  // Table 1 mean grain

ContactParams frictionless(double zeta) {
  ContactParams p;
  p.damping_ratio = zeta;
  p.has_shear = false;
  p.has_rolling = false;
  return p;
}

struct ThreadGuard {
  int saved = omp_get_max_threads();
  explicit ThreadGuard(int n) { omp_set_num_threads(n); }
  ~ThreadGuard() { omp_set_num_threads(saved); }
};
}  // namespace

TEST_CASE("clamped Kelvin-Voigt relations are consistent", "[unit]") {
  // zeta = 0: elastic; e(zeta) inverts; textbook form at e = 0.1/0.5/0.9 (docs/references.md §6:
  // zeta = 0.591/0.2155/0.0335, to the printed digits).
  CHECK(restitution_for_damping_ratio(0.0) == Approx(1.0).epsilon(1e-15));
  CHECK(contact_time_factor(0.0) == Approx(1.0).epsilon(1e-15));
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.9, 0.99})
    CHECK(restitution_for_damping_ratio(damping_ratio_for_restitution(e)) == Approx(e).epsilon(1e-12));
  CHECK(kelvin_voigt_damping_ratio(0.1) == Approx(0.591).margin(5e-4));
  CHECK(kelvin_voigt_damping_ratio(0.5) == Approx(0.2155).margin(5e-5));
  CHECK(kelvin_voigt_damping_ratio(0.9) == Approx(0.0335).margin(5e-5));
  // Continuity across critical damping (zeta = 1: e = exp(-2)).
  CHECK(restitution_for_damping_ratio(1.0) == Approx(std::exp(-2.0)).epsilon(1e-12));
  CHECK(restitution_for_damping_ratio(1.0 - 1e-7) == Approx(std::exp(-2.0)).epsilon(1e-5));
  CHECK(restitution_for_damping_ratio(1.0 + 1e-7) == Approx(std::exp(-2.0)).epsilon(1e-5));
  CHECK_THROWS_AS(damping_ratio_for_restitution(1.5), InputError);
}

TEST_CASE("time-step helpers reproduce the Table 1 numbers", "[unit]") {
  // Table 1: D_min = 2.4 mm (D_mean 3 mm, polydispersity 1.5), rho_s 2230, kn 1.1e5.
  ContactParams p = frictionless(0.0);
  const double ms = smallest_pair_mass(1.2e-3, kRho);
  CHECK(ms == Approx(0.5 * kRho * kPi * 1.44e-6).epsilon(1e-14));
  CHECK(contact_duration(p, ms) == Approx(kPi / std::sqrt(1.1e5 / ms)).epsilon(1e-14));
  CHECK(recommended_dt(p, ms) == Approx(1.345e-5).epsilon(2e-3));
  CHECK(stability_bound(p, ms) == Approx(2.0 / std::sqrt(1.1e5 / ms)).epsilon(1e-14));
  CHECK(subcycles(2.3e-5, recommended_dt(p, ms), 2) == 2);  // Feng et al. 2007, paper cap 2
  CHECK(subcycles(2.3e-5, 1e-6, 2) == 2);
  CHECK(subcycles(2.3e-5, 1e-4, 4) == 1);
  CHECK(subcycles(2.3e-5, 1e-6, 100) == 24);
  CHECK_THROWS_AS(subcycles(0, 1, 2), InputError);
}

TEST_CASE("disk dropped on a wall: restitution and contact duration", "[validation]") {
  // Reference: clamped Kelvin-Voigt closed form (contact_params.hpp; Schwager & Poeschel
  // 2007): e = exp(-beta t_f), pulse t_f = contact_time_factor(zeta) pi/omega0.
  // Tolerances: e within 1 % of the set value, t_f within 2 %. No gravity (pure contact).
  // dt = recommended_dt (t_c/50), m* = m (wall). Contact start/end interpolated linearly
  // between steps (delta = 0 at start, F_n = 0 at the end).
  ThreadGuard tg(1);
  for (double e_set : {0.1, 0.5, 0.9, 1.0}) {
    CAPTURE(e_set);
    ContactParams p = frictionless(damping_ratio_for_restitution(e_set));
    Disks d;
    d.add(0.01, kR + 2e-5, kR, kRho);
    const double m = d.mass(0);
    const double v0 = 0.1;
    d.vy[0] = -v0;
    DemConfig cfg;
    cfg.grain = cfg.wall = p;
    cfg.walls = Walls::box(0.02, 0.02, false, false, true, false);
    DemSolver s(d, cfg);
    const double dt = recommended_dt(p, m);
    const double w0 = std::sqrt(p.kn / m);
    const double eta = 2 * p.damping_ratio * std::sqrt(m * p.kn);
    double t = 0, t_start = -1, t_end = -1;
    double prev_delta = kR - d.y[0], prev_g = 0;
    for (int it = 0; it < 100000 && t_end < 0; ++it) {
      s.step(dt);
      t += dt;
      const double delta = kR - d.y[0];
      const double g = p.kn * delta - eta * d.vy[0];  // force the next step will see
      if (t_start < 0 && delta > 0) t_start = t - dt * delta / (delta - prev_delta);
      if (t_start >= 0 && prev_g > 0 && g <= 0) t_end = t - dt * g / (g - prev_g);
      prev_delta = delta;
      prev_g = g;
    }
    for (int it = 0; it < 200; ++it) s.step(dt);  // leave the wall
    REQUIRE(t_end > 0);
    const double e_meas = d.vy[0] / v0;
    const double tf = contact_time_factor(p.damping_ratio) * kPi / w0;
    CHECK(std::abs(e_meas / e_set - 1) < 0.01);
    CHECK(std::abs((t_end - t_start) / tf - 1) < 0.02);
  }
}

TEST_CASE("two-disk collisions conserve momentum to round-off", "[validation]") {
  // Reference: Newton's third law. Linear momentum for head-on and oblique frictional
  // (shear + rolling) impacts; angular momentum about the origin, including spin, for the
  // oblique case (lever arms sum to the centre distance, contact_law.hpp). Tolerance 1e-13
  // relative to the momentum scale.
  ThreadGuard tg(2);
  for (double offset : {0.0, 0.9e-3}) {
    CAPTURE(offset);
    Disks d;
    d.add(0.0, 0.0, 1.2e-3, kRho);
    d.add(4e-3, offset, 1.8e-3, kRho);
    d.vx[0] = 0.3;
    d.vy[0] = 0.05;
    d.omega[0] = 40;
    d.vx[1] = -0.2;
    d.omega[1] = -15;
    DemConfig cfg;
    cfg.grain.damping_ratio = 0.3;
    cfg.grain.mu = 0.3;
    cfg.grain.mu_roll = 0.1;
    DemSolver s(d, cfg);
    auto P = [&] {
      double px = 0, py = 0, L = 0;
      for (std::size_t i = 0; i < 2; ++i) {
        const double m = d.mass(i), I = 1.0 / d.inv_inertia[i];
        px += m * d.vx[i];
        py += m * d.vy[i];
        L += m * (d.x[i] * d.vy[i] - d.y[i] * d.vx[i]) + I * d.omega[i];
      }
      return std::array<double, 3>{px, py, L};
    };
    const auto p0 = P();
    const double pscale = d.mass(1) * 0.3;
    const double lscale = pscale * 4e-3;  // |m x v| of the larger disk
    const double dt = 2e-6;
    int contact_steps = 0;
    for (int it = 0; it < 20000 && !(contact_steps > 0 && s.stats().contacts == 0); ++it) {
      s.step(dt);
      contact_steps += s.stats().contacts > 0;
    }
    REQUIRE(contact_steps > 100);  // they did collide, and separated
    const auto p1 = P();
    CHECK(std::abs(p1[0] - p0[0]) < 1e-13 * pscale);
    CHECK(std::abs(p1[1] - p0[1]) < 1e-13 * pscale);
    if (offset > 0) CHECK(std::abs(p1[2] - p0[2]) < 1e-13 * lscale);
  }
}

TEST_CASE("elastic frictionless bouncing conserves energy over 1e4 collisions", "[validation]") {
  // Reference: energy conservation (eta_n = 0, no friction). Symplectic Euler has no secular
  // drift; energy compared in free flight. Tolerance |dE|/E < 1e-4 over >= 1e4 wall impacts.
  // A disk bounces between two side walls 0.2 R apart from contact; dt = t_c/50.
  ThreadGuard tg(1);
  ContactParams p = frictionless(0.0);
  Disks d;
  d.add(kR + 0.1 * kR, 0.01, kR, kRho);
  d.vx[0] = 0.5;
  DemConfig cfg;
  cfg.grain = cfg.wall = p;
  cfg.walls = Walls::box(2 * kR + 0.2 * kR, 0.02, true, true, false, false);
  DemSolver s(d, cfg);
  const double dt = recommended_dt(p, d.mass(0));
  const double e0 = kinetic_energy(d);
  int collisions = 0;
  bool in_contact = false;
  while (collisions < 10000) {
    s.step(dt);
    const bool c = s.stats().contacts > 0;
    collisions += (c && !in_contact);
    in_contact = c;
  }
  while (s.stats().contacts > 0) s.step(dt);
  CHECK(std::abs(kinetic_energy(d) / e0 - 1) < 1e-4);
  CHECK(std::abs(d.vy[0]) == 0.0);
}

namespace {
// One disk resting on the bottom wall, gravity rotated by theta (the incline).
struct Incline {
  Disks d;
  DemConfig cfg;
  double g = 9.81, th;
  Incline(double tan_theta, double mu, double mu_roll, bool lock_rotation) : th(std::atan(tan_theta)) {
    d.add(0.5, kR, kR, kRho);
    const double m = d.mass(0);
    d.y[0] = kR - m * g * std::cos(th) / 1.1e5;  // static overlap
    if (lock_rotation) d.inv_inertia[0] = 0;
    cfg.grain.damping_ratio = 0.5;
    cfg.grain.mu = mu;
    cfg.grain.mu_roll = mu_roll;
    cfg.grain.has_rolling = mu_roll > 0;
    cfg.wall = cfg.grain;
    cfg.walls = Walls::box(1, 1, false, false, true, false);
    cfg.gravity = {g * std::sin(th), -g * std::cos(th)};
  }
};
}  // namespace

TEST_CASE("block on an incline: micro-slip creep below tan = mu, Coulomb sliding above",
          "[validation]") {
  // Rotation locked (I = inf) so the disk is a block. Model predictions (contact_law.hpp):
  //  tan(theta) < mu: no true static friction; steady creep at v = F_t dt/m_t with F_t =
  //    m g sin(theta), m_t = m, i.e. v = g sin(theta) dt (one-step cap active since ks > m/dt).
  //    Tolerance 1e-6 relative.
  //  tan(theta) > mu: a = g (sin - mu cos) (Coulomb limit). Tolerance 1e-3 relative.
  ThreadGuard tg(1);
  const double dt = 1e-5;
  {
    Incline inc(0.2, 0.3, 0, true);
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 5000; ++i) s.step(dt);
    const double v_pred = inc.g * std::sin(inc.th) * dt;
    CHECK(inc.d.vx[0] == Approx(v_pred).epsilon(1e-6));
    CHECK(std::abs(inc.d.vx[0]) < 1e-3 * std::sqrt(inc.g * 2 * kR));  // "stuck": < 1e-3 sqrt(gD)
  }
  {
    Incline inc(0.5, 0.3, 0, true);
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 2000; ++i) s.step(dt);
    const double v1 = inc.d.vx[0];
    for (int i = 0; i < 5000; ++i) s.step(dt);
    const double a = (inc.d.vx[0] - v1) / (5000 * dt);
    CHECK(a == Approx(inc.g * (std::sin(inc.th) - 0.3 * std::cos(inc.th))).epsilon(1e-3));
  }
}

TEST_CASE("free disk on an incline rolls at 2/3 g sin, slides above tan = 3 mu", "[validation]") {
  // Rigid-body mechanics of a disk (I = m R^2/2) without rolling friction:
  //  tan(theta) < 3 mu: rolls without sliding (up to micro-slip), a = (2/3) g sin(theta);
  //  tan(theta) > 3 mu: slides, a = g (sin - mu cos), spin-up dw/dt = -2 mu g cos / R.
  // Tolerance 0.5 % on the accelerations (micro-slip and the lever arm R - delta/2 are ~1e-4).
  ThreadGuard tg(1);
  const double dt = 1e-5;
  auto accel = [&](Incline& inc, double& alpha) {
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 2000; ++i) s.step(dt);
    const double v1 = inc.d.vx[0], w1 = inc.d.omega[0];
    for (int i = 0; i < 5000; ++i) s.step(dt);
    alpha = (inc.d.omega[0] - w1) / (5000 * dt);
    return (inc.d.vx[0] - v1) / (5000 * dt);
  };
  double alpha;
  {
    Incline inc(0.5, 0.3, 0, false);
    const double a = accel(inc, alpha);
    CHECK(a == Approx(2.0 / 3.0 * inc.g * std::sin(inc.th)).epsilon(5e-3));
    CHECK(alpha == Approx(-a / kR).epsilon(5e-3));
  }
  {
    Incline inc(1.2, 0.3, 0, false);
    const double a = accel(inc, alpha);
    CHECK(a == Approx(inc.g * (std::sin(inc.th) - 0.3 * std::cos(inc.th))).epsilon(5e-3));
    CHECK(alpha == Approx(-2 * 0.3 * inc.g * std::cos(inc.th) / kR).epsilon(5e-3));
  }
}

TEST_CASE("rolling disk with rolling friction decelerates at (2/3) mu_roll g", "[validation]") {
  // Model: M_r = -mu_roll R_eff F_n sign(w) (Coulomb branch; R_eff = R on a wall), rolling
  // without sliding: m a = F_t, I dw/dt = R F_t + M_r, a = -R dw/dt, I = m R^2/2
  //   => a = -(2/3) mu_roll g on flat ground. Tolerance 0.5 %.
  ThreadGuard tg(1);
  const double dt = 1e-5, v0 = 0.05;
  Incline inc(0.0, 0.3, 0.1, false);
  inc.d.vx[0] = v0;
  inc.d.omega[0] = -v0 / kR;
  DemSolver s(inc.d, inc.cfg);
  for (int i = 0; i < 500; ++i) s.step(dt);
  const double v1 = inc.d.vx[0];
  for (int i = 0; i < 3000; ++i) s.step(dt);
  const double a = (inc.d.vx[0] - v1) / (3000 * dt);
  CHECK(a == Approx(-2.0 / 3.0 * 0.1 * inc.g).epsilon(5e-3));
  // Rolling without sliding: contact-point velocity stays micro (<< v).
  CHECK(std::abs(inc.d.vx[0] + inc.d.omega[0] * kR) < 1e-3 * std::abs(inc.d.vx[0]));
}

TEST_CASE("tangential spring gives true static friction on an incline", "[validation]") {
  // ShearSpringViscousCoulomb (kt = kn/3, Cundall & Strack 1979): below tan(theta) = mu the
  // block sticks: the creep decays as exp(-t/tau), tau = c/kt = m/(dt kt) = 0.043 s (the
  // capped viscous term c = m/dt over-damps the spring), so after 0.5 s |v| < 1e-9 m/s (vs the
  // viscous law's steady creep g sin dt = 1.9e-5 m/s) and the spring holds F_t = m g sin(theta)
  // (tolerance 1e-4). Above mu it slides at a = g (sin - mu cos) (tolerance 1e-3).
  ThreadGuard tg(1);
  const double dt = 1e-5;
  {
    Incline inc(0.2, 0.3, 0, true);
    inc.cfg.grain.kt = inc.cfg.wall.kt = 1.1e5 / 3;
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 50000; ++i) s.step(dt);
    CHECK(std::abs(inc.d.vx[0]) < 1e-9);
    CHECK(s.contact_fx()[0] == Approx(-inc.d.mass(0) * inc.g * std::sin(inc.th)).epsilon(1e-4));
  }
  {
    Incline inc(0.5, 0.3, 0, true);
    inc.cfg.grain.kt = inc.cfg.wall.kt = 1.1e5 / 3;
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 2000; ++i) s.step(dt);
    const double v1 = inc.d.vx[0];
    for (int i = 0; i < 5000; ++i) s.step(dt);
    const double a = (inc.d.vx[0] - v1) / (5000 * dt);
    CHECK(a == Approx(inc.g * (std::sin(inc.th) - 0.3 * std::cos(inc.th))).epsilon(1e-3));
  }
}

TEST_CASE("absent contact parts allocate and run nothing", "[unit]") {
  // architecture.md §3.2/§3.6: no contact history without the spring law; the law picked
  // follows the parameters (a zero mu or mu_roll drops the part).
  ContactParams p;
  CHECK(std::holds_alternative<ContactLaw<ShearViscousCoulomb, RollingViscousCoulomb>>(pick_contact_law(p)));
  p.has_rolling = false;
  CHECK(std::holds_alternative<ContactLaw<ShearViscousCoulomb, NoRolling>>(pick_contact_law(p)));
  p.mu = 0;
  CHECK(std::holds_alternative<ContactLaw<NoShear, NoRolling>>(pick_contact_law(p)));
  p.mu = 0.3;
  p.kt = 1e4;
  CHECK(std::holds_alternative<ContactLaw<ShearSpringViscousCoulomb, NoRolling>>(pick_contact_law(p)));
  Disks d;
  for (int i = 0; i < 50; ++i) d.add(2.9e-3 * i, 0.0, 1.5e-3, kRho);  // a touching row
  DemConfig a, b;
  a.grain.kt = 0;
  b.grain.kt = 1e4;
  DemSolver sa(d, a), sb(d, b);
  sa.update_neighbours();
  sb.update_neighbours();
  REQUIRE(sa.candidate_pairs().size() == 49);
  CHECK(sb.bytes_allocated() >= sa.bytes_allocated() + 49 * sizeof(double));
}
