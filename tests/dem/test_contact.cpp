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

// ---- The two readings of Table 1's k_s (docs/contact_law.md) --------------------------------
namespace {
// A disk (R = 1.5 mm, Table 1 density) hitting the bottom wall with velocity (vx, -vn), no
// spin, no gravity; returns the state after it has left the wall. dt = t_c/steps_per_contact.
struct Impact {
  double vx = 0, vy = 0, omega = 0;
};
Impact oblique_impact(const ContactParams& p, double vx0, double vn, double steps_per_contact) {
  Disks d;
  d.add(0.5, kR + 1e-6, kR, kRho);
  d.vx[0] = vx0;
  d.vy[0] = -vn;
  DemConfig cfg;
  cfg.grain = cfg.wall = p;
  cfg.walls = Walls::box(1, 1, false, false, true, false);
  DemSolver s(d, cfg);
  const double dt = kPi / std::sqrt(p.kn / d.mass(0)) / steps_per_contact;
  bool touched = false;
  for (int it = 0; it < 1000000; ++it) {
    s.step(dt);
    const bool c = s.stats().contacts > 0;
    if (touched && !c) break;
    touched = touched || c;
  }
  REQUIRE(touched);
  return {d.vx[0], d.vy[0], d.omega[0]};
}
ContactParams reading(TangentialLaw law, double e, double mu) {
  ContactParams p;
  p.tangential = law;
  p.damping_ratio = damping_ratio_for_restitution(e);
  p.mu = mu;
  p.has_rolling = false;
  return p;
}
}  // namespace

TEST_CASE("oblique impact, gross sliding: the Coulomb impulse under both readings", "[validation]") {
  // Disk on a wall, contact-point velocity v_cp = vx + omega R, tangential impulse J along -t:
  // dvx = -J/m, domega = -2J/(m R) (I = m R^2/2), so dv_cp = -3J/m. If the contact slides all
  // through (v_cp0 > 3 mu (1 + e) vn) J = mu x normal impulse = mu (1 + e) m vn, whatever the
  // reading of ks: vx' = vx0 - mu (1 + e) vn, omega' = -2 mu (1 + e) vn / R. Here vn = 0.1 m/s,
  // vx0 = 0.3 m/s > 3 x 0.3 x 1.5 x 0.1 = 0.135 m/s. Tolerance 1 % of the change (the normal
  // restitution itself is within 1 %, see the drop test).
  ThreadGuard tg(1);
  const double vn = 0.1, vx0 = 0.3, e = 0.5, mu = 0.3;
  for (TangentialLaw law : {TangentialLaw::ViscousRegularised, TangentialLaw::Spring}) {
    CAPTURE(static_cast<int>(law));
    const Impact out = oblique_impact(reading(law, e, mu), vx0, vn, 50);
    const double dvx = mu * (1 + e) * vn;
    CHECK(std::abs((vx0 - out.vx) / dvx - 1) < 0.01);
    CHECK(std::abs(out.omega / (-2 * dvx / kR) - 1) < 0.01);
    CHECK(out.vy / vn == Approx(e).epsilon(0.01));
  }
}

