// Scene parsing: each bad-input class gives one InputError naming file:line and key.
#include <catch2/catch.hpp>
#include <tuple>

#include "sim/scene/parse.hpp"

using namespace je;
using namespace je::scene;

static const char* kBase = R"(
[scene]
name = "t"
effects = ["fluid"]
duration = 0.1
[domain]
size = [0.02, 0.01]
dx = 2e-4
[fluid]
density = 1000.0
viscosity = 1e-6
lattice_speed = 1.0
[boundary]
left = "outlet"
right = "outlet"
[[inlet]]
side = "top"
center = 0.01
width = 2e-3
velocity = 0.05
)";

static InputError fail_with(const std::string& text, std::vector<std::string> ov = {}) {
  try {
    parse_scene_text(text, "s.toml", ov);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("expected an InputError");
  return InputError("", "", "");
}

TEST_CASE("a valid scene parses with SI values", "[unit]") {
  auto s = parse_scene_text(kBase, "s.toml");
  CHECK(s.name == "t");
  CHECK(s.has(Effect::Fluid));
  CHECK(s.inlets.size() == 1);
  CHECK(s.fluid.collision == Collision::Mrt);
  CHECK(s.sides[0] == SideKind::Outlet);
}

TEST_CASE("unknown key names file, line and the nearest key", "[unit]") {
  auto e = fail_with(std::string(kBase) + "[output]\neverry = 0.1\n");
  CHECK(e.key == "output.everry");
  CHECK(e.where == "s.toml:22");
  CHECK(std::string(e.what()).find("did you mean 'output.every'") != std::string::npos);
}

TEST_CASE("unknown section is refused", "[unit]") {
  auto e = fail_with(std::string(kBase) + "[fluids]\nx = 1\n");
  CHECK(std::string(e.what()).find("did you mean 'fluid'") != std::string::npos);
}

TEST_CASE("wrong type", "[unit]") {
  auto e = fail_with(std::string(kBase), {"fluid.viscosity=\"thick\""});
  CHECK(e.key == "fluid.viscosity");
  CHECK(std::string(e.what()).find("must be a number") != std::string::npos);
  CHECK(e.where.rfind("--set", 0) == 0);
}

TEST_CASE("missing required value", "[unit]") {
  std::string t = kBase;
  t.replace(t.find("duration = 0.1"), 14, "");
  auto e = fail_with(t);
  CHECK(e.key == "scene.duration");
}

TEST_CASE("negative viscosity is out of range", "[unit]") {
  auto e = fail_with(kBase, {"fluid.viscosity=-1e-6"});
  CHECK(e.key == "fluid.viscosity");
  CHECK(std::string(e.what()).find("out of range") != std::string::npos);
}

TEST_CASE("an inlet outside its side", "[unit]") {
  auto e = fail_with(kBase, {"inlet.center=0.0195"});
  CHECK(e.key.find("inlet[0]") == 0);
  CHECK(std::string(e.what()).find("outside the side") != std::string::npos);
}

TEST_CASE("grains outside the domain", "[unit]") {
  std::string t = R"(
[scene]
name = "g"
effects = ["grains"]
duration = 0.1
[domain]
size = [0.01, 0.01]
dx = 1e-3
[[grain]]
center = [0.0095, 0.005]
radius = 1e-3
)";
  auto e = fail_with(t);
  CHECK(e.key == "grain[0].center");
  CHECK(e.where == "s.toml:10");
}

TEST_CASE("dx larger than the smallest grain radius", "[unit]") {
  std::string t = R"(
[scene]
name = "g"
effects = ["fluid", "grains", "coupling"]
duration = 0.1
[domain]
size = [0.02, 0.02]
dx = 2e-3
[fluid]
density = 1000.0
viscosity = 1e-6
lattice_speed = 1.0
[[grain]]
center = [0.01, 0.01]
radius = 1e-3
)";
  auto e = fail_with(t);
  CHECK(e.key == "domain.dx");
  CHECK(std::string(e.what()).find("smallest grain radius") != std::string::npos);
}

TEST_CASE("unknown effect and missing dependency", "[unit]") {
  auto e = fail_with(kBase, {"scene.effects=[\"fluid\", \"gravitty\"]"});
  CHECK(std::string(e.what()).find("did you mean \"gravity\"") != std::string::npos);
  auto e2 = fail_with(kBase, {"scene.effects=[\"fluid\", \"coupling\"]"});
  CHECK(std::string(e2.what()).find("needs \"grains\"") != std::string::npos);
}

TEST_CASE("a block for an effect the scene does not enable", "[unit]") {
  auto e = fail_with(std::string(kBase) + "[gravity]\ng = [0.0, -9.81]\n");
  CHECK(e.key == "gravity");
  CHECK(std::string(e.what()).find("does not enable effect \"gravity\"") != std::string::npos);
}

