// Preflight: the units table for the paper's Table 1 and the refusals with their fixes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "sim/scene/parse.hpp"
#include "sim/lbm/guard.hpp"
#include "sim/units/preflight.hpp"

using namespace je;

static std::string scene_path(const std::string& root) { return std::string(JE_SOURCE_DIR) + "/assets/scenes/" + root; }

TEST_CASE("Table 1 values give tau = 0.565 and 2 DEM sub-cycles", "[validation]") {
  // Paper Table 1: dx = 2.3e-4 m, c = 10 m/s, nu = 5e-5 m^2/s -> tau = 0.5 + 3 nu/(c dx) = 0.5652.
  // DEM: D_mean 3 mm, polydispersity 1.5, rho_s 2230, kn 1.1e5, e = 0.5, dt = t_c/50 -> n = 2.
  auto s = scene::load_scene(scene_path("erosion_onset_paper.toml"));
  auto p = units::preflight(s);
  CHECK(p.tau == Approx(0.5652).epsilon(1e-3));
  CHECK(p.subcycles == 2);
  CHECK(p.re_jet == Approx(60).epsilon(1e-6));
}

TEST_CASE("tau <= 1/2 is refused with the fix", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.viscosity=1e-17", "fluid.lattice_speed=10"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("tau") != std::string::npos);
    CHECK(std::string(e.what()).find("lattice_speed") != std::string::npos);
  }
}

TEST_CASE("Mach >= 0.3 is refused naming the lattice speed to use", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.lattice_speed=3"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "fluid.lattice_speed");
    CHECK(std::string(e.what()).find("at least") != std::string::npos);
  }
}

TEST_CASE("fewer than 3 cells across an inlet is refused", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"inlet.width=1e-3"});
  CHECK_THROWS_AS(units::preflight(s), InputError);
}

TEST_CASE("tau = 0.501 with BGK is refused, with MRT the message names the limit", "[unit]") {
  // nu chosen so that tau = 0.501 at dx = 4.6e-4 m, c = 10 m/s: nu = (0.001/3) c dx
  const double nu = 0.001 / 3 * 10 * 4.6e-4;
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.collision=bgk", "fluid.viscosity=" + std::to_string(nu)});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("use fluid.collision = \"mrt\"") != std::string::npos);
  }
  // free_jet_ci.toml sets mrt_magic_sq = true, which has TRT's limit (10): plain MRT for its 60
  auto m = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.collision=mrt", "fluid.mrt_magic_sq=false",
                                                              "fluid.viscosity=" + std::to_string(nu)});
  try {
    units::preflight(m);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("stability limit 60 of mrt") != std::string::npos);
  }
}

// ---- issue 12 and issue 11 item 7 ----
TEST_CASE("preflight's Mach limit lies below the guard's, and both are stated", "[unit]") {
  // issue 12 case 3: Ma 0.29 was accepted and then stopped by the guard at local Ma 0.302
  CHECK(units::kMaxMach < lbm::kGuardMachLimit / 1.3);
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.lattice_speed=3.58353"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("above the limit 0.25") != std::string::npos);
    CHECK(m.find("local Mach 0.35") != std::string::npos);
    CHECK(m.find("of the peak of inlet 0") != std::string::npos);
  }
}

TEST_CASE("the Mach refusal names what sets the speed: initial_velocity, a [[grain]]", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"fluid.initial_velocity=5"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("of fluid.initial_velocity") != std::string::npos);
    CHECK(std::string(e.what()).find("fastest inlet") == std::string::npos);
  }
  // a grain launched at 5 m/s in a coupled scene is in the Mach check (issue 12 case 11)
  auto g = scene::load_scene(scene_path("erosion_onset.toml"));
  g.grains.list.push_back({{0.02, 0.03}, {5.0, 0.0}, 1e-3, 0.0});
  try {
    units::preflight(g);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("[[grain]] 0") != std::string::npos);
  }
}

