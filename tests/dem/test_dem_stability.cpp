// Fast subset of the DEM stability map (docs/stability.md, scripts/stability_map.sh --dem): at
// the edges of the ranges the scene parser accepts (stiffness, friction 0 - 1, restitution
// 1e-4 - 1, rolling friction 0 - 10, density down to 100 kg/m^3, dt_safety 5 - 50, dense
// hexagonal packing, a grain fired at a wall), a pile in a closed box at the DEM step the product
// uses (t_c / dt_safety for the lightest pair, time_step.hpp) stays finite, below the DEM guard's
// overlap limit, and gains no energy.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sim/dem/contact_params.hpp"
#include "sim/dem/dem_solver.hpp"
#include "sim/dem/time_step.hpp"

using namespace je;
using namespace je::dem;

namespace {

struct Case {
  std::string name;
  double kn = 1.1e5, restitution = 0.5, mu = 0.3, mu_roll = 0.1, density = 2230, dt_safety = 50;
  double kt = 0;
  bool hex = false;          // dense hexagonal packing, touching, instead of a loose column
  double launch = 0;         // m/s: the top grain fired downwards at this speed
};

struct Outcome {
  double e0 = 0, e1 = 0, max_overlap = 0, max_speed_end = 0;
};

// Mechanical energy KE + m g y (J/m); the contact springs' energy is left out (it is >= 0 and
// vanishes at rest), so a dissipative pile must end below its start.
double energy(const Disks& d, double g) {
  double e = kinetic_energy(d);
  for (std::size_t i = 0; i < d.size(); ++i) e += d.mass(i) * g * d.y[i];
  return e;
}

Outcome run(const Case& c, double seconds) {
  const double r = 1.2e-3, w = 0.02, g = 9.81;
  Disks d;
  if (c.hex) {  // 6 rows of touching disks, alternate rows offset by r (close packing)
    for (int row = 0; row < 6; ++row)
      for (int k = 0; k < 7 - (row % 2); ++k)
        d.add(r * (1.0001 + 2 * k + (row % 2)), r * (1.0001 + std::sqrt(3.0) * row), r, c.density);
  } else {  // a loose column: 3 x 7 disks, 0.2 R apart, slightly staggered
    for (int row = 0; row < 7; ++row)
      for (int k = 0; k < 3; ++k)
        d.add(w / 2 + (k - 1) * 2.2 * r + 0.1 * r * (row % 2), r * (1.2 + 2.2 * row), r, c.density);
  }
  if (c.launch > 0) d.vy.back() = -c.launch;
  ContactParams p;
  p.kn = c.kn;
  p.kt = c.kt;
  p.damping_ratio = damping_ratio_for_restitution(c.restitution);
  p.mu = c.mu;
  p.has_shear = c.mu > 0;
  p.mu_roll = c.mu_roll;
  p.k_roll = 0.1 * c.kn;
  p.has_rolling = c.mu_roll > 0;
  DemConfig cfg;
  cfg.grain = cfg.wall = p;
  cfg.walls = Walls::box(w, 0.05, true, true, true, true);
  cfg.gravity = {0, -g};
  DemSolver s(d, cfg);
  // the product's DEM step (sim/units/preflight.cpp): the quoted contact time (textbook zeta of
  // e) per dt_safety, capped at half the explicit bound for the zeta the law runs
  const double m_star = smallest_pair_mass(r, c.density), le = std::log(c.restitution);
  ContactParams textbook = p;
  textbook.damping_ratio = -le / std::sqrt(9.869604401089358 + le * le);
  const double dt = product_dt(contact_duration(textbook, m_star), p, m_star, c.dt_safety);
  Outcome o;
  o.e0 = energy(d, g);
  const long n = long(std::ceil(seconds / dt));
  for (long k = 0; k < n; ++k) {
    s.step(dt);
    o.max_overlap = std::max(o.max_overlap, s.stats().max_overlap_ratio);
  }
  o.e1 = energy(d, g);
  o.max_speed_end = max_speed(d);
  return o;
}

}  // namespace

TEST_CASE("DEM stability map, fast subset: piles at the edges of the accepted ranges settle", "[validation]") {
  // Reference: a closed box under gravity with dissipative contacts has no energy source, so
  // E = KE + PE can only fall; for restitution 1 (no normal damping) with friction it still
  // cannot rise (friction only dissipates) beyond the symplectic integrator's O(omega0 dt)
  // oscillation of the spring energy (left out of E). Pass: no InstabilityError (the overlap
  // guard at 0.5 R, the non-finite energy guard), largest overlap below that 0.5 R (kn 1.1e4
  // under the 7-row column reaches 0.29 R: soft, not unstable), E(end) <= E(0)
  // + 1 % of the column's potential energy scale, and the pile at rest (slower than 0.05 m/s)
  // except for the elastic, frictionless and dt_safety-5 cases, where only finiteness and no
  // energy growth are asked.
  std::vector<Case> cases;
  auto add = [&](std::string name, auto set) {
    Case c;
    c.name = std::move(name);
    set(c);
    cases.push_back(c);
  };
  add("reference (kn 1.1e5, e 0.5, mu 0.3)", [](Case&) {});
  add("kn 1.1e4 (soft)", [](Case& c) { c.kn = 1.1e4; });
  add("kn 1.1e7 (stiff)", [](Case& c) { c.kn = 1.1e7; });
  add("kt = kn", [](Case& c) { c.kt = c.kn; });
  add("friction 0", [](Case& c) { c.mu = 0; });
  add("friction 1 (maximum)", [](Case& c) { c.mu = 1; });
  add("restitution 1e-4 (minimum, zeta 50)", [](Case& c) { c.restitution = 1e-4; });
  add("restitution 1 (elastic)", [](Case& c) { c.restitution = 1; });
  add("rolling friction 0", [](Case& c) { c.mu_roll = 0; });
  add("rolling friction 10 (maximum)", [](Case& c) { c.mu_roll = 10; });
  add("density 100", [](Case& c) { c.density = 100; });
  add("dt_safety 5 (minimum)", [](Case& c) { c.dt_safety = 5; });
  add("dense hexagonal packing", [](Case& c) { c.hex = true; });
  add("grain fired at 1.5 m/s into the pile", [](Case& c) { c.launch = 1.5; });
  for (const Case& c : cases) {
    Outcome o;
    INFO(c.name);
    REQUIRE_NOTHROW(o = run(c, 0.4));
    INFO("E " << o.e0 << " -> " << o.e1 << " J/m, largest overlap " << o.max_overlap << " R, speed at end "
              << o.max_speed_end << " m/s");
    const double pe_scale = 21 * 2230 * 3.14159 * 1.2e-3 * 1.2e-3 * 9.81 * 0.01 * c.density / 2230;
    CHECK(std::isfinite(o.e1));
    CHECK(o.max_overlap < 0.5);  // the DEM guard's limit (dem_solver.hpp)
    CHECK(o.e1 <= o.e0 + 0.01 * pe_scale);
    const bool may_move = c.restitution == 1 || c.mu == 0 || c.dt_safety < 10 || c.launch > 0;
    if (!may_move) CHECK(o.max_speed_end < 0.05);
  }
}