TEST_CASE("bad choice suggests the nearest option", "[unit]") {
  auto e = fail_with(kBase, {"fluid.collision=mrtt"});
  CHECK(std::string(e.what()).find("did you mean \"mrt\"") != std::string::npos);
}

TEST_CASE("overrides apply with the same validation", "[unit]") {
  auto s = parse_scene_text(kBase, "s.toml", {"fluid.collision=bgk", "domain.dx=4e-4"});
  CHECK(s.fluid.collision == Collision::Bgk);
  CHECK(s.dx == Approx(4e-4));
}

// ---- issue 12: hostile inputs caught at parse time, with file:line ----
static const char* kGrains = R"(
[scene]
name = "g"
effects = ["grains"]
duration = 0.1
[domain]
size = [0.02, 0.02]
dx = 2e-4
[[grain]]
center = [0.005, 0.005]
radius = 1e-3
[[grain]]
center = [0.015, 0.015]
radius = 1e-3
)";

TEST_CASE("non-finite numbers anywhere in a scene or --set are refused at check time", "[unit]") {
  auto e = fail_with(kBase, {"domain.size=[0.06,nan]"});
  CHECK(e.where == "--set domain.size=[0.06,nan]");
  CHECK(std::string(e.what()).find("finite") != std::string::npos);
  e = fail_with(kBase, {"domain.size=[inf,0.05]"});
  CHECK(std::string(e.what()).find("finite") != std::string::npos);
  e = fail_with(kBase, {"fluid.viscosity=nan"});
  CHECK(e.key == "fluid.viscosity");
  // in the file itself: named with its line, also in a list the reader never asks for as a number
  e = fail_with(std::string(kBase) + "[analysis]\nprofile_heights = [0.001, -inf]\n");
  CHECK(e.where == "s.toml:22");
  CHECK(std::string(e.what()).find("finite") != std::string::npos);
  e = fail_with(std::string(kBase) + "[output]\nevery = nan\n");
  CHECK(e.key == "output.every");
}

TEST_CASE("two [[grain]] overlapping by more than 0.1 of the smaller radius: both named with their lines", "[unit]") {
  // 0.1 mm apart with R = 1 mm: overlap 1.9 R (issue 12 case 5)
  auto e = fail_with(kGrains, {"grain.1.center=[0.0051, 0.005]"});
  const std::string m = e.what();
  CHECK(m.find("[[grain]] 0 (s.toml:9)") != std::string::npos);
  CHECK(m.find("[[grain]] 1 (") != std::string::npos);
  CHECK(m.find("1.9 of the smaller radius") != std::string::npos);
  CHECK(e.key == "grain[1].center");
  // touching with a small overlap (a settled contact, 5 % of R) is accepted
  CHECK_NOTHROW(parse_scene_text(kGrains, "s.toml", {"grain.1.center=[0.00695, 0.005]"}));
}

TEST_CASE("restitution below the contact law's range is refused with file and line", "[unit]") {
  auto e = fail_with(std::string(kGrains) + "[grains]\nrestitution = 1e-6\n");
  CHECK(e.key == "grains.restitution");
  CHECK(e.where == "s.toml:16");
}

TEST_CASE("a generated bed too wide for the domain is refused with the scene's key", "[unit]") {
  auto e = fail_with(std::string(kGrains) + "[grains]\nmean_diameter = 0.006\nbed_height = 0.01\n", {});
  CHECK(e.key == "grains.mean_diameter");
  CHECK(e.where.rfind("s.toml:", 0) == 0);
}

TEST_CASE("a directory given as the scene says so", "[unit]") {
  try {
    load_scene(JE_SOURCE_DIR);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("is a directory") != std::string::npos);
  }
}

TEST_CASE("friction above 1 is refused up front with the reason (issue 12 case 4)", "[unit]") {
  auto e = fail_with(std::string(kGrains) + "[grains]\nfriction = 10.0\n");
  CHECK(e.key == "grains.friction");
  CHECK(std::string(e.what()).find("grains.friction <= 1") != std::string::npos);
  CHECK_NOTHROW(parse_scene_text(std::string(kGrains) + "[grains]\nfriction = 1.0\n", "s.toml"));
}

TEST_CASE("output.track entries must be grain ids", "[unit]") {
  auto e = fail_with(std::string(kGrains) + "[output]\ntrack = [1e20]\n");
  CHECK(e.key == "output.track");
  e = fail_with(std::string(kGrains) + "[output]\ntrack = [-1]\n");
  CHECK(e.key == "output.track");
}