TEST_CASE("oblique impact, sticking: the viscous reading ends rolling, the spring rebounds",
          "[validation]") {
  // vn = 0.1 m/s, vx0 = 0.02 m/s < 3 mu (1 + e) vn: friction can stop the contact point.
  // Viscous reading: the regularised force (capped at m_t |v_cp|/dt) brings v_cp to ~0 and
  // stores nothing, so the disk leaves rolling: tangential restitution e_t = v_cp'/v_cp0 = 0 and,
  // by angular momentum about the contact point (m vx R + I omega conserved), vx' = (2/3) vx0.
  // Tolerance: |e_t| < 0.02 (v_cp decays within the last steps as F_n -> 0), vx' within 1 %.
  ThreadGuard tg(1);
  const double vn = 0.1, vx0 = 0.02;
  {
    const Impact out = oblique_impact(reading(TangentialLaw::ViscousRegularised, 0.5, 0.3), vx0, vn, 50);
    CHECK(std::abs((out.vx + out.omega * kR) / vx0) < 0.02);
    CHECK(out.vx / vx0 == Approx(2.0 / 3.0).epsilon(0.01));
  }
  // Spring reading, no slip (mu = 50 so the Coulomb limit is never reached: F_t/F_n ~
  // ks vx0/(kn vn) = 0.2 at the start of the contact): the contact point is a damped
  // oscillator of mass m_t = m/3 and stiffness ks, w_t = sqrt(3 ks/m), damping ratio zeta, for the
  // force pulse t_f = contact_time_factor(zeta) pi/w0 of the normal contact. From x(0) = 0,
  // x'(0) = v0:  v_cp(t_f) = v0 exp(-zeta w_t t_f) (cos(w_d t_f) - zeta w_t/w_d sin(w_d t_f)),
  // w_d = w_t sqrt(1 - zeta^2); then vx' = vx0 + (v_cp' - v0)/3. For ks = kn, zeta = 0:
  // e_t = cos(sqrt(3) pi) = +0.666 (a partial reversal of the spring's swing, not rolling).
  // vn = 0.01 m/s keeps delta/R ~ 2.5e-3 (the lever arm R - delta/2 enters m_t; at 0.1 m/s it
  // lowers e_t by 0.02); dt = t_c/800 (the error is O(dt): 0.008 at t_c/200). Tolerance 0.005.
  const double vn_s = 0.01, vx_s = 0.002;
  for (double e : {1.0, 0.5}) {
    CAPTURE(e);
    ContactParams p = reading(TangentialLaw::Spring, e, 50);
    const Impact out = oblique_impact(p, vx_s, vn_s, 800);
    Disks one;
    one.add(0, 0, kR, kRho);
    const double m = one.mass(0), z = p.damping_ratio;
    const double w0 = std::sqrt(p.kn / m), wt = std::sqrt(3 * p.ks / m), wd = wt * std::sqrt(1 - z * z);
    const double tf = contact_time_factor(z) * kPi / w0;
    const double et = std::exp(-z * wt * tf) * (std::cos(wd * tf) - z * wt / wd * std::sin(wd * tf));
    if (e == 1.0) CHECK(et == Approx(std::cos(std::sqrt(3.0) * kPi)).epsilon(1e-12));
    CHECK(std::abs((out.vx + out.omega * kR) / vx_s - et) < 0.005);
    CHECK(std::abs(out.vx / vx_s - (1 + (et - 1) / 3)) < 0.005);
  }
}

TEST_CASE("block on an incline: the viscous reading creeps at g sin dt, the spring reading sticks",
          "[validation]") {
  // Rotation locked (m_t = m). tan(theta) = 0.2 < mu = 0.3, dt = 1e-5 s.
  // Viscous reading (ks = 1.1e5 N s/m per m): no static friction; the one-step cap makes the
  // steady creep v = F_t dt/m_t = g sin(theta) dt = 1.92e-5 m/s, i.e. a displacement growing as
  // v t without bound (0.1 D = 0.3 mm in 16 s). Tolerance 1e-6 on v, 1e-3 on the displacement.
  // Spring reading (ks = 1.1e5 N/m per m): the spring takes the load F_t = m g sin(theta) at the
  // static deflection xi = m g sin(theta)/ks = 2.8e-7 m and the block stops: a damped oscillator
  // w_t = sqrt(ks/m) = 2.6e3 rad/s, zeta = 0.5, so after 0.5 s |v| < 1e-12 m/s and the
  // displacement equals the deflection (tolerance 1e-3 relative).
  ThreadGuard tg(1);
  const double dt = 1e-5, t_end = 0.5;
  const int n = static_cast<int>(t_end / dt);
  for (TangentialLaw law : {TangentialLaw::ViscousRegularised, TangentialLaw::Spring}) {
    CAPTURE(static_cast<int>(law));
    Incline inc(0.2, 0.3, 0, true);
    inc.cfg.grain.tangential = inc.cfg.wall.tangential = law;
    const double x0 = inc.d.x[0];
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < n; ++i) s.step(dt);
    const double m = inc.d.mass(0), gs = inc.g * std::sin(inc.th);
    const double moved = inc.d.x[0] - x0;
    if (law == TangentialLaw::ViscousRegularised) {
      CHECK(inc.d.vx[0] == Approx(gs * dt).epsilon(1e-6));
      CHECK(moved == Approx(gs * dt * t_end).epsilon(1e-3));
    } else {
      CHECK(std::abs(inc.d.vx[0]) < 1e-12);
      CHECK(moved == Approx(m * gs / 1.1e5).epsilon(1e-3));
    }
  }
  {  // above mu both readings slide at the Coulomb rate a = g (sin - mu cos) (tolerance 1e-3)
    Incline inc(0.5, 0.3, 0, true);
    inc.cfg.grain.tangential = inc.cfg.wall.tangential = TangentialLaw::Spring;
    DemSolver s(inc.d, inc.cfg);
    for (int i = 0; i < 2000; ++i) s.step(dt);
    const double v1 = inc.d.vx[0];
    for (int i = 0; i < 5000; ++i) s.step(dt);
    const double a = (inc.d.vx[0] - v1) / (5000 * dt);
    CHECK(a == Approx(inc.g * (std::sin(inc.th) - 0.3 * std::cos(inc.th))).epsilon(1e-3));
  }
}