TEST_CASE("an inlet of 2.9999999 cells is 3 cells, a refused one never quotes the current dx as the fix", "[unit]") {
  // free_jet_ci: dx = 4.6e-4 m; 3 dx = 1.38e-3 m
  CHECK_NOTHROW(units::preflight(scene::load_scene(scene_path("free_jet_ci.toml"), {"inlet.width=1.3799999999e-3"})));
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"), {"inlet.width=1.3799e-3"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("at most 0.00046 m") == std::string::npos);
    CHECK(m.find("at most 0.000459 m") != std::string::npos);
  }
}

TEST_CASE("coarse grains are a warning quoting the error measured there, not a refusal (issue 11 item 7)", "[unit]") {
  // the paper's own resolution for 1 mm grains: dx = 0.23 mm, 2.78 cells per hydraulic diameter,
  // 4.35 cells per mean diameter: just above the onset ladder's coarsest level (4.19 cells)
  auto s = scene::load_scene(scene_path("erosion_onset.toml"),
                             {"grains.mean_diameter=1e-3", "domain.dx=2.3e-4", "grains.polydispersity=1.5"});
  units::Preflight p;
  REQUIRE_NOTHROW(p = units::preflight(s));
  CHECK(p.cells_per_hydraulic_diameter == Approx(2.78).epsilon(0.01));
  const std::string quoted = units::measured_error_text(1e-3 / 2.3e-4, true);
  CHECK(quoted.find("no error has been measured") == std::string::npos);
  CHECK(quoted.find("onset time") != std::string::npos);
  CHECK(quoted.find("at 4.19 cells (against 17.4)") != std::string::npos);
  bool warned = false;
  for (auto& w : p.warnings)
    if (w.find("2.78 cells across the smallest hydraulic diameter") != std::string::npos &&
        w.find(quoted) != std::string::npos)
      warned = true;
  CHECK(warned);
  // meaningless: a grain that can fall between lattice nodes (below the cell diagonal) is refused
  s.grains.hydraulic_radius_factor = 0.3;  // 1.04 cells
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "domain.dx");
    CHECK(std::string(e.what()).find("cover none") != std::string::npos);
  }
}

TEST_CASE("memory is estimated from the scene and refused above what is available", "[unit]") {
  auto s = scene::load_scene(scene_path("free_jet_ci.toml"));
  auto p = units::preflight(s);
  // lattice: (nx+2)(ny+2) cells x (18 doubles + 1 flag byte)
  const double cells = double(p.nx + 2) * (p.ny + 2);
  CHECK(p.memory.lattice == Approx(cells * 145));
  CHECK(p.memory.total() > p.memory.lattice);
  CHECK_NOTHROW(units::check_memory(s, p, 64e9));
  try {
    units::check_memory(s, p, p.memory.total() / 10);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "domain.dx");
    CHECK(std::string(e.what()).find("coarsen domain.dx to at least") != std::string::npos);
  }
  // dx = 1e-7 m: 3e11 cells, 4e13 bytes (issue 12 case 7)
  auto big = scene::load_scene(scene_path("free_jet_ci.toml"), {"domain.dx=1e-7"});
  try {
    units::preflight(big);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "domain.dx");
  }
  auto large = scene::load_scene(scene_path("free_jet_ci.toml"), {"domain.dx=5e-6"});  // 1.3e8 cells
  CHECK_THROWS_AS(units::check_memory(large, units::preflight(large), 8e9), InputError);
}

TEST_CASE("a contact stiffness too soft for the generated bed's weight is refused with the kn to use", "[unit]") {
  // issue 12 case 4: kn = 1.1e3 made the deposition stop at overlap 0.5 R
  auto s = scene::load_scene(scene_path("erosion_onset.toml"), {"grains.kn=1.1e3"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "grains.kn");
    CHECK(std::string(e.what()).find("Raise grains.kn to at least") != std::string::npos);
  }
  CHECK_NOTHROW(units::preflight(scene::load_scene(scene_path("erosion_onset.toml"))));
}

