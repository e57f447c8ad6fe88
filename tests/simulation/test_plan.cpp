// Step plans and allocation: what a scene does not declare allocates nothing and is not run.
#include <catch2/catch.hpp>

#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;
using names = std::vector<std::string>;

static scene::SceneSpec load(const char* f, std::vector<std::string> ov = {}) {
  return scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/" + f, ov);
}

TEST_CASE("every shipped scene has the plan its effects call for", "[unit]") {
  CHECK(sim::planned_stages(load("free_jet.toml")) == names{"lbm.boundary", "lbm.stream_collide", "probe.guard"});
  CHECK(sim::planned_stages(load("free_jet_ci.toml")) == names{"lbm.boundary", "lbm.stream_collide", "probe.guard"});
  for (auto f : {"jet_fixed_bed.toml", "jet_fixed_bed_ci.toml"})
    CHECK(sim::planned_stages(load(f)) ==
          names{"lbm.boundary", "coupling.fixed_links", "lbm.stream_collide", "probe.guard"});
  for (auto f : {"grain_pile.toml", "bed_small.toml", "bed_paper.toml"})
    CHECK(sim::planned_stages(load(f)) ==
          names{"dem.neighbours", "dem.contacts", "dem.integrate", "probe.onset", "probe.guard"});
  for (auto f : {"erosion_onset.toml", "erosion_onset_paper.toml", "critical_velocity.toml", "critical_velocity_paper.toml"})
    CHECK(sim::planned_stages(load(f)) ==
          names{"lbm.boundary", "coupling.grain_links", "lbm.stream_collide", "dem.body_force", "dem.neighbours",
                "dem.contacts", "dem.integrate", "coupling.solid_map", "probe.onset", "probe.guard"});
}

TEST_CASE("a fluid-only scene allocates no grain state", "[unit]") {
  sim::Simulation s(load("free_jet_ci.toml"));
  auto b = s.bytes_by_module();
  CHECK(b["dem"] == 0);
  CHECK(b["coupling"] == 0);
  CHECK(b["lattice"] > 0);
  CHECK(s.plan().names() == names{"lbm.boundary", "lbm.stream_collide", "probe.guard"});
  // memory per node (double): 2 x 9 x 8 B + flags + staggering slack <= 200 B
  CHECK(double(b["lattice"]) / double(s.cells()) <= 200.0);
}

TEST_CASE("a grains-only scene allocates no lattice", "[unit]") {
  sim::Simulation s(load("grain_pile.toml"));
  auto b = s.bytes_by_module();
  CHECK(b["lattice"] == 0);
  CHECK(b["boundary"] == 0);
  CHECK(b["coupling"] == 0);
  CHECK(b["dem"] > 0);
  CHECK(s.cells() == 0);
  for (int i = 0; i < 100; ++i) s.step();
  CHECK(s.grain_count() == 6);
}

TEST_CASE("summary stages run: a short fluid run conserves mass in a closed box", "[validation]") {
  // closed box, no inlet: total mass is conserved to round-off (exact LBM invariant)
  sim::Simulation s(load("free_jet_ci.toml", {"boundary.left=wall", "boundary.right=wall", "boundary.bottom=wall",
                                               "inlet.velocity=0.0", "fluid.initial_velocity=0.05"}));
  double m0 = s.total_fluid_mass();
  for (int i = 0; i < 500; ++i) s.step();
  CHECK(std::abs(s.total_fluid_mass() - m0) / m0 < 1e-12);
}

TEST_CASE("outlet sides hold the grains unless grains.contain_at_outlets = false", "[unit]") {
  // A grain thrown at 1 m/s towards an outlet side (the fluid's open boundary). Reference: the
  // test rig's mould holds the soil (default), so the grain bounces off the side and stays in
  // the domain; with contain_at_outlets = false nothing stops it and it leaves (x < 0).
  auto min_x = [](bool contain) {
    std::vector<std::string> ov = {"boundary.left=outlet", "scene.duration=0.05"};
    if (!contain) ov.push_back("grains.contain_at_outlets=false");
    auto spec = load("grain_pile.toml", ov);
    spec.grains.list.resize(1);
    spec.grains.list[0].center = {0.004, 0.025};
    spec.grains.list[0].velocity = {-1.0, 0.0};
    sim::Simulation s(spec);
    double xmin = 1;
    while (!s.finished()) {
      s.step();
      const FrameView v = s.view();
      for (const auto& d : v.disks) xmin = std::min(xmin, double(d.x) - double(d.r));
    }
    return xmin;
  };
  // Kelvin-Voigt overlap at impact <= v sqrt(m/kn) = 0.38 mm (R = 1.5 mm): bound R/2
  CHECK(min_x(true) > -0.75e-3);
  CHECK(min_x(false) < -0.01);  // gone through the open side
}

TEST_CASE("a coupled grain carried out through an open side is handled and reported", "[integration]") {
  // contain_at_outlets = false: a 2 mm grain thrown at 0.5 m/s into the left outlet of a coupled
  // run (fluid at rest, MRT). Expected: no crash, no instability stop; the grain leaves the
  // lattice (its links and solid cells go with it) and results count it in grains.left_domain.
  const char* text = R"(
[scene]
name = "leave"
effects = ["fluid", "grains", "coupling"]
duration = 0.2
[domain]
size = [0.02, 0.01]
dx = 2.5e-4
[fluid]
density = 1000.0
viscosity = 1e-5
lattice_speed = 5.0
[boundary]
left = "outlet"
right = "outlet"
[grains]
density = 2650
contain_at_outlets = false
[[grain]]
center = [0.0015, 0.005]
radius = 0.001
velocity = [-0.5, 0.0]
)";
  sim::Simulation s(scene::parse_scene_text(text, "leave.toml"));
  const double m0 = s.total_fluid_mass();
  while (!s.finished()) s.step();
  s.check_health();
  io::Json r = s.results();
  INFO(io::to_text(r));
  CHECK(r["grains"]["left_domain_count"] == 1);
  // the fluid the grain's cells held is returned to the lattice or leaves through the outlet:
  // the lattice stays near its initial mass
  CHECK(std::abs(s.total_fluid_mass() / m0 - 1) < 0.02);
}