TEST_CASE("the spring reading picks its law, keeps history and refuses ks > kn", "[unit]") {
  ContactParams p;
  p.tangential = TangentialLaw::Spring;
  CHECK(std::holds_alternative<ContactLaw<ShearSpringCoulomb, RollingViscousCoulomb>>(pick_contact_law(p)));
  p.kt = 1e4;  // unused by the spring reading
  p.has_rolling = false;
  CHECK(std::holds_alternative<ContactLaw<ShearSpringCoulomb, NoRolling>>(pick_contact_law(p)));
  CHECK(ContactLaw<ShearSpringCoulomb, NoRolling>::kHasHistory);
  CHECK_FALSE(ContactLaw<ShearViscousCoulomb, NoRolling>::kHasHistory);
  p.ks = 1.1 * p.kn;
  CHECK_THROWS_AS(validate(p), InputError);
  p.tangential = TangentialLaw::ViscousRegularised;  // ks is then a viscosity: any value >= 0
  CHECK_NOTHROW(validate(p));
}


TEST_CASE("viscous caps on a grain with six held contacts: f = 1 jitters, f = 0.25 comes to rest",
          "[validation]") {
  // A Table-1 disk held in a ring of six fixed disks (hex directions, each pressed in by
  // 0.01 R), no gravity, spun at w0 = 1 rad/s. The six tangential forces cancel in the net force,
  // so only the rotation moves. Against a held neighbour m_t = m/3 (1/m_t = 1/m + R^2/I), and
  // each contact's viscous force is capped at f m_t |v_t|/dt (contact_law.hpp), so while the cap
  // is active (ks = 1.1e5 >> f m_t/dt ~ 500 N s/m) the symplectic step gives
  //   w(n+1) = w(n) (1 - 6 f m_t R^2/I) = w(n) (1 - 4 f):
  // f = 1 multiplies w by -3 each step until Coulomb (6 mu F_n R) bounds it: a jitter that never
  // decays; f = 0.25 brings it to rest in one step. Rolling friction alone (I_r = I against a
  // held disk): w(n+1) = w(n) (1 - 6 f), -5 at f = 1, -0.5 at f = 0.25 (decays as 0.5^n).
  // Checked after 20,000 steps (0.2 s): f = 1 still spins at > 1e-3 rad/s and alternates sign;
  // f = 0.25 below 1e-12 rad/s.
  ThreadGuard tg(1);
  const double dt = 1e-5;
  for (bool rolling : {false, true})
    for (double f : {1.0, 0.25}) {
      CAPTURE(rolling, f);
      Disks d;
      d.add(0.5, 0.5, kR, kRho);
      const double r_out = 0.9 * kR, dist = kR + r_out - 0.01 * kR;
      for (int k = 0; k < 6; ++k) {
        const double a = k * kPi / 3;
        const std::size_t j = d.add(0.5 + dist * std::cos(a), 0.5 + dist * std::sin(a), r_out, kRho);
        d.inv_mass[j] = 0;
        d.inv_inertia[j] = 0;
      }
      d.omega[0] = 1.0;
      DemConfig cfg;
      cfg.grain.damping_ratio = 0.5;
      cfg.grain.has_shear = !rolling;
      cfg.grain.has_rolling = rolling;
      cfg.grain.viscous_cap = f;
      cfg.wall = cfg.grain;
      DemSolver s(d, cfg);
      double prev = 0;
      int flips = 0;
      for (int i = 0; i < 20000; ++i) {
        s.step(dt);
        if (i >= 19000 && d.omega[0] * prev < 0) ++flips;
        prev = d.omega[0];
      }
      CHECK(std::abs(d.vx[0]) < 1e-12);  // the ring holds the centre in place
      if (f == 1.0) {
        CHECK(std::abs(d.omega[0]) > 1e-3);
        CHECK(flips > 500);
      } else {
        CHECK(std::abs(d.omega[0]) < 1e-12);
      }
    }
}