TEST_CASE("every shipped scene passes preflight without warnings, deliberate choices are notes (issue 13 item 7)",
          "[unit]") {
  // A warning that always appears gets ignored: the shipped scenes must be clean. The paper's own
  // choices (Table 1's Mach 0.104, the sub-cycle cap coupling.max_subcycles = 2) are notes.
  namespace fs = std::filesystem;
  int scenes = 0;
  for (auto& e : fs::directory_iterator(std::string(JE_SOURCE_DIR) + "/assets/scenes")) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().filename().string());
    auto s = scene::load_scene(e.path().string());
    units::Preflight p;
    REQUIRE_NOTHROW(p = units::preflight(s));
    std::string all;
    for (auto& w : p.warnings) all += "warning: " + w + "\n";
    INFO(all);
    CHECK(p.warnings.empty());
    ++scenes;
  }
  CHECK(scenes >= 10);
}

TEST_CASE("Mach between 0.1 and 0.15 is a note stating Ma^2, above 0.15 a warning", "[unit]") {
  auto s = scene::load_scene(scene_path("erosion_onset_paper.toml"));
  auto p = units::preflight(s);
  REQUIRE(p.mach > 0.1);
  REQUIRE(p.mach <= units::kNoteMach);
  bool noted = false;
  for (auto& n : p.notes) noted = noted || (n.find("Mach") != std::string::npos && n.find("Ma^2") != std::string::npos);
  CHECK(noted);
  for (auto& w : p.warnings) CHECK(w.find("Mach") == std::string::npos);
  CHECK(units::format_table(p).find("note: Mach") != std::string::npos);
  // the same jet at 2/3 of the lattice speed: Ma = 0.156 > 0.15 is a warning, not a note
  s.fluid.lattice_speed *= 2.0 / 3.0;
  s.fluid.viscosity *= 2.0 / 3.0;  // keep tau (nu_lu = nu / (c dx))
  auto q = units::preflight(s);
  REQUIRE(q.mach > units::kNoteMach);
  bool warned = false;
  for (auto& w : q.warnings) warned = warned || w.find("Mach") != std::string::npos;
  CHECK(warned);
  for (auto& n : q.notes) CHECK(n.find("Mach") == std::string::npos);
}

TEST_CASE("a sub-cycle cap the scene sets is a note, the default cap reached is a warning", "[unit]") {
  auto s = scene::load_scene(scene_path("erosion_onset_paper.toml"));
  REQUIRE(s.locations.count("coupling.max_subcycles"));  // the paper's explicit cap of 2
  s.grains.contact.kn *= 2;  // a stiffer contact wants 3 sub-cycles; capped at 2 (still stable)
  units::Preflight p;
  REQUIRE_NOTHROW(p = units::preflight(s));
  auto has = [](const std::vector<std::string>& v, const char* what) {
    for (auto& x : v)
      if (x.find(what) != std::string::npos) return true;
    return false;
  };
  REQUIRE(p.subcycles == 2);
  CHECK(has(p.notes, "sub-cycles capped at 2"));
  CHECK(!has(p.warnings, "sub-cycles capped"));
  s.locations.erase("coupling.max_subcycles");  // the same cap as the default, not chosen by the scene
  auto q = units::preflight(s);
  CHECK(has(q.warnings, "sub-cycles capped at 2"));
  CHECK(!has(q.notes, "sub-cycles capped"));
}