TEST_CASE("a key's line is kept for checks made after parsing (preflight)", "[unit]") {
  auto s = parse_scene_text(kBase, "s.toml", {"fluid.viscosity=2e-6"});
  CHECK(locate(s, "fluid.lattice_speed") == "s.toml:12");
  CHECK(locate(s, "fluid.viscosity") == "--set fluid.viscosity=2e-6");
  CHECK(locate(s, "inlet.width") == "s.toml:19");       // the first [[inlet]]'s width
  CHECK(locate(s, "fluid.trt_magic") == "s.toml:9");    // a default: its section
  CHECK(locate(s, "grains.kn") == "s.toml");            // no such section: the file
  auto e = located(s, InputError("s.toml", "domain.dx", "refine"));
  CHECK(e.where == "s.toml:8");
  CHECK(std::string(e.what()) == "refine");
}

TEST_CASE("a lower layer's DomainError is named by the scene key it comes from, with its line", "[unit]") {
  std::string f = kBase;  // the rate goes into [fluid], after lattice_speed (line 12)
  f.insert(f.find("lattice_speed = 1.0\n") + 20, "s_e = 2.0\n");
  auto s = parse_scene_text(f, "s.toml");
  auto e = located(s, DomainError("lbm", "mrt.s_e", "relaxation rate must lie in (0, 2), got 2"));
  CHECK(e.key == "fluid.s_e");
  CHECK(e.where == "s.toml:13");
  CHECK(std::string(e.what()).find("lbm parameter mrt.s_e") != std::string::npos);
  // each lower-layer parameter and the key it maps to
  const std::vector<std::tuple<const char*, const char*, const char*>> map = {
      {"lbm", "tau", "fluid.viscosity"},           {"lbm", "trt.lambda", "fluid.trt_magic"},
      {"lbm", "trt.omega_minus", "fluid.trt_magic"}, {"lbm", "mrt.s_eps", "fluid.s_eps"},
      {"lbm", "mrt.s_q", "fluid.s_q"},             {"lbm", "sides.x", "boundary.left"},
      {"lbm", "sides.y", "boundary.bottom"},       {"lbm", "inlet[0].side", "inlet[0].side"},
      {"lbm", "inlet[0].segment", "inlet[0].width"}, {"coupling", "max_subcycles", "coupling.max_subcycles"},
      {"coupling", "time_step", "fluid.lattice_speed"}, {"dem", "grains.contact.kn", "grains.kn"},
      {"dem", "grains.contact.mu", "grains.friction"}, {"dem", "grains.contact.mu_roll", "grains.rolling_friction"},
      {"dem", "grains.contact.damping_ratio", "grains.restitution"}, {"dem", "density", "grains.density"},
      {"dem", "bed.mean_diameter", "grains.mean_diameter"}, {"dem", "subcycles", "coupling.max_subcycles"}};
  for (auto& [mod, param, key] : map) {
    INFO(mod << " " << param);
    CHECK(scene_key_of(s, DomainError(mod, param, "x")) == key);
  }
  // the inlet's width line, not the file
  CHECK(located(s, DomainError("lbm", "inlet[0].segment", "x")).where == "s.toml:20");
  // magic s_q: the switch is the key to change
  auto m = parse_scene_text(kBase, "s.toml", {"fluid.mrt_magic_sq=true"});
  CHECK(scene_key_of(m, DomainError("lbm", "mrt.s_q", "x")) == "fluid.mrt_magic_sq");
}

TEST_CASE("an override on an array section whose file entries are not tables is refused (fuzz regression)", "[unit]") {
  // tests/fuzz/corpus/scene/regression_set_on_non_table_inlet.toml: apply_override bound a
  // reference to the null table of `inlet = [1]` (UBSan: reference binding to null pointer).
  std::string t = std::string("inlet = [1]\n") + kBase;
  t.erase(t.find("[[inlet]]"));
  auto e = fail_with(t, {"inlet.velocity=1"});
  CHECK(e.key == "inlet");
  CHECK(e.where == "s.toml:1");
  CHECK(std::string(e.what()).find("entries must be tables [[inlet]]") != std::string::npos);
  e = fail_with(t, {"inlet.0.velocity=1"});
  CHECK(e.where == "s.toml:1");
}

TEST_CASE("an integer beyond 2^53 is read as the nearest double (fuzz regression)", "[unit]") {
  // tests/fuzz/corpus/scene/regression_integer_beyond_2p53.toml: toml++'s value<double>() is
  // empty for such an integer (not exact in double) and the parser threw bad_optional_access.
  auto s = parse_scene_text(kBase, "s.toml", {"fluid.density=13333333333333333"});
  CHECK(s.fluid.density == 13333333333333333.0);
  auto e = fail_with(std::string(kGrains) + "[grains]\npolydispersity = 13333333333333333\n");
  CHECK(e.key == "grains.polydispersity");
  CHECK(std::string(e.what()).find("out of range") != std::string::npos);
  auto big = parse_scene_text(kBase, "s.toml", {"domain.size=[9007199254740993, 1]"});  // a pair (vec2)
  CHECK(big.lx == 9007199254740992.0);
  CHECK_NOTHROW(parse_scene_text(kBase, "s.toml", {"analysis.profile_heights=[9007199254740993]"}));
}
