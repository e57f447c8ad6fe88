// Scene parsing: toml++ tables -> SceneSpec, one function per section, every key read through
// the key table (keys.cpp), with one precise message per error.
// [SECTION] Sections  [SECTION] Cross checks  [SECTION] Public interface
#include "sim/scene/parse.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "sim/scene/reader.hpp"

namespace je::scene {

namespace {

using detail::Ctx;
using detail::Section;
using detail::array_of_tables;
using detail::section;

// ---------------------------------------------------------------------------------------
// [SECTION] Sections
// ---------------------------------------------------------------------------------------
void check_section_names(const Ctx& c, const toml::table& root) {
  const std::vector<std::string> names = section_names();
  for (auto&& [k, v] : root) {
    std::string ks(k.str());
    if (std::find(names.begin(), names.end(), ks) == names.end()) {
      std::string near = nearest_key(ks, names);
      c.fail(&v, ks, "unknown section '" + ks + "'" +
                         (near.empty() ? "; valid sections: " + Section::join(names) : "; did you mean '" + near + "'?"));
    }
  }
}

void read_scene(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto sc = section(c, root, "scene");
  if (!sc.present()) c.fail(nullptr, "scene", "missing [scene] section (name, effects, duration)");
  sc.allow("scene");
  sc.read_all("scene", s);
}

// A block for an effect the scene does not enable is refused (it would be silently ignored).
void forbid_blocks(const Ctx& c, const toml::table& root, const SceneSpec& s) {
  auto forbid = [&](const char* name, Effect e) {
    auto* n = root.get(name);
    if (n && !s.has(e))
      c.fail(n, name, std::string("block [") + name + "] is given but the scene does not enable effect \"" +
                          std::string(kEffectNames[int(e)]) + "\"; add it to scene.effects or remove the block");
  };
  forbid("fluid", Effect::Fluid);
  forbid("inlet", Effect::Fluid);
  forbid("obstacle", Effect::Obstacles);
  forbid("obstacles", Effect::Obstacles);
  if (root.get("grains") && !s.has(Effect::Grains) && !s.has(Effect::Obstacles))
    c.fail(root.get("grains"), "grains", "block [grains] is given but the scene enables neither \"grains\" nor "
                                         "\"obstacles\"; add one to scene.effects or remove the block");
  forbid("grain", Effect::Grains);
  forbid("gravity", Effect::Gravity);
  if (root.get("coupling") && !s.has(Effect::Coupling) && !s.has(Effect::Obstacles))
    c.fail(root.get("coupling"), "coupling", "block [coupling] is given but the scene enables neither \"coupling\" "
                                             "nor \"obstacles\"; add one to scene.effects or remove the block");
  forbid("onset", Effect::Grains);
}

void read_domain(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto dm = section(c, root, "domain");
  if (!dm.present()) c.fail(nullptr, "domain", "missing [domain] section (size, dx)");
  dm.allow("domain");
  dm.read_all("domain", s);
}

void read_fluid(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto fl = section(c, root, "fluid");
  if (!s.has(Effect::Fluid)) return;
  if (!fl.present()) c.fail(nullptr, "fluid", "effect \"fluid\" needs a [fluid] section");
  fl.allow("fluid");
  fl.read_all("fluid", s);
}

void read_boundary(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto bd = section(c, root, "boundary");
  if (bd.present() && !s.has(Effect::Fluid) && !s.has(Effect::Grains))
    c.fail(bd.self(), "boundary", "[boundary] needs effect fluid or grains");
  bd.allow("boundary");
  bd.read_all("boundary", s);
  const char* side_names[4] = {"left", "right", "bottom", "top"};
  for (int axis = 0; axis < 2; ++axis) {
    bool a = s.sides[2 * axis] == SideKind::Periodic, b = s.sides[2 * axis + 1] == SideKind::Periodic;
    if (a != b)
      bd.fail(side_names[2 * axis], std::string("'boundary.") + side_names[2 * axis] + "' and 'boundary." +
                                        side_names[2 * axis + 1] + "' must both be \"periodic\" or neither");
  }
}

void read_inlets(const Ctx& c, const toml::table& root, SceneSpec& s) {
  for (auto& in : array_of_tables(c, root, "inlet")) {
    in.allow("inlet");
    const std::size_t i = s.inlets.size();
    s.inlets.emplace_back();
    in.read_all("inlet", s, i);
    const InletSpec& spec = s.inlets[i];
    const std::string side = name_of(spec.side);
    const double len = (spec.side == Side::Top || spec.side == Side::Bottom) ? s.lx : s.ly;
    const double eps = 1e-9 * len;
    if (spec.center - spec.width / 2 < -eps || spec.center + spec.width / 2 > len + eps) {
      std::ostringstream os;
      os << "inlet on side \"" << side << "\" spans [" << spec.center - spec.width / 2 << ", "
         << spec.center + spec.width / 2 << "] m, outside the side [0, " << len << "] m; move 'center' or shrink 'width'";
      in.fail(in.has("center") ? "center" : "width", os.str());
    }
    if (s.sides[int(spec.side)] != SideKind::Wall)
      in.fail("side", "an inlet is a segment of a wall: set boundary." + side + " = \"wall\"");
  }
}

void read_obstacles(const Ctx& c, const toml::table& root, SceneSpec& s) {
  for (auto& ob : array_of_tables(c, root, "obstacle")) {
    ob.allow("obstacle");
    const std::size_t i = s.obstacles.size();
    s.obstacles.emplace_back();
    ob.read_all("obstacle", s, i);
    const ObstacleSpec& o = s.obstacles[i];
    if (o.center.x - o.radius < 0 || o.center.x + o.radius > s.lx || o.center.y - o.radius < 0 ||
        o.center.y + o.radius > s.ly)
      ob.fail("center", "obstacle disk lies (partly) outside the domain [0, Lx] x [0, Ly]");
    if (o.radius < 2 * s.dx)
      ob.fail("radius", "obstacle radius " + std::to_string(o.radius) + " m is under 2 cells (dx = " +
                            std::to_string(s.dx) + " m); refine domain.dx");
  }
  auto obs = section(c, root, "obstacles");
  obs.allow("obstacles");
  obs.read_all("obstacles", s);
}

// [grains]: the generated bed and the contact law
void read_grains(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto gr = section(c, root, "grains");
  auto& g = s.grains;
  if (gr.present() || s.has(Effect::Obstacles)) {
    gr.allow("grains");
    gr.read_all("grains", s);
    auto& ct = g.contact;
    if (ct.tangential == "spring" && ct.kt > 0)
      gr.fail("kt", "'grains.kt' adds a spring to the viscous reading; with grains.tangential = \"spring\" the "
                    "tangential stiffness is grains.ks (N/m per m): remove grains.kt");
    if (ct.tangential == "spring" && ct.ks > ct.kn)
      gr.fail("ks", "with grains.tangential = \"spring\" grains.ks is a stiffness and must be <= grains.kn = " +
                        std::to_string(ct.kn) + " N/m per m (explicit stability of the tangential mode)");
    if (gr.has("eta_n") && gr.has("restitution"))
      gr.fail("eta_n", "give either 'grains.eta_n' or 'grains.restitution', not both");
    for (const char* k : {"rolling_friction", "rolling_viscosity"})
      if (gr.has(k) && !s.has(Effect::RollingFriction))
        gr.fail(k, std::string("'grains.") + k + "' is given but the scene does not enable effect "
                                                 "\"rolling_friction\"; add it to scene.effects or remove the key");
    if (g.mean_diameter > 0 && g.bed_height <= 0 && g.bed_file.empty())
      gr.fail("bed_height", "a generated bed needs 'grains.bed_height' (m)");
    if (g.mean_diameter > 0 && g.bed_file.empty()) {
      // the deposition (dem/bed.cpp) needs a width of 4 D_max and a height of one D_max
      const double d_max = 2 * g.polydispersity * g.mean_diameter / (1 + g.polydispersity);
      if (s.lx < 4 * d_max)
        gr.fail("mean_diameter", "a generated bed needs a domain at least 4 D_max = " + std::to_string(4 * d_max) +
                                     " m wide (domain.size[0] = " + std::to_string(s.lx) +
                                     " m); lower grains.mean_diameter or widen the domain");
      if (g.bed_height < d_max)
        gr.fail("bed_height", "'grains.bed_height' = " + std::to_string(g.bed_height) +
                                  " m is below one D_max = " + std::to_string(d_max) + " m; raise it");
    }
  }
  if (s.has(Effect::Obstacles) && s.obstacles.empty() && s.obstacle_bed.empty() &&
      (s.has(Effect::Grains) || g.mean_diameter <= 0))
    c.fail(nullptr, "obstacle", "effect \"obstacles\" needs [[obstacle]] disks, [obstacles] bed = \"file\" or a "
                                "generated fixed bed ([grains] mean_diameter, polydispersity, bed_height)");
}

// [[grain]]: explicit moving grains, inside the domain and not overlapping much
void read_grain_list(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto& g = s.grains;
  std::vector<const toml::node*> grain_nodes;
  for (auto& ge : array_of_tables(c, root, "grain")) {
    ge.allow("grain");
    const std::size_t i = g.list.size();
    g.list.emplace_back();
    ge.read_all("grain", s, i);
    const GrainSpec& e = g.list[i];
    if (e.center.x - e.radius < 0 || e.center.x + e.radius > s.lx || e.center.y - e.radius < 0 ||
        e.center.y + e.radius > s.ly)
      ge.fail("center", "grain lies (partly) outside the domain [0, " + std::to_string(s.lx) + "] x [0, " +
                            std::to_string(s.ly) + "] m");
    grain_nodes.push_back(ge.self());
  }
  // Two explicit grains that overlap by more than kMaxInitialOverlap of the smaller radius start
  // with a contact force the DEM step cannot integrate (it would launch them apart at once).
  // A sweep over x keeps this O(n log n + pairs in reach).
  constexpr double kMaxInitialOverlap = 0.1;
  std::vector<std::size_t> order(g.list.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  double rmax = 0;
  for (auto& e : g.list) rmax = std::max(rmax, e.radius);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g.list[a].center.x < g.list[b].center.x; });
  for (std::size_t ia = 0; ia < order.size(); ++ia) {
    const GrainSpec& a = g.list[order[ia]];
    for (std::size_t ib = ia + 1; ib < order.size(); ++ib) {
      const GrainSpec& b = g.list[order[ib]];
      if (b.center.x - a.center.x > a.radius + rmax) break;
      const double d = std::hypot(b.center.x - a.center.x, b.center.y - a.center.y);
      const double overlap = a.radius + b.radius - d, rs = std::min(a.radius, b.radius);
      if (overlap > kMaxInitialOverlap * rs) {
        std::size_t i = std::min(order[ia], order[ib]), j = std::max(order[ia], order[ib]);
        std::ostringstream os;
        os << "[[grain]] " << i << " (" << c.where(grain_nodes[i]) << ") and [[grain]] " << j << " ("
           << c.where(grain_nodes[j]) << ") overlap by " << overlap << " m = " << overlap / rs
           << " of the smaller radius (at most " << kMaxInitialOverlap
           << " is allowed): move them apart to a centre distance of at least "
           << a.radius + b.radius - kMaxInitialOverlap * rs << " m";
        c.fail(grain_nodes[j], "grain[" + std::to_string(j) + "].center", os.str());
      }
    }
  }
  if (s.has(Effect::Grains) && g.list.empty() && g.mean_diameter <= 0 && g.bed_file.empty())
    c.fail(root.get("grains"), "grains", "effect \"grains\" needs [[grain]] entries, [grains] bed = \"file\" or a "
                                         "generated bed (grains.mean_diameter, polydispersity, bed_height)");
}

// dx against the smallest grain radius (contacts use R; the lattice sees factor * R)
void check_dx_against_grains(const Ctx& c, const toml::table& root, const SceneSpec& s) {
  if (!s.has(Effect::Fluid)) return;
  const auto& g = s.grains;
  double rmin = HUGE_VAL;
  for (auto& e : g.list) rmin = std::min(rmin, e.radius);
  if (g.mean_diameter > 0) rmin = std::min(rmin, g.mean_diameter / (1 + g.polydispersity));
  if (rmin < HUGE_VAL && s.dx > rmin)
    section(c, root, "domain")
        .fail("dx", "'domain.dx' = " + std::to_string(s.dx) + " m is larger than the smallest grain radius " +
                        std::to_string(rmin) + " m; refine dx to at most " + std::to_string(rmin / 5) +
                        " m (5 cells per radius)");
}

void read_plain(const Ctx& c, const toml::table& root, SceneSpec& s, const char* name) {
  auto sec = section(c, root, name);
  sec.allow(name);
  sec.read_all(name, s);
}

void read_output(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto out = section(c, root, "output");
  out.allow("output");
  out.read_all("output", s);
  const auto& o = s.output;
  if ((!o.fields.empty() || !o.frames.empty()) && !s.has(Effect::Fluid))
    out.fail(o.fields.empty() ? "frames" : "fields", "fluid fields need effect \"fluid\"");
}

void read_analysis(const Ctx& c, const toml::table& root, SceneSpec& s) {
  auto an = section(c, root, "analysis");
  an.allow("analysis");
  an.read_all("analysis", s);
  if (s.analysis.steady_tolerance > 0 && s.analysis.steady_window <= 0)
    an.fail("steady_window", "analysis.steady_tolerance needs analysis.steady_window > 0 (s)");
  if (!s.analysis.kind.empty() && (!s.has(Effect::Fluid) || s.inlets.empty()))
    an.fail("kind", "jet analysis needs effect \"fluid\" and an [[inlet]]");
}

SceneSpec build_spec(const toml::table& root, const Ctx& c) {
  SceneSpec s;
  s.file = c.file;
  detail::reject_non_finite(c, root, "", c.file);
  check_section_names(c, root);
  read_scene(c, root, s);
  forbid_blocks(c, root, s);
  read_domain(c, root, s);
  read_fluid(c, root, s);
  read_boundary(c, root, s);
  read_inlets(c, root, s);
  read_obstacles(c, root, s);
  read_grains(c, root, s);
  read_grain_list(c, root, s);
  check_dx_against_grains(c, root, s);
  auto gv = section(c, root, "gravity");
  gv.allow("gravity");
  if (s.has(Effect::Gravity)) gv.read_all("gravity", s);
  read_plain(c, root, s, "coupling");
  read_output(c, root, s);
  read_plain(c, root, s, "onset");
  read_analysis(c, root, s);
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// [SECTION] Public interface
// ---------------------------------------------------------------------------------------
double InletSpec::peak_at(double t) const {
  double u = velocity;
  if (t > ramp_start) u += ramp * (t - ramp_start);
  if (smooth_start > 0) u *= 1.0 - std::exp(-t / smooth_start);
  return std::max(0.0, u);
}

SceneSpec parse_scene_text(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides) {
  Ctx ctx{name, {}, {}};
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  for (auto& ov : overrides) detail::apply_override(root, ctx, ov);
  SceneSpec s = build_spec(root, ctx);
  s.overrides = overrides;
  s.locations = std::move(ctx.located);
  return s;
}

std::string locate(const SceneSpec& s, const std::string& key) {
  auto find = [&](const std::string& k) -> const std::string* {
    auto it = s.locations.find(k);
    return it == s.locations.end() ? nullptr : &it->second;
  };
  if (auto* w = find(key)) return *w;
  const auto dot = key.find('.');
  const std::string sec = key.substr(0, dot);
  if (dot != std::string::npos)
    if (auto* w = find(sec + "[0]" + key.substr(dot))) return *w;
  if (auto* w = find(sec)) return *w;
  if (auto* w = find(sec + "[0]")) return *w;
  return s.file;
}

InputError located(const SceneSpec& s, const InputError& e) {
  if (auto* d = dynamic_cast<const DomainError*>(&e)) {
    const std::string key = scene_key_of(s, *d);
    if (!key.empty())
      return InputError(locate(s, key), key,
                        std::string(d->what()) + " (" + d->module + " parameter " + d->parameter + ", set by " + key + ")");
  }
  if (!e.where.empty() && e.where != s.file) return e;
  return InputError(locate(s, e.key), e.key, e.what());
}

SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "'" + path + "' is a directory, not a scene file; give a .toml scene, e.g. " +
                                   "assets/scenes/free_jet_ci.toml");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", "cannot open scene file '" + path + "'");
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return parse_scene_text(text, path, overrides);
}

const char* name_of(Collision c) { return c == Collision::Bgk ? "bgk" : c == Collision::Trt ? "trt" : "mrt"; }
const char* name_of(Precision p) { return p == Precision::Float ? "float" : "double"; }
const char* name_of(SideKind k) { return k == SideKind::Wall ? "wall" : k == SideKind::Outlet ? "outlet" : "periodic"; }
const char* name_of(Side s) {
  static const char* n[4] = {"left", "right", "bottom", "top"};
  return n[int(s)];
}
const char* name_of(Profile p) { return p == Profile::Uniform ? "uniform" : "poiseuille"; }
const char* name_of(WallScheme w) { return w == WallScheme::Simple ? "simple" : "bouzidi"; }

}  // namespace je::scene