TEST_CASE("the quoted error is the ladder's at the nearest measured level at or below the resolution", "[unit]") {
  const auto& rows = units::measured_resolution_errors();
  // every level has at least one measured error
  for (auto& r : rows)
    CHECK((std::isfinite(r.onset_time_pct) || std::isfinite(r.critical_velocity_pct) ||
           std::isfinite(r.fixed_bed_pct)));
  std::vector<units::MeasuredResolutionError> onset;
  for (auto& r : rows)
    if (std::isfinite(r.onset_time_pct)) onset.push_back(r);
  REQUIRE(onset.size() >= 2);
  auto quote = [](const units::MeasuredResolutionError& r, const char* more) {
    char b[96];
    std::snprintf(b, sizeof b, "onset time %.2g %%%s at %.3g cells (", r.onset_time_pct, more,
                  r.cells_per_mean_diameter);
    return std::string(b);
  };
  // exactly at a level, and between two levels: the coarser level's figure
  CHECK(units::measured_error_text(onset[0].cells_per_mean_diameter, true).find(quote(onset[0], "")) !=
        std::string::npos);
  const double between = 0.5 * (onset[0].cells_per_mean_diameter + onset[1].cells_per_mean_diameter);
  CHECK(units::measured_error_text(between, true).find(quote(onset[0], "")) != std::string::npos);
  CHECK(units::measured_error_text(onset[1].cells_per_mean_diameter, true).find(quote(onset[1], "")) !=
        std::string::npos);
  // below the coarsest level: that level's figure as a lower bound
  CHECK(units::measured_error_text(0.8 * onset[0].cells_per_mean_diameter, true).find(quote(onset[0], " or more")) !=
        std::string::npos);
  // a fixed bed (no moving grains) quotes the fixed-bed figures only
  const std::string f = units::measured_error_text(between, false);
  CHECK(f.find("fixed bed") != std::string::npos);
  CHECK(f.find("onset time") == std::string::npos);
}

TEST_CASE("the resolution error picker: level at or below, a bound at or above the finest, nothing below the coarsest (issue 15)", "[unit]") {
  using Q = units::QuotedResolutionError;
  const auto& rows = units::measured_resolution_errors();
  struct L {
    units::Ladder ladder;
    double units::MeasuredResolutionError::*pct;
  };
  for (const L l : {L{units::Ladder::OnsetTime, &units::MeasuredResolutionError::onset_time_pct},
                    L{units::Ladder::CriticalVelocity, &units::MeasuredResolutionError::critical_velocity_pct},
                    L{units::Ladder::FixedBed, &units::MeasuredResolutionError::fixed_bed_pct}}) {
    std::vector<const units::MeasuredResolutionError*> lv;  // this ladder's levels, coarse to fine
    for (auto& r : rows)
      if (std::isfinite(r.*l.pct)) lv.push_back(&r);
    std::sort(lv.begin(), lv.end(), [](auto* a, auto* b) { return a->cells_per_mean_diameter < b->cells_per_mean_diameter; });
    REQUIRE(lv.size() >= 2);
    const double finest = units::quoted_resolution_error(l.ladder, 1e9).finest;
    INFO("ladder with finest level " << finest);
    CHECK(finest > lv.back()->cells_per_mean_diameter);  // the reference itself has no row
    for (std::size_t k = 0; k < lv.size(); ++k) {
      // at a level: its own figure, measured
      const Q at = units::quoted_resolution_error(l.ladder, lv[k]->cells_per_mean_diameter);
      CHECK(at.kind == Q::Measured);
      CHECK(at.pct == lv[k]->*l.pct);
      CHECK(at.level == lv[k]->cells_per_mean_diameter);
      CHECK(units::quoted_error_text(at).rfind("<=", 0) == std::string::npos);
      // between it and the next finer level (or the reference): still its figure
      const double next = k + 1 < lv.size() ? lv[k + 1]->cells_per_mean_diameter : finest;
      const Q mid = units::quoted_resolution_error(l.ladder, 0.5 * (lv[k]->cells_per_mean_diameter + next));
      CHECK(mid.kind == Q::Measured);
      CHECK(mid.pct == lv[k]->*l.pct);
    }
    // at and above the finest level: the finest measured level's figure, as an upper bound
    for (double c : {finest, 1.7 * finest}) {
      const Q b = units::quoted_resolution_error(l.ladder, c);
      CHECK(b.kind == Q::Bound);
      CHECK(b.pct == lv.back()->*l.pct);
      CHECK(units::quoted_error_text(b).rfind("<= ", 0) == 0);
    }
    // below the coarsest level: unmeasured, no figure (the coarsest named for the text's lower bound)
    const Q u = units::quoted_resolution_error(l.ladder, 0.8 * lv.front()->cells_per_mean_diameter);
    CHECK(u.kind == Q::Unmeasured);
    CHECK(std::isnan(u.pct));
    CHECK(u.level == lv.front()->cells_per_mean_diameter);
    CHECK(u.level_pct == lv.front()->*l.pct);
    CHECK(units::quoted_error_text(u) == "unmeasured (coarser than any measured level)");
    CHECK(units::quoted_resolution_error(l.ladder, std::nan("")).kind == Q::Unmeasured);
  }
  // the paper studies' points at dx = 0.23 mm: 2 mm grains (8.696 cells/D) count as the ladder's
  // 8.7-cell level (labels have 3 significant figures), 3 mm (13.04) reach the critical ladder's
  // reference, 1 mm (4.35) is coarser than its coarsest level
  const auto on2 = units::quoted_resolution_error(units::Ladder::OnsetTime, 2e-3 / 2.3e-4);
  CHECK(on2.level == Approx(8.7));
  const auto cr3 = units::quoted_resolution_error(units::Ladder::CriticalVelocity, 3e-3 / 2.3e-4);
  CHECK(cr3.kind == units::QuotedResolutionError::Bound);
  CHECK(units::quoted_resolution_error(units::Ladder::CriticalVelocity, 1e-3 / 2.3e-4).kind ==
        units::QuotedResolutionError::Unmeasured);
  // the warning's sentence says the same: "<= " at or above the finest level
  CHECK(units::measured_error_text(3e-3 / 2.3e-4, true).find("critical inlet velocity <= ") != std::string::npos);
}

