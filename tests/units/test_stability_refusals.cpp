// Issue 12, the last hard cases: what preflight can tell from physics before anything runs.
//  * MRT rates outside (0, 2) (fluid.s_e = 2): refused by preflight with the solver's own check,
//    so `check` and `run` give the same message (they both call preflight).
//  * coupled grains lighter than the fluid beyond the measured added-mass limit: refused naming
//    grains.density and the density to use.
//  * a dry grain fired at a wall: refused where the contact cannot stop it before the DEM
//    guard's overlap, with the speed and the kn to use.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sim/core/core.hpp"
#include "sim/dem/contact_params.hpp"
#include "sim/dem/time_step.hpp"
#include "sim/scene/parse.hpp"
#include "sim/units/preflight.hpp"

using namespace je;

namespace {

std::string scene_path(const std::string& root) { return std::string(JE_SOURCE_DIR) + "/assets/scenes/" + root; }

// the message preflight refuses with, located as `check` and `run` print it ("" if accepted)
std::string refusal(const scene::SceneSpec& s) {
  try {
    units::preflight(s);
  } catch (const InputError& e) {
    const InputError l = scene::located(s, e);
    return l.where + ": " + l.key + ": " + l.what();
  }
  return "";
}

// a dry grain (effect grains only) 0.6 mm above the bottom wall of a closed 18 x 28 mm box,
// fired straight down at v m/s: R = 1.5 mm, rho_s = 2230, kn = 1.1e5, e = 0.5
std::string dry_grain_scene(double v) {
  return "[scene]\nname = \"dry_fast\"\neffects = [\"grains\"]\nduration = 0.01\n"
         "[domain]\nsize = [0.0184, 0.0276]\ndx = 4.6e-4\n"
         "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
         "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
         "[[grain]]\ncenter = [0.0092, 0.0021]\nradius = 1.5e-3\nvelocity = [0.0, " + std::to_string(-v) + "]\n";
}

}  // namespace

TEST_CASE("fluid.s_e = 2 is refused by preflight (check) with the solver's own message", "[unit]") {
  const auto bad = scene::load_scene(scene_path("erosion_onset.toml"), {"fluid.s_e=2.0"});
  const std::string m = refusal(bad);
  INFO(m);
  CHECK(m.find("fluid.s_e") != std::string::npos);
  CHECK(m.find("relaxation rate must lie in (0, 2), got 2.000000") != std::string::npos);
  CHECK(m.find("--set fluid.s_e=2.0") == 0);  // located at the option that set it
  // the same rates the solver runs: the collision parameters come from one function
  const auto ok = scene::load_scene(scene_path("erosion_onset.toml"), {"fluid.s_e=1.99"});
  CHECK(refusal(ok).empty());
  const auto cp = units::collision_params(ok, units::preflight(ok));
  CHECK(cp.s_e == 1.99);
  CHECK(cp.model == lbm::Collision::Mrt);
  CHECK(cp.tau == Approx(units::preflight(ok).tau));
}

