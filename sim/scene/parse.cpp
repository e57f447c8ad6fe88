// Scene parsing: toml++ tables -> SceneSpec, with one precise message per error.
// [SECTION] Reader helpers  [SECTION] Overrides  [SECTION] Sections  [SECTION] Cross checks
#include "sim/scene/parse.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "sim/view.hpp"  // kFieldNames: the field list render/ uses too

namespace je::scene {

// ---------------------------------------------------------------------------------------
// [SECTION] Reader helpers
// ---------------------------------------------------------------------------------------
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  auto dist = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = 1000;
  for (auto& c : candidates) {
    std::size_t d = dist(key, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

namespace {

struct Ctx {
  std::string file;
  std::map<const toml::node*, std::string> origin;  // nodes that came from --set
  mutable std::map<std::string, std::string> located;  // dotted key -> where (SceneSpec::locations)
  std::string where(const toml::node* n) const {
    if (n) {
      auto it = origin.find(n);
      if (it != origin.end()) return "--set " + it->second;
      if (n->source().begin.line > 0) return file + ":" + std::to_string(n->source().begin.line);
    }
    return file;
  }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    throw InputError(where(n), key, msg);
  }
};

// A TOML number (is_number()) as double. toml++'s value<double>() is empty for an integer beyond
// 2^53 (not exact in double), so an integer is converted here, to the nearest double.
double number_of(const toml::node& n) {
  return n.is_integer() ? double(n.as_integer()->get()) : n.as_floating_point()->get();
}

// One TOML table with its dotted path; typed getters that report file:line and key.
class Section {
 public:
  Section(const Ctx& c, const toml::table* t, std::string path, const toml::node* self)
      : c_(c), t_(t), path_(std::move(path)), self_(self) {
    if (self_) c_.located[path_] = c_.where(self_);
  }

  bool present() const { return t_ != nullptr; }
  const std::string& path() const { return path_; }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  const toml::node* node(const std::string& k) const {
    const toml::node* n = t_ ? t_->get(k) : nullptr;
    if (n) c_.located[key(k)] = c_.where(n);
    return n;
  }
  bool has(const std::string& k) const { return node(k) != nullptr; }
  const toml::node* self() const { return self_; }

  // Unknown keys are errors, with the nearest valid key.
  void allow(const std::vector<std::string>& keys) const {
    if (!t_) return;
    for (auto&& [k, v] : *t_) {
      std::string ks(k.str());
      if (std::find(keys.begin(), keys.end(), ks) != keys.end()) continue;
      std::string near = nearest_key(ks, keys);
      c_.fail(&v, key(ks),
              "unknown key '" + key(ks) + "'" +
                  (near.empty() ? "; valid keys: " + join(keys) : "; did you mean '" + key(near) + "'?"));
    }
  }

  double number(const std::string& k, std::optional<double> def, double lo = -HUGE_VAL,
                double hi = HUGE_VAL, const char* unit = "", bool lo_open = false) const {
    auto* n = node(k);
    if (!n) {
      if (!def) c_.fail(self_, key(k), "missing required value '" + key(k) + "' (" + unit + ")");
      return *def;
    }
    if (!n->is_number())
      c_.fail(n, key(k), "'" + key(k) + "' must be a number (" + std::string(unit) + "), got " + type_name(*n));
    double v = number_of(*n);
    if (!std::isfinite(v)) c_.fail(n, key(k), "'" + key(k) + "' must be finite");
    if (v < lo || v > hi || (lo_open && v == lo)) {
      std::ostringstream os;
      os << "'" << key(k) << "' = " << v << " " << unit << " is out of range: must be "
         << (lo_open ? "> " : ">= ") << lo;
      if (hi < HUGE_VAL) os << " and <= " << hi;
      c_.fail(n, key(k), os.str());
    }
    return v;
  }
  double positive(const std::string& k, std::optional<double> def, const char* unit) const {
    return number(k, def, 0.0, HUGE_VAL, unit, true);
  }
  std::int64_t integer(const std::string& k, std::optional<std::int64_t> def, std::int64_t lo,
                       std::int64_t hi) const {
    auto* n = node(k);
    if (!n) {
      if (!def) c_.fail(self_, key(k), "missing required value '" + key(k) + "'");
      return *def;
    }
    if (!n->is_integer()) c_.fail(n, key(k), "'" + key(k) + "' must be an integer, got " + type_name(*n));
    auto v = n->value<std::int64_t>().value();
    if (v < lo || v > hi)
      c_.fail(n, key(k), "'" + key(k) + "' = " + std::to_string(v) + " is out of range [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool boolean(const std::string& k, bool def) const {
    auto* n = node(k);
    if (!n) return def;
    if (!n->is_boolean()) c_.fail(n, key(k), "'" + key(k) + "' must be true or false, got " + type_name(*n));
    return n->value<bool>().value();
  }
  std::string string(const std::string& k, std::optional<std::string> def) const {
    auto* n = node(k);
    if (!n) {
      if (!def) c_.fail(self_, key(k), "missing required value '" + key(k) + "'");
      return *def;
    }
    if (!n->is_string()) c_.fail(n, key(k), "'" + key(k) + "' must be a string, got " + type_name(*n));
    return n->value<std::string>().value();
  }
  std::string choice(const std::string& k, std::optional<std::string> def,
                     const std::vector<std::string>& options) const {
    std::string v = string(k, def);
    if (std::find(options.begin(), options.end(), v) == options.end()) {
      std::string near = nearest_key(v, options);
      c_.fail(node(k), key(k), "'" + key(k) + "' = \"" + v + "\" is not one of " + join(options) +
                                   (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }
    return v;
  }
  std::vector<std::string> strings(const std::string& k) const {
    std::vector<std::string> out;
    auto* n = node(k);
    if (!n) return out;
    auto* a = n->as_array();
    if (!a) c_.fail(n, key(k), "'" + key(k) + "' must be a list of strings, e.g. [\"a\", \"b\"]");
    for (auto& e : *a) {
      if (!e.is_string()) c_.fail(&e, key(k), "'" + key(k) + "' entries must be strings");
      out.push_back(e.value<std::string>().value());
    }
    return out;
  }
  std::vector<double> numbers(const std::string& k) const {
    std::vector<double> out;
    auto* n = node(k);
    if (!n) return out;
    auto* a = n->as_array();
    if (!a) c_.fail(n, key(k), "'" + key(k) + "' must be a list of numbers");
    for (auto& e : *a) {
      if (!e.is_number()) c_.fail(&e, key(k), "'" + key(k) + "' entries must be numbers");
      const double v = number_of(e);
      if (!std::isfinite(v)) c_.fail(&e, key(k), "'" + key(k) + "' entries must be finite numbers (got nan or inf)");
      out.push_back(v);
    }
    return out;
  }
  Vec2 vec2(const std::string& k, std::optional<Vec2> def, const char* unit) const {
    auto* n = node(k);
    if (!n) {
      if (!def) c_.fail(self_, key(k), "missing required value '" + key(k) + "' = [x, y] (" + unit + ")");
      return *def;
    }
    auto* a = n->as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      c_.fail(n, key(k), "'" + key(k) + "' must be a pair of numbers [x, y] (" + std::string(unit) + ")");
    const Vec2 v{number_of((*a)[0]), number_of((*a)[1])};
    if (!std::isfinite(v.x) || !std::isfinite(v.y))
      c_.fail(n, key(k), "'" + key(k) + "' must be finite numbers [x, y] (" + std::string(unit) + "), got nan or inf");
    return v;
  }
  [[noreturn]] void fail(const std::string& k, const std::string& msg) const {
    c_.fail(node(k) ? node(k) : self_, key(k), msg);
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (auto& e : v) s += (s.empty() ? "" : ", ") + e;
    return s;
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "a list";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

 private:
  const Ctx& c_;
  const toml::table* t_;
  std::string path_;
  const toml::node* self_;
};

const std::vector<std::string> kSections = {"scene",   "domain", "fluid",  "boundary", "inlet",
                                            "obstacle", "obstacles", "grains", "grain",  "gravity",
                                            "coupling", "output", "onset",  "analysis"};

// ---------------------------------------------------------------------------------------
// [SECTION] Overrides: --set section.key=value (value is TOML; bare words are strings)
// ---------------------------------------------------------------------------------------
void apply_override(toml::table& root, Ctx& ctx, const std::string& ov) {
  auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + ov, ov, "override must look like section.key=value (e.g. fluid.collision=bgk)");
  std::string path = ov.substr(0, eq), text = ov.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (parts.size() < 2 || parts.size() > 3)
    throw InputError("--set " + ov, path, "override key must be section.key or section.N.key, got '" + path + "'");
  if (std::find(kSections.begin(), kSections.end(), parts[0]) == kSections.end()) {
    std::string near = nearest_key(parts[0], kSections);
    throw InputError("--set " + ov, path, "unknown section '" + parts[0] + "'" +
                                             (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}};  // a bare word, e.g. fluid.collision=bgk
  }
  const toml::node& value = *parsed.get("v");
  auto set_in = [&](toml::table& t, const std::string& k) {
    t.insert_or_assign(k, value);
    ctx.origin[t.get(k)] = path + "=" + text;
  };
  toml::node* sec = root.get(parts[0]);
  const bool array_section = parts[0] == "inlet" || parts[0] == "obstacle" || parts[0] == "grain";
  if (array_section) {
    auto* arr = sec ? sec->as_array() : nullptr;
    if (arr)  // the file's entries may be anything (inlet = [1]): refused as the file check would
      for (auto& e : *arr)
        if (!e.is_table())
          throw InputError(ctx.where(&e), parts[0], "'" + parts[0] + "' entries must be tables [[" + parts[0] + "]]");
    if (!arr || arr->empty())
      throw InputError("--set " + ov, path, "the scene has no [[" + parts[0] + "]] entry to override");
    if (parts.size() == 3) {
      char* end = nullptr;
      long i = std::strtol(parts[1].c_str(), &end, 10);
      if (*end || i < 0 || std::size_t(i) >= arr->size())
        throw InputError("--set " + ov, path, "entry index '" + parts[1] + "' out of range (the scene has " +
                                                 std::to_string(arr->size()) + " [[" + parts[0] + "]] entries)");
      set_in(*(*arr)[std::size_t(i)].as_table(), parts[2]);
    } else {
      for (auto& e : *arr) set_in(*e.as_table(), parts[1]);
    }
    return;
  }
  if (parts.size() != 2) throw InputError("--set " + ov, path, "override key must be section.key");
  if (!sec) {
    root.insert(parts[0], toml::table{});
    sec = root.get(parts[0]);
    ctx.origin[sec] = path + "=" + text;
  }
  if (!sec->is_table()) throw InputError("--set " + ov, path, "'" + parts[0] + "' is not a table");
  set_in(*sec->as_table(), parts[1]);
}

Section section(const Ctx& c, const toml::table& root, const std::string& name) {
  auto* n = root.get(name);
  if (n && !n->is_table()) c.fail(n, name, "'" + name + "' must be a table [" + name + "]");
  return Section(c, n ? n->as_table() : nullptr, name, n);
}

std::vector<Section> array_of_tables(const Ctx& c, const toml::table& root, const std::string& name) {
  std::vector<Section> out;
  auto* n = root.get(name);
  if (!n) return out;
  auto* a = n->as_array();
  if (!a) c.fail(n, name, "'" + name + "' must be an array of tables [[" + name + "]]");
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto* t = (*a)[i].as_table();
    if (!t) c.fail(&(*a)[i], name, "'" + name + "' entries must be tables [[" + name + "]]");
    out.emplace_back(c, t, name + "[" + std::to_string(i) + "]", &(*a)[i]);
  }
  return out;
}

Side side_of(const std::string& s) {
  if (s == "left") return Side::Left;
  if (s == "right") return Side::Right;
  if (s == "bottom") return Side::Bottom;
  return Side::Top;
}
SideKind side_kind_of(const std::string& s) {
  if (s == "outlet") return SideKind::Outlet;
  if (s == "periodic") return SideKind::Periodic;
  return SideKind::Wall;
}

// Every floating-point value anywhere in the scene (file or --set) must be finite: TOML allows
// nan and inf, and a NaN compares false with every range bound, so it would pass them all.
// `where` is the nearest enclosing location known (a --set or file:line), for values inside a list.
void reject_non_finite(const Ctx& c, const toml::node& n, const std::string& path, std::string where) {
  if (c.origin.count(&n) || n.source().begin.line > 0) where = c.where(&n);
  if (auto* t = n.as_table()) {
    for (auto&& [k, v] : *t)
      reject_non_finite(c, v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()), where);
  } else if (auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) reject_non_finite(c, (*a)[i], path + "[" + std::to_string(i) + "]", where);
  } else if (auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get()))
      throw InputError(where, path, "'" + path + "' is not a finite number (nan or inf); give a finite value in SI units");
  }
}

// ---------------------------------------------------------------------------------------
// [SECTION] Sections
// ---------------------------------------------------------------------------------------
SceneSpec build_spec(const toml::table& root, const Ctx& c) {
  SceneSpec s;
  s.file = c.file;
  reject_non_finite(c, root, "", c.file);
  for (auto&& [k, v] : root) {
    std::string ks(k.str());
    if (std::find(kSections.begin(), kSections.end(), ks) == kSections.end()) {
      std::string near = nearest_key(ks, kSections);
      c.fail(&v, ks, "unknown section '" + ks + "'" +
                         (near.empty() ? "; valid sections: " + Section::join(kSections)
                                       : "; did you mean '" + near + "'?"));
    }
  }
  // [scene]
  auto sc = section(c, root, "scene");
  if (!sc.present()) c.fail(nullptr, "scene", "missing [scene] section (name, effects, duration)");
  sc.allow({"name", "effects", "duration", "seed"});
  s.name = sc.string("name", std::nullopt);
  if (s.name.empty() || s.name.find_first_of("/\\ ") != std::string::npos)
    sc.fail("name", "'scene.name' must be a non-empty word without spaces or slashes (it names the output folder)");
  auto eff = sc.strings("effects");
  if (!sc.has("effects")) sc.fail("effects", "missing required value 'scene.effects' (list of effects)");
  std::vector<std::string> valid(kEffectNames.begin(), kEffectNames.end());
  for (auto& e : eff) {
    Effect ef;
    if (!effect_from_name(e, ef)) {
      std::string near = nearest_key(e, valid);
      sc.fail("effects", "unknown effect \"" + e + "\" in 'scene.effects'" +
                             (near.empty() ? "; valid: " + Section::join(valid) : "; did you mean \"" + near + "\"?"));
    }
    s.effects.set(ef);
  }
  if (s.effects.empty()) sc.fail("effects", "'scene.effects' is empty: name at least one of " + Section::join(valid));
  for (auto& rule : effect_rules())
    if (s.effects.has(rule.effect))
      for (auto need : rule.needs)
        if (!s.effects.has(need))
          sc.fail("effects", "effect \"" + std::string(kEffectNames[int(rule.effect)]) + "\" needs \"" +
                                 std::string(kEffectNames[int(need)]) + "\" (" + rule.why + "); add it to scene.effects");
  s.duration = sc.positive("duration", std::nullopt, "s");
  s.seed = std::uint64_t(sc.integer("seed", 1, 0, INT64_MAX));

  const bool fluid = s.has(Effect::Fluid), grains = s.has(Effect::Grains);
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
  if (root.get("grains") && !grains && !s.has(Effect::Obstacles))
    c.fail(root.get("grains"), "grains", "block [grains] is given but the scene enables neither \"grains\" nor "
                                         "\"obstacles\"; add one to scene.effects or remove the block");
  forbid("grain", Effect::Grains);
  forbid("gravity", Effect::Gravity);
  if (root.get("coupling") && !s.has(Effect::Coupling) && !s.has(Effect::Obstacles))
    c.fail(root.get("coupling"), "coupling", "block [coupling] is given but the scene enables neither \"coupling\" "
                                             "nor \"obstacles\"; add one to scene.effects or remove the block");
  forbid("onset", Effect::Grains);

  // [domain]
  auto dm = section(c, root, "domain");
  if (!dm.present()) c.fail(nullptr, "domain", "missing [domain] section (size, dx)");
  dm.allow({"size", "dx"});
  Vec2 size = dm.vec2("size", std::nullopt, "m");
  if (size.x <= 0 || size.y <= 0) dm.fail("size", "'domain.size' must be positive [Lx, Ly] (m)");
  s.lx = size.x;
  s.ly = size.y;
  s.dx = dm.positive("dx", std::nullopt, "m");
  if (s.dx > std::min(s.lx, s.ly) / 4)
    dm.fail("dx", "'domain.dx' is larger than a quarter of the domain; refine it");

  // [fluid]
  auto fl = section(c, root, "fluid");
  if (fluid) {
    if (!fl.present()) c.fail(nullptr, "fluid", "effect \"fluid\" needs a [fluid] section");
    fl.allow({"density", "viscosity", "collision", "lattice_speed", "precision", "trt_magic", "s_e", "s_eps",
              "s_q", "mrt_magic_sq", "body_force", "initial_velocity"});
    auto& f = s.fluid;
    f.density = fl.positive("density", std::nullopt, "kg/m^3");
    f.viscosity = fl.positive("viscosity", std::nullopt, "m^2/s");
    auto col = fl.choice("collision", "mrt", {"bgk", "trt", "mrt"});
    f.collision = col == "bgk" ? Collision::Bgk : col == "trt" ? Collision::Trt : Collision::Mrt;
    f.lattice_speed = fl.positive("lattice_speed", std::nullopt, "m/s");
    f.precision = fl.choice("precision", "double", {"double", "float"}) == "float" ? Precision::Float
                                                                                  : Precision::Double;
    f.trt_magic = fl.number("trt_magic", 0.25, 0.0, HUGE_VAL, "", true);
    f.s_e = fl.number("s_e", 1.64, 0.0, 2.0, "", true);
    f.s_eps = fl.number("s_eps", 1.54, 0.0, 2.0, "", true);
    f.s_q = fl.number("s_q", 1.9, 0.0, 2.0, "", true);
    f.mrt_magic_sq = fl.boolean("mrt_magic_sq", false);
    f.body_force = fl.vec2("body_force", Vec2{}, "m/s^2");
    f.initial_velocity = fl.number("initial_velocity", 0.0, -HUGE_VAL, HUGE_VAL, "m/s");
  }

  // [boundary] and [[inlet]]
  auto bd = section(c, root, "boundary");
  if (bd.present() && !fluid && !grains) c.fail(bd.self(), "boundary", "[boundary] needs effect fluid or grains");
  bd.allow({"left", "right", "bottom", "top"});
  const std::vector<std::string> kinds = {"wall", "outlet", "periodic"};
  const char* side_names[4] = {"left", "right", "bottom", "top"};
  for (int i = 0; i < 4; ++i) s.sides[i] = side_kind_of(bd.choice(side_names[i], "wall", kinds));
  for (int axis = 0; axis < 2; ++axis) {
    bool a = s.sides[2 * axis] == SideKind::Periodic, b = s.sides[2 * axis + 1] == SideKind::Periodic;
    if (a != b)
      bd.fail(side_names[2 * axis], std::string("'boundary.") + side_names[2 * axis] + "' and 'boundary." +
                                        side_names[2 * axis + 1] + "' must both be \"periodic\" or neither");
  }
  for (auto& in : array_of_tables(c, root, "inlet")) {
    in.allow({"side", "center", "width", "profile", "velocity", "ramp", "ramp_start", "smooth_start"});
    InletSpec spec;
    auto side = in.choice("side", std::nullopt, {"left", "right", "bottom", "top"});
    spec.side = side_of(side);
    double len = (spec.side == Side::Top || spec.side == Side::Bottom) ? s.lx : s.ly;
    spec.center = in.number("center", len / 2, -HUGE_VAL, HUGE_VAL, "m");
    spec.width = in.positive("width", len, "m");
    spec.profile = in.choice("profile", "poiseuille", {"poiseuille", "uniform"}) == "uniform" ? Profile::Uniform
                                                                                             : Profile::Poiseuille;
    spec.velocity = in.number("velocity", std::nullopt, 0.0, HUGE_VAL, "m/s");
    spec.ramp = in.number("ramp", 0.0, -HUGE_VAL, HUGE_VAL, "m/s^2");
    spec.ramp_start = in.number("ramp_start", 0.0, 0.0, HUGE_VAL, "s");
    spec.smooth_start = in.number("smooth_start", 0.0, 0.0, HUGE_VAL, "s");
    const double eps = 1e-9 * len;
    if (spec.center - spec.width / 2 < -eps || spec.center + spec.width / 2 > len + eps) {
      std::ostringstream os;
      os << "inlet on side \"" << side << "\" spans [" << spec.center - spec.width / 2 << ", "
         << spec.center + spec.width / 2 << "] m, outside the side [0, " << len << "] m; move 'center' or shrink 'width'";
      in.fail(in.has("center") ? "center" : "width", os.str());
    }
    if (s.sides[int(spec.side)] != SideKind::Wall)
      in.fail("side", "an inlet is a segment of a wall: set boundary." + side + " = \"wall\"");
    s.inlets.push_back(spec);
  }

  // [[obstacle]] and [obstacles]
  for (auto& ob : array_of_tables(c, root, "obstacle")) {
    ob.allow({"center", "radius"});
    ObstacleSpec o{ob.vec2("center", std::nullopt, "m"), ob.positive("radius", std::nullopt, "m")};
    if (o.center.x - o.radius < 0 || o.center.x + o.radius > s.lx || o.center.y - o.radius < 0 ||
        o.center.y + o.radius > s.ly)
      ob.fail("center", "obstacle disk lies (partly) outside the domain [0, Lx] x [0, Ly]");
    if (o.radius < 2 * s.dx)
      ob.fail("radius", "obstacle radius " + std::to_string(o.radius) + " m is under 2 cells (dx = " +
                            std::to_string(s.dx) + " m); refine domain.dx");
    s.obstacles.push_back(o);
  }
  auto obs = section(c, root, "obstacles");
  obs.allow({"bed"});
  s.obstacle_bed = obs.string("bed", "");

  // [grains] and [[grain]]
  auto gr = section(c, root, "grains");
  auto& g = s.grains;
  if (gr.present() || s.has(Effect::Obstacles)) {
    gr.allow({"mean_diameter", "polydispersity", "bed_height", "density", "bed", "kn", "ks", "kt", "eta_n",
              "restitution", "friction", "rolling_friction", "rolling_viscosity", "hydraulic_radius_factor",
              "dt_safety", "settle_time", "contain_at_outlets"});
    g.mean_diameter = gr.number("mean_diameter", 0.0, 0.0, HUGE_VAL, "m");
    g.polydispersity = gr.number("polydispersity", 1.0, 1.0, 10.0, "");
    g.bed_height = gr.number("bed_height", 0.0, 0.0, HUGE_VAL, "m");
    g.density = gr.positive("density", 2650, "kg/m^3");
    g.bed_file = gr.string("bed", "");
    auto& ct = g.contact;
    ct.kn = gr.positive("kn", 1.1e5, "N/m per m depth");
    ct.ks = gr.number("ks", 1.1e5, 0.0, HUGE_VAL, "N s/m per m depth");
    ct.kt = gr.number("kt", 0.0, 0.0, HUGE_VAL, "N/m per m depth");
    if (gr.has("eta_n")) ct.eta_n = gr.number("eta_n", 0.0, 0.0, HUGE_VAL, "N s/m per m depth");
    // e >= 1e-4: below it the damping ratio for e (dem/contact_params) exceeds 50, far overdamped
    ct.restitution = gr.number("restitution", 0.5, 1e-4, 1.0, "");
    if (gr.has("eta_n") && gr.has("restitution"))
      gr.fail("eta_n", "give either 'grains.eta_n' or 'grains.restitution', not both");
    // Coulomb mu <= 1 (natural sands: 0.3-0.8). The tangential law is viscous (ks |v_t|) capped
    // at mu F_n; at the DEM step the viscous part alone is not stable (ks dt / m* >> 2 with the
    // paper's values), so the cap bounds a force that flips sign each step, and a larger cap puts
    // more energy in. Measured on erosion_onset.toml's generated bed: mu = 1 deposits and settles,
    // mu = 2 does not settle within 20 s, mu = 10 overlaps 0.5 R at once.
    ct.friction = gr.number("friction", 0.3, 0.0, HUGE_VAL, "");
    if (ct.friction > 1.0)
      gr.fail("friction", "'grains.friction' = " + std::to_string(ct.friction) +
                              " is above 1, where the DEM's capped viscous friction law is not stable (a generated bed "
                              "does not settle at 2 and blows up at 10); use grains.friction <= 1 (sands: 0.3-0.8)");
    for (const char* k : {"rolling_friction", "rolling_viscosity"})
      if (gr.has(k) && !s.has(Effect::RollingFriction))
        gr.fail(k, std::string("'grains.") + k + "' is given but the scene does not enable effect "
                                                 "\"rolling_friction\"; add it to scene.effects or remove the key");
    ct.rolling_friction = gr.number("rolling_friction", s.has(Effect::RollingFriction) ? 0.1 : 0.0, 0.0, 10.0, "");
    ct.rolling_viscosity = gr.number("rolling_viscosity", s.has(Effect::RollingFriction) ? 0.1 * ct.kn : 0.0,
                                     0.0, HUGE_VAL, "N m s per m depth");
    g.hydraulic_radius_factor = gr.number("hydraulic_radius_factor", 0.8, 0.0, 1.0, "", true);
    g.dt_safety = gr.number("dt_safety", 50, 5, 1e4, "steps per contact");
    g.settle_time = gr.number("settle_time", 0.0, 0.0, HUGE_VAL, "s");
    g.contain_at_outlets = gr.boolean("contain_at_outlets", true);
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
  std::vector<const toml::node*> grain_nodes;
  for (auto& ge : array_of_tables(c, root, "grain")) {
    ge.allow({"center", "radius", "velocity", "angular_velocity"});
    GrainSpec e;
    e.center = ge.vec2("center", std::nullopt, "m");
    e.radius = ge.positive("radius", std::nullopt, "m");
    e.velocity = ge.vec2("velocity", Vec2{}, "m/s");
    e.angular_velocity = ge.number("angular_velocity", 0.0, -HUGE_VAL, HUGE_VAL, "rad/s");
    if (e.center.x - e.radius < 0 || e.center.x + e.radius > s.lx || e.center.y - e.radius < 0 ||
        e.center.y + e.radius > s.ly)
      ge.fail("center", "grain lies (partly) outside the domain [0, " + std::to_string(s.lx) + "] x [0, " +
                            std::to_string(s.ly) + "] m");
    g.list.push_back(e);
    grain_nodes.push_back(ge.self());
  }
  {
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
  }
  if (grains && g.list.empty() && g.mean_diameter <= 0 && g.bed_file.empty())
    c.fail(gr.self(), "grains", "effect \"grains\" needs [[grain]] entries, [grains] bed = \"file\" or a generated "
                                "bed (grains.mean_diameter, polydispersity, bed_height)");
  if (fluid) {
    // dx against the smallest grain radius (contacts use R; the lattice sees factor * R)
    double rmin = HUGE_VAL;
    for (auto& e : g.list) rmin = std::min(rmin, e.radius);
    if (g.mean_diameter > 0) rmin = std::min(rmin, g.mean_diameter / (1 + g.polydispersity));
    if (rmin < HUGE_VAL && s.dx > rmin)
      dm.fail("dx", "'domain.dx' = " + std::to_string(s.dx) + " m is larger than the smallest grain radius " +
                        std::to_string(rmin) + " m; refine dx to at most " + std::to_string(rmin / 5) +
                        " m (5 cells per radius)");
  }

  // [gravity]
  auto gv = section(c, root, "gravity");
  gv.allow({"g"});
  if (s.has(Effect::Gravity)) s.gravity = gv.vec2("g", Vec2{0, -9.81}, "m/s^2");

  // [coupling]
  auto cp = section(c, root, "coupling");
  cp.allow({"wall", "max_subcycles", "max_cell_fraction"});
  s.coupling.wall = cp.choice("wall", "bouzidi", {"bouzidi", "simple"}) == "simple" ? WallScheme::Simple
                                                                                    : WallScheme::Bouzidi;
  s.coupling.max_subcycles = int(cp.integer("max_subcycles", 2, 1, 1000));
  s.coupling.max_cell_fraction = cp.number("max_cell_fraction", 0.5, 0.0, 1.0, "", true);

  // [output]
  auto out = section(c, root, "output");
  out.allow({"every", "fields", "frames", "series", "snapshots", "vtk", "frame_width", "frame_height", "arrows",
             "track", "grain_colour", "theme"});
  auto& o = s.output;
  o.every = out.number("every", 0.0, 0.0, HUGE_VAL, "s");
  o.fields = out.strings("fields");
  o.frames = out.strings("frames");
  o.series = out.strings("series");
  o.snapshots = out.boolean("snapshots", false);
  o.vtk = out.boolean("vtk", false);
  o.arrows = out.boolean("arrows", false);
  o.frame_width = int(out.integer("frame_width", 1024, 64, 8192));
  o.frame_height = int(out.integer("frame_height", 768, 64, 8192));
  for (double id : out.numbers("track")) {
    if (!(id >= 0 && id < 4294967295.0 && id == std::floor(id)))
      out.fail("track", "'output.track' entries must be grain ids (integers >= 0), got " + std::to_string(id));
    o.track.push_back(std::uint32_t(id));
  }
  o.grain_colour = out.choice("grain_colour", "displacement", {"displacement", "speed", "hydraulic_force", "none"});
  o.theme = out.choice("theme", "dark", {"dark", "light"});
  std::vector<std::string> field_names(kFieldNames.begin(), kFieldNames.end());
  std::vector<std::string> frame_names = field_names;
  frame_names.emplace_back(kHotSpotsFrame);
  for (auto* list : {&o.fields, &o.frames}) {
    const auto& names = list == &o.fields ? field_names : frame_names;
    for (auto& f : *list)
      if (std::find(names.begin(), names.end(), f) == names.end()) {
        std::string near = nearest_key(f, names);
        out.fail(list == &o.fields ? "fields" : "frames",
                 "unknown field \"" + f + "\"; valid: " + Section::join(names) +
                     (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
      }
  }
  if ((!o.fields.empty() || !o.frames.empty()) && !fluid)
    out.fail(o.fields.empty() ? "frames" : "fields", "fluid fields need effect \"fluid\"");
  const std::vector<std::string> series_names = {"centreline", "profiles", "halfwidth", "energy", "trajectories",
                                                 "surface", "grains", "mass", "inlet"};
  for (auto& sn : o.series)
    if (std::find(series_names.begin(), series_names.end(), sn) == series_names.end()) {
      std::string near = nearest_key(sn, series_names);
      out.fail("series", "unknown series \"" + sn + "\"; valid: " + Section::join(series_names) +
                             (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }

  // [onset]
  auto on = section(c, root, "onset");
  on.allow({"threshold", "stop_at_onset", "record", "candidates", "edge_margin"});
  s.onset.candidates = on.choice("candidates", "surface", {"surface", "all"});
  s.onset.threshold = on.number("threshold", 0.1, 0.0, 10.0, "of the grain diameter", true);
  s.onset.stop_at_onset = on.boolean("stop_at_onset", false);
  s.onset.record = int(on.integer("record", 5, 1, 1000));
  if (on.has("edge_margin")) s.onset.edge_margin = on.number("edge_margin", 0.0, 0.0, HUGE_VAL, "m");

  // [analysis]
  auto an = section(c, root, "analysis");
  an.allow({"kind", "jet_height", "prominence", "profile_heights", "fit_from", "fit_to", "steady_tolerance",
            "steady_window"});
  s.analysis.kind = an.choice("kind", "", {"", "free_jet", "impinging_jet"});
  s.analysis.jet_height = an.number("jet_height", 0.0, 0.0, HUGE_VAL, "m");
  s.analysis.prominence = an.number("prominence", 0.25, 0.0, 10.0, "of D_mean");
  s.analysis.profile_heights = an.numbers("profile_heights");
  s.analysis.fit_from = an.number("fit_from", 0.0, 0.0, HUGE_VAL, "m");
  s.analysis.fit_to = an.number("fit_to", 0.0, 0.0, HUGE_VAL, "m");
  s.analysis.steady_tolerance = an.number("steady_tolerance", 0.0, 0.0, 1.0, "relative");
  s.analysis.steady_window = an.number("steady_window", 0.0, 0.0, HUGE_VAL, "s");
  if (s.analysis.steady_tolerance > 0 && s.analysis.steady_window <= 0)
    an.fail("steady_window", "analysis.steady_tolerance needs analysis.steady_window > 0 (s)");
  if (!s.analysis.kind.empty() && (!fluid || s.inlets.empty()))
    an.fail("kind", "jet analysis needs effect \"fluid\" and an [[inlet]]");
  return s;
}

}  // namespace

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
  for (auto& ov : overrides) apply_override(root, ctx, ov);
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