TEST_CASE("grains at 4 to 10 cells per hydraulic diameter are a note, below 4 a warning", "[unit]") {
  auto s = scene::load_scene(scene_path("erosion_onset.toml"));
  auto p = units::preflight(s);
  REQUIRE(p.cells_per_hydraulic_diameter >= units::kWarnCellsPerHydraulicDiameter);
  REQUIRE(p.cells_per_hydraulic_diameter < 10);
  bool noted = false;
  for (auto& n : p.notes) noted = noted || n.find("cells across the smallest hydraulic diameter") != std::string::npos;
  CHECK(noted);
  for (auto& w : p.warnings) CHECK(w.find("cells across the smallest hydraulic diameter") == std::string::npos);
}

TEST_CASE("a sub-cycle count beyond any int is refused, not converted (fuzz regression)", "[unit]") {
  // tests/fuzz/corpus/scene/regression_subcycles_overflow.toml: grains.kn = 1e300 asked for
  // 4.8e148 sub-cycles, converted to int (UBSan: outside the range of representable values).
  auto s = scene::load_scene(scene_path("erosion_onset_paper.toml"), {"grains.kn=1e300"});
  try {
    units::preflight(s);
    FAIL("expected refusal");
  } catch (const InputError& e) {
    CHECK(e.key == "coupling.max_subcycles");
    CHECK(std::string(e.what()).find("e+1") != std::string::npos);  // the count itself, in double
  }
}

// docs/contact_law.md, "The one-step caps on grains with several contacts": above f = 1/3 a bed
// grain with six contacts over-corrects its rolling slip (1 - f z) and jitters; preflight says so.
TEST_CASE("a bed in a flow at viscous_cap above 1/3 gets a note naming 0.25, at 0.25 none", "[unit]") {
  auto noted = [](const units::Preflight& p) {
    int n = 0;
    for (auto& s : p.notes) n += s.find("grains.viscous_cap") != std::string::npos && s.find("0.25") != std::string::npos;
    for (auto& w : p.warnings) CHECK(w.find("grains.viscous_cap") == std::string::npos);
    return n;
  };
  CHECK(noted(units::preflight(scene::load_scene(scene_path("erosion_onset.toml")))) == 1);
  CHECK(noted(units::preflight(scene::load_scene(scene_path("erosion_onset_paper.toml")))) == 1);
  CHECK(noted(units::preflight(scene::load_scene(scene_path("erosion_onset.toml"), {"grains.viscous_cap=0.4"}))) == 1);
  CHECK(noted(units::preflight(scene::load_scene(scene_path("erosion_onset.toml"), {"grains.viscous_cap=0.25"}))) == 0);
  // no flow, no note (the jitter's cost there is the deposition's, which has its own key)
  CHECK(noted(units::preflight(scene::load_scene(scene_path("free_jet_ci.toml")))) == 0);
}