TEST_CASE("a grain lighter than the added-mass limit is refused naming grains.density", "[unit]") {
  // erosion_onset's smallest grain has R_h = 0.8 x 1.2 mm = 2.09 cells: the limit is
  // 0.45 / 2.09 = 0.216 of 847 kg/m^3 = 183 kg/m^3. Measured on this scene: 150 kg/m^3 unstable
  // at 0.03 s, 200 kg/m^3 runs (docs/stability.md).
  const auto light = scene::load_scene(scene_path("erosion_onset.toml"), {"grains.density=150"});
  const std::string m = refusal(light);
  INFO(m);
  CHECK(m.find("grains.density") != std::string::npos);
  CHECK(m.find("added-mass") != std::string::npos);
  CHECK(m.find("at least 183 kg/m^3") != std::string::npos);
  const auto ok = scene::load_scene(scene_path("erosion_onset.toml"), {"grains.density=200"});
  CHECK(refusal(ok).empty());
  bool warned = false;
  for (auto& w : units::preflight(ok).warnings) warned = warned || w.find("lighter than the fluid") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("peak_impact_overlap is the first maximum of the damped oscillator", "[unit]") {
  // Reference: delta'' + 2 zeta w0 delta' + w0^2 delta = 0, delta(0) = 0, delta'(0) = v,
  // integrated here with RK4 at w0 dt = 1e-4; tolerance 1e-6 relative.
  dem::ContactParams p;
  p.kn = 1.1e5;
  const double m = 0.0158, v = 2.0, w0 = std::sqrt(p.kn / m);
  for (double z : {0.0, 0.2, 1.0, 2.5}) {
    p.damping_ratio = z;
    double x = 0, u = v, peak = 0;
    const double h = 1e-4 / w0;
    auto acc = [&](double xx, double uu) { return -2 * z * w0 * uu - w0 * w0 * xx; };
    while (u > 0) {
      const double k1x = u, k1u = acc(x, u);
      const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
      const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
      const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
      peak = std::max(peak, x);
    }
    INFO("zeta " << z);
    CHECK(dem::peak_impact_overlap(p, m, v) == Approx(peak).epsilon(1e-6));
  }
  p.damping_ratio = 0;
  CHECK(dem::peak_impact_overlap(p, m, v) == Approx(v * std::sqrt(m / p.kn)));
}

TEST_CASE("a dry grain fired at a wall: 3 m/s refused with the speed and kn to use, 2.33 m/s accepted", "[unit]") {
  // Kelvin-Voigt peak overlap (solver's zeta for e = 0.5): 0.535 R at 3 m/s, above 1/1.2 of the
  // DEM guard's 0.5 R; measured: 3 m/s reaches the guard at t = 0.6 ms, 2.33 m/s peaks at
  // 0.408 R (predicted 0.417 R). The run of the accepted case: tests/simulation.
  const std::string m = refusal(scene::parse_scene_text(dry_grain_scene(3.0), "dry3.toml"));
  INFO(m);
  CHECK(m.find("grain[0].velocity") != std::string::npos);
  CHECK(m.find("dry3.toml:") == 0);  // file and line of the grain's velocity
  CHECK(m.find("hitting a wall at 3 m/s") != std::string::npos);
  CHECK(m.find("at most 2.33 m/s") != std::string::npos);
  CHECK(m.find("grains.kn to at least") != std::string::npos);
  CHECK(refusal(scene::parse_scene_text(dry_grain_scene(2.33), "dry2.toml")).empty());
}

TEST_CASE("two dry grains fired at each other are refused at their relative speed", "[unit]") {
  // m_eff = m/2 for equal grains: at 1.9 m/s each (3.8 relative) the peak is 0.535 x 3.8 / 3 / sqrt(2)
  // = 0.48 R > 0.417 R; at 1.5 m/s each 0.38 R (against the walls 1.5 m/s gives 0.27 R)
  auto two = [](double v) {
    return "[scene]\nname = \"pair\"\neffects = [\"grains\"]\nduration = 0.01\n"
           "[domain]\nsize = [0.03, 0.02]\ndx = 4.6e-4\n"
           "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
           "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
           "[[grain]]\ncenter = [0.012, 0.01]\nradius = 1.5e-3\nvelocity = [" + std::to_string(v) + ", 0.0]\n"
           "[[grain]]\ncenter = [0.018, 0.01]\nradius = 1.5e-3\nvelocity = [" + std::to_string(-v) + ", 0.0]\n";
  };
  const std::string m = refusal(scene::parse_scene_text(two(1.9), "pair.toml"));
  INFO(m);
  CHECK(m.find("hitting [[grain]] 1 at 3.8 m/s") != std::string::npos);
  CHECK(refusal(scene::parse_scene_text(two(1.5), "pair.toml")).empty());
}

TEST_CASE("a coupled grain faster than coupling.max_cell_fraction / 1.4 is refused with the lattice speed to use",
          "[unit]") {
  // max_cell_fraction = 0.1 cells per LBM step: 0.5 m/s at lattice_speed 10 m/s is 0.05 cells,
  // accepted; 1 m/s is 0.1 > 0.0714, refused (the Mach limit 0.25 would allow 1.44 m/s)
  auto sc = [](double v) {
    return "[scene]\nname = \"cp\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.01\n"
           "[domain]\nsize = [0.02, 0.02]\ndx = 4.6e-4\n"
           "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 10.0\n"
           "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
           "[grains]\ndensity = 2230.0\nkn = 1.1e5\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\n"
           "[coupling]\nmax_cell_fraction = 0.1\n"
           "[[grain]]\ncenter = [0.01, 0.01]\nradius = 1.5e-3\nvelocity = [" + std::to_string(v) + ", 0.0]\n";
  };
  const std::string m = refusal(scene::parse_scene_text(sc(1.0), "cp.toml"));
  INFO(m);
  CHECK(m.find("grain[0].velocity") != std::string::npos);
  CHECK(m.find("fluid.lattice_speed to at least 14.1 m/s") != std::string::npos);
  CHECK(refusal(scene::parse_scene_text(sc(0.5), "cp.toml")).empty());
}

TEST_CASE("a dry grain dropped onto the floor: the speed gravity adds is in the impact check", "[unit]") {
  // R = 1 mm, rho_s 2650, kn = 1e3, released at rest 17.5 mm above the floor: it lands at
  // sqrt(2 g h) = 0.586 m/s, peak overlap 1.2 R (measured: the DEM guard during settling at
  // 0.52 R); with kn = 1e5 (0.12 R) accepted
  auto drop = [](const char* kn) {
    return std::string("[scene]\nname = \"drop\"\neffects = [\"grains\", \"gravity\"]\nduration = 0.01\n"
                       "[domain]\nsize = [0.02, 0.02]\ndx = 2e-4\n"
                       "[[grain]]\ncenter = [0.01, 0.0185]\nradius = 1e-3\n"
                       "[grains]\nsettle_time = 0.1\nkn = ") + kn + "\n";
  };
  const std::string m = refusal(scene::parse_scene_text(drop("1e3"), "drop.toml"));
  INFO(m);
  CHECK(m.find("hitting a wall at 0.586 m/s (with what gravity adds on its way)") != std::string::npos);
  CHECK(m.find("grains.kn to at least 8.24e+03") != std::string::npos);
  CHECK(refusal(scene::parse_scene_text(drop("1e5"), "drop.toml")).empty());
}

TEST_CASE("a coupled grain fired at a wall is held to the free-flight impact bound", "[unit]") {
  // measured (docs/stability.md): 8 m/s with kn 1.1e4 in water-like fluid reached the DEM guard
  // although the fluid braked it; the fluid's braking has no known bound, so the check is free
  // flight. 3 m/s at kn 1.1e4: 1.8 R, refused; at kn 1.1e5: 0.535 R, refused; 1 m/s at kn 1.1e5: accepted
  auto sc = [](const char* v, const char* kn) {
    return std::string("[scene]\nname = \"cw\"\neffects = [\"fluid\", \"grains\", \"coupling\"]\nduration = 0.01\n"
                       "[domain]\nsize = [0.0184, 0.0276]\ndx = 4.6e-4\n"
                       "[fluid]\ndensity = 847.0\nviscosity = 5e-5\ncollision = \"mrt\"\nlattice_speed = 30.0\n"
                       "[boundary]\nleft = \"wall\"\nright = \"wall\"\nbottom = \"wall\"\ntop = \"wall\"\n"
                       "[grains]\ndensity = 2230.0\nks = 1.1e5\nrestitution = 0.5\nfriction = 0.3\nkn = ") +
           kn + "\n[[grain]]\ncenter = [0.0092, 0.0021]\nradius = 1.5e-3\nvelocity = [0.0, -" + v + "]\n";
  };
  const std::string m = refusal(scene::parse_scene_text(sc("3.0", "1.1e4"), "cw.toml"));
  INFO(m);
  CHECK(m.find("hitting a wall at 3 m/s in free flight") != std::string::npos);
  CHECK(!refusal(scene::parse_scene_text(sc("3.0", "1.1e5"), "cw.toml")).empty());
  CHECK(refusal(scene::parse_scene_text(sc("1.0", "1.1e5"), "cw.toml")).empty());
}
