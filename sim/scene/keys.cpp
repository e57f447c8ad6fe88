// The scene-key table (keys.hpp): every key of the scene format, in the order the parser reads
// it (a key's dynamic default or check may use the keys above it).
#include "sim/scene/keys.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "sim/scene/parse.hpp"
#include "sim/view.hpp"  // kFieldNames, kHotSpotsFrame: the field list render/ uses too

namespace je::scene {
namespace {

// ---- SceneSpec member <-> Value -----------------------------------------------------------
template <class T>
void assign(T& dst, const Value& v) {
  if constexpr (std::is_enum_v<T>) dst = static_cast<T>(std::get<Pick>(v).index);
  else if constexpr (std::is_same_v<T, bool>) dst = std::get<bool>(v);
  else if constexpr (std::is_integral_v<T>) dst = static_cast<T>(std::get<std::int64_t>(v));
  else if constexpr (std::is_same_v<T, std::optional<double>>) dst = std::get<double>(v);
  else if constexpr (std::is_same_v<T, std::string>)  // a string key, or a choice kept as its name
    dst = std::holds_alternative<Pick>(v) ? std::get<Pick>(v).name : std::get<std::string>(v);
  else dst = std::get<T>(v);
}
template <class T>
std::optional<Value> to_value(const T& v) {
  if constexpr (std::is_enum_v<T>) return Value(Pick{static_cast<int>(v), ""});
  else if constexpr (std::is_same_v<T, bool>) return Value(v);
  else if constexpr (std::is_integral_v<T>) return Value(static_cast<std::int64_t>(v));
  else if constexpr (std::is_same_v<T, std::optional<double>>) return v ? std::optional<Value>(*v) : std::nullopt;
  else return Value(v);
}
struct Access {
  Setter set;
  Getter get;
};
// Setter and getter of one SceneSpec member; `s` is the spec, `i` the [[entry]] index.
#define JE_FIELD(expr)                                                                             \
  Access {                                                                                         \
    [](SceneSpec& s, [[maybe_unused]] std::size_t i, const Value& v) { assign(expr, v); },         \
        [](const SceneSpec& s, [[maybe_unused]] std::size_t i) { return to_value(expr); }          \
  }

// Builder: K(section, name, type, unit, doc, access).required().range(...)...
struct K {
  Key k;
  K(const char* sec, const char* name, KeyType t, const char* unit, const char* doc, Access a) {
    k.section = sec;
    k.name = name;
    k.type = t;
    k.unit = unit;
    k.doc = doc;
    k.set = a.set;
    k.get = a.get;
  }
  K&& required() && { k.presence = Presence::Required; return std::move(*this); }
  K&& optional() && { k.presence = Presence::Optional; return std::move(*this); }
  K&& def(Value v) && { k.def = std::move(v); return std::move(*this); }
  K&& dyn(DefaultFn f, const char* doc) && { k.dyn_def = f; k.default_doc = doc; return std::move(*this); }
  K&& range(double lo, double hi, bool lo_open = false) && { k.lo = lo; k.hi = hi; k.lo_open = lo_open; return std::move(*this); }
  K&& positive() && { return std::move(*this).range(0.0, HUGE_VAL, true); }
  K&& choices(std::vector<std::string> c) && { k.choices = std::move(c); return std::move(*this); }
  K&& check(CheckFn f) && { k.check = f; return std::move(*this); }
  K&& getter(Getter g) && { k.get = g; return std::move(*this); }
  operator Key() && { return std::move(k); }
};

using T = KeyType;
constexpr double kInf = HUGE_VAL;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}
std::string unknown_name(const char* what, const std::string& n, const std::vector<std::string>& valid,
                         const char* in = "") {
  const std::string near = nearest_key(n, valid);
  return std::string("unknown ") + what + " \"" + n + "\"" + in +
         (near.empty() ? "; valid: " + join(valid) : "; valid: " + join(valid) + "; did you mean \"" + near + "\"?");
}
std::vector<std::string> field_names() { return {kFieldNames.begin(), kFieldNames.end()}; }
std::vector<std::string> frame_names() {
  auto v = field_names();
  v.emplace_back(kHotSpotsFrame);
  return v;
}
const std::vector<std::string> kSeriesNames = {"centreline", "profiles", "halfwidth", "energy", "trajectories",
                                               "surface",    "grains",   "mass",      "inlet"};
std::string names_in(const Value& v, const std::vector<std::string>& valid, const char* what) {
  for (auto& n : std::get<std::vector<std::string>>(v))
    if (std::find(valid.begin(), valid.end(), n) == valid.end()) return unknown_name(what, n, valid);
  return "";
}

// ---- checks beyond type and range ----------------------------------------------------------
std::string check_name(const SceneSpec&, const Value& v) {
  const auto& n = std::get<std::string>(v);
  if (n.empty() || n.find_first_of("/\\ ") != std::string::npos)
    return "'scene.name' must be a non-empty word without spaces or slashes (it names the output folder)";
  return "";
}
std::string check_effects(const SceneSpec&, const Value& v) {
  const std::vector<std::string> valid(kEffectNames.begin(), kEffectNames.end());
  EffectSet set;
  for (auto& e : std::get<std::vector<std::string>>(v)) {
    Effect ef;
    if (!effect_from_name(e, ef)) {
      std::string near = nearest_key(e, valid);
      return "unknown effect \"" + e + "\" in 'scene.effects'" +
             (near.empty() ? "; valid: " + join(valid) : "; did you mean \"" + near + "\"?");
    }
    set.set(ef);
  }
  if (set.empty()) return "'scene.effects' is empty: name at least one of " + join(valid);
  for (auto& rule : effect_rules())
    if (set.has(rule.effect))
      for (auto need : rule.needs)
        if (!set.has(need))
          return "effect \"" + std::string(kEffectNames[int(rule.effect)]) + "\" needs \"" +
                 std::string(kEffectNames[int(need)]) + "\" (" + rule.why + "); add it to scene.effects";
  return "";
}
void set_effects(SceneSpec& s, std::size_t, const Value& v) {
  s.effects = EffectSet{};
  for (auto& e : std::get<std::vector<std::string>>(v)) {
    Effect ef;
    if (effect_from_name(e, ef)) s.effects.set(ef);
  }
}
std::optional<Value> get_effects(const SceneSpec& s, std::size_t) { return Value(s.effects.names()); }
std::string check_size(const SceneSpec&, const Value& v) {
  const Vec2 p = std::get<Vec2>(v);
  return p.x <= 0 || p.y <= 0 ? "'domain.size' must be positive [Lx, Ly] (m)" : "";
}
std::string check_dx(const SceneSpec& s, const Value& v) {
  return std::get<double>(v) > std::min(s.lx, s.ly) / 4 ? "'domain.dx' is larger than a quarter of the domain; refine it"
                                                        : "";
}
double side_length(const SceneSpec& s, std::size_t i) {
  const Side sd = s.inlets[i].side;
  return sd == Side::Top || sd == Side::Bottom ? s.lx : s.ly;
}
std::string check_friction(const SceneSpec&, const Value& v) {
  // Coulomb mu <= 1 (natural sands: 0.3-0.8). The tangential law is viscous (ks |v_t|) capped
  // at mu F_n; at the DEM step the viscous part alone is not stable (ks dt / m* >> 2 with the
  // paper's values), so the cap bounds a force that flips sign each step, and a larger cap puts
  // more energy in. Measured on erosion_onset.toml's generated bed: mu = 1 deposits and settles,
  // mu = 2 does not settle within 20 s, mu = 10 overlaps 0.5 R at once.
  const double mu = std::get<double>(v);
  if (mu <= 1.0) return "";
  return "'grains.friction' = " + std::to_string(mu) +
         " is above 1, where the DEM's capped viscous friction law is not stable (a generated bed "
         "does not settle at 2 and blows up at 10); use grains.friction <= 1 (sands: 0.3-0.8)";
}
std::string check_track(const SceneSpec&, const Value& v) {
  for (double id : std::get<std::vector<double>>(v))
    if (!(id >= 0 && id < 4294967295.0 && id == std::floor(id)))
      return "'output.track' entries must be grain ids (integers >= 0), got " + std::to_string(id);
  return "";
}
std::string check_fields(const SceneSpec&, const Value& v) { return names_in(v, field_names(), "field"); }
std::string check_frames(const SceneSpec&, const Value& v) { return names_in(v, frame_names(), "field"); }
std::string check_series(const SceneSpec&, const Value& v) { return names_in(v, kSeriesNames, "series"); }
bool rolling(const SceneSpec& s) { return s.has(Effect::RollingFriction); }

std::vector<Key> build_table() {
  const std::vector<std::string> side_kinds = {"wall", "outlet", "periodic"};
  return {
      // [scene]
      K("scene", "name", T::String, "", "names the output folder out/NAME", JE_FIELD(s.name)).required().check(check_name),
      K("scene", "effects", T::Strings, "list of effects", "what the scene simulates, from fluid, obstacles, grains, gravity, rolling_friction, coupling",
        Access{set_effects, get_effects}).required().check(check_effects),
      K("scene", "duration", T::Number, "s", "simulated time", JE_FIELD(s.duration)).required().positive(),
      K("scene", "seed", T::Integer, "", "random seed (bed generation)", JE_FIELD(s.seed)).def(std::int64_t{1}).range(0, double(INT64_MAX)),
      // [domain]
      K("domain", "size", T::Vec2, "m", "[Lx, Ly]; snapped to whole cells (noted by `check`)",
        Access{[](SceneSpec& s, std::size_t, const Value& v) { s.lx = std::get<Vec2>(v).x; s.ly = std::get<Vec2>(v).y; },
               [](const SceneSpec& s, std::size_t) { return std::optional<Value>(Vec2{s.lx, s.ly}); }})
          .required().check(check_size),
      K("domain", "dx", T::Number, "m", "lattice cell size", JE_FIELD(s.dx)).required().positive().check(check_dx),
      // [fluid]
      K("fluid", "density", T::Number, "kg/m^3", "fluid density", JE_FIELD(s.fluid.density)).required().positive(),
      K("fluid", "viscosity", T::Number, "m^2/s", "kinematic viscosity", JE_FIELD(s.fluid.viscosity)).required().positive(),
      K("fluid", "collision", T::Choice, "", "collision operator", JE_FIELD(s.fluid.collision)).def(std::string("mrt")).choices({"bgk", "trt", "mrt"}),
      K("fluid", "lattice_speed", T::Number, "m/s", "dt = dx / lattice_speed; sets the lattice Mach number", JE_FIELD(s.fluid.lattice_speed)).required().positive(),
      K("fluid", "precision", T::Choice, "", "population storage", JE_FIELD(s.fluid.precision)).def(std::string("double")).choices({"double", "float"}),
      K("fluid", "trt_magic", T::Number, "", "TRT magic parameter Lambda", JE_FIELD(s.fluid.trt_magic)).def(0.25).positive(),
      K("fluid", "s_e", T::Number, "", "MRT energy relaxation rate", JE_FIELD(s.fluid.s_e)).def(1.64).range(0, 2, true),
      K("fluid", "s_eps", T::Number, "", "MRT energy-square relaxation rate", JE_FIELD(s.fluid.s_eps)).def(1.54).range(0, 2, true),
      K("fluid", "s_q", T::Number, "", "MRT heat-flux relaxation rate", JE_FIELD(s.fluid.s_q)).def(1.9).range(0, 2, true),
      K("fluid", "mrt_magic_sq", T::Boolean, "", "s_q from s_nu, 8(2 - s_nu)/(8 - s_nu) (magic Lambda = 3/16), instead of fluid.s_q", JE_FIELD(s.fluid.mrt_magic_sq)).def(false),
      K("fluid", "body_force", T::Vec2, "m/s^2", "uniform acceleration of the fluid (Guo forcing)", JE_FIELD(s.fluid.body_force)).def(Vec2{}),
      K("fluid", "initial_velocity", T::Number, "m/s", "uniform x velocity at t = 0", JE_FIELD(s.fluid.initial_velocity)).def(0.0),
      // [boundary]
      K("boundary", "left", T::Choice, "", "side x = 0", JE_FIELD(s.sides[0])).def(std::string("wall")).choices(side_kinds),
      K("boundary", "right", T::Choice, "", "side x = Lx", JE_FIELD(s.sides[1])).def(std::string("wall")).choices(side_kinds),
      K("boundary", "bottom", T::Choice, "", "side y = 0", JE_FIELD(s.sides[2])).def(std::string("wall")).choices(side_kinds),
      K("boundary", "top", T::Choice, "", "side y = Ly", JE_FIELD(s.sides[3])).def(std::string("wall")).choices(side_kinds),
      K("boundary", "outlet_pressure_relaxation", T::Number, "per LBM step", "pins each outlet's pressure level to the reference (0: floats, 1: fixed-pressure outlet)", JE_FIELD(s.outlet_pressure_relaxation)).def(0.005).range(0, 1),
      // [[inlet]]
      K("inlet", "side", T::Choice, "", "the wall the nozzle sits in", JE_FIELD(s.inlets[i].side)).required().choices({"left", "right", "bottom", "top"}),
      K("inlet", "center", T::Number, "m", "centre along the side (x for top/bottom, y for left/right)", JE_FIELD(s.inlets[i].center))
          .dyn([](const SceneSpec& s, std::size_t i) { return Value(side_length(s, i) / 2); }, "middle of the side"),
      K("inlet", "width", T::Number, "m", "nozzle width", JE_FIELD(s.inlets[i].width))
          .dyn([](const SceneSpec& s, std::size_t i) { return Value(side_length(s, i)); }, "the whole side").positive(),
      K("inlet", "profile", T::Choice, "", "velocity profile across the nozzle", JE_FIELD(s.inlets[i].profile)).def(std::string("poiseuille")).choices({"poiseuille", "uniform"}),
      K("inlet", "velocity", T::Number, "m/s", "peak velocity into the domain", JE_FIELD(s.inlets[i].velocity)).required().range(0, kInf),
      K("inlet", "ramp", T::Number, "m/s^2", "linear ramp of the peak velocity after ramp_start", JE_FIELD(s.inlets[i].ramp)).def(0.0),
      K("inlet", "ramp_start", T::Number, "s", "start of the ramp", JE_FIELD(s.inlets[i].ramp_start)).def(0.0).range(0, kInf),
      K("inlet", "smooth_start", T::Number, "s", "time constant of the smooth start (0 = off)", JE_FIELD(s.inlets[i].smooth_start)).def(0.0).range(0, kInf),
      // [[obstacle]] and [obstacles]
      K("obstacle", "center", T::Vec2, "m", "centre of a fixed disk", JE_FIELD(s.obstacles[i].center)).required(),
      K("obstacle", "radius", T::Number, "m", "radius of the fixed disk", JE_FIELD(s.obstacles[i].radius)).required().positive(),
      K("obstacles", "bed", T::String, "", "fixed bed from a bed file (path relative to the scene)", JE_FIELD(s.obstacle_bed)).def(std::string()),
      // [grains]
      K("grains", "mean_diameter", T::Number, "m", "generated bed: mean diameter (0 = no generated bed)", JE_FIELD(s.grains.mean_diameter)).def(0.0).range(0, kInf),
      K("grains", "polydispersity", T::Number, "", "generated bed: Dmax/Dmin", JE_FIELD(s.grains.polydispersity)).def(1.0).range(1, 10),
      K("grains", "bed_height", T::Number, "m", "generated bed: height (>= D_max; the domain must be >= 4 D_max wide)", JE_FIELD(s.grains.bed_height)).def(0.0).range(0, kInf),
      K("grains", "density", T::Number, "kg/m^3", "grain density (lighter than the fluid is warned)", JE_FIELD(s.grains.density)).def(2650.0).positive(),
      K("grains", "bed", T::String, "", "moving grains from a bed file (path relative to the scene)", JE_FIELD(s.grains.bed_file)).def(std::string()),
      K("grains", "kn", T::Number, "N/m per m depth", "normal contact stiffness (too soft for the bed's weight is refused with the value to use)", JE_FIELD(s.grains.contact.kn)).def(1.1e5).positive(),
      K("grains", "ks", T::Number, "N s/m per m depth", "tangential coefficient: viscous (N s/m per m) or, with tangential = spring, a stiffness (N/m per m)", JE_FIELD(s.grains.contact.ks)).def(1.1e5).range(0, kInf),
      K("grains", "kt", T::Number, "N/m per m depth", "tangential spring (0 = pure viscous law)", JE_FIELD(s.grains.contact.kt)).def(0.0).range(0, kInf),
      K("grains", "tangential", T::Choice, "", "reading of ks: viscous_regularised (N s/m, the paper's) or spring (N/m, Cundall-Strack); docs/contact_law.md", JE_FIELD(s.grains.contact.tangential)).def(std::string("viscous_regularised")).choices({"viscous_regularised", "spring"}),
      K("grains", "eta_n", T::Number, "N s/m per m depth", "normal damping (instead of restitution)", JE_FIELD(s.grains.contact.eta_n)).optional().range(0, kInf).dyn(nullptr, "not set: restitution is used"),
      // e >= 1e-4: below it the damping ratio for e (dem/contact_params) exceeds 50, far overdamped
      K("grains", "restitution", T::Number, "", "normal restitution, used when eta_n is not given", JE_FIELD(s.grains.contact.restitution))
          .def(0.5).range(1e-4, 1)
          .getter([](const SceneSpec& s, std::size_t) {
            return s.grains.contact.eta_n ? std::nullopt : std::optional<Value>(s.grains.contact.restitution);
          }),
      K("grains", "friction", T::Number, "", "Coulomb friction coefficient mu (at most 1)", JE_FIELD(s.grains.contact.friction)).def(0.3).range(0, kInf).check(check_friction),
      K("grains", "rolling_friction", T::Number, "", "rolling friction mu_omega (effect rolling_friction)", JE_FIELD(s.grains.contact.rolling_friction))
          .dyn([](const SceneSpec& s, std::size_t) { return Value(rolling(s) ? 0.1 : 0.0); }, "0.1 with effect rolling_friction, else 0")
          .range(0, 10)
          .getter([](const SceneSpec& s, std::size_t) { return rolling(s) ? std::optional<Value>(s.grains.contact.rolling_friction) : std::nullopt; }),
      K("grains", "rolling_viscosity", T::Number, "N m s per m depth", "rolling viscosity k_omega (effect rolling_friction)", JE_FIELD(s.grains.contact.rolling_viscosity))
          .dyn([](const SceneSpec& s, std::size_t) { return Value(rolling(s) ? 0.1 * s.grains.contact.kn : 0.0); }, "0.1 kn with effect rolling_friction, else 0")
          .range(0, kInf)
          .getter([](const SceneSpec& s, std::size_t) { return rolling(s) ? std::optional<Value>(s.grains.contact.rolling_viscosity) : std::nullopt; }),
      K("grains", "viscous_cap", T::Number, "", "fraction of the one-step cap on the viscous shear and rolling terms, in the run (1: the releases so far, grains with 3+ contacts jitter; 0.25: stable, a bed deposited at 1 then rests; docs/contact_law.md)", JE_FIELD(s.grains.contact.viscous_cap)).def(1.0).range(0, 1, true),
      K("grains", "hydraulic_radius_factor", T::Number, "", "radius the fluid sees / contact radius", JE_FIELD(s.grains.hydraulic_radius_factor)).def(0.8).range(0, 1, true),
      K("grains", "dt_safety", T::Number, "steps per contact", "DEM steps per contact duration", JE_FIELD(s.grains.dt_safety)).def(50.0).range(5, 1e4),
      K("grains", "settle_time", T::Number, "s", "grains-only settling before the fluid starts", JE_FIELD(s.grains.settle_time)).def(0.0).range(0, kInf),
      K("grains", "deposition_damping", T::Number, "", "Cundall local damping while a generated bed is deposited (bed preparation only, for fine beds whose last grains keep moving; 0: none)", JE_FIELD(s.grains.deposition_damping)).def(0.0).range(0, 0.95),
      K("grains", "deposition_viscous_cap", T::Number, "", "viscous_cap while a generated bed is deposited (its law has a tangential spring: 0.25 settles a 1 mm bed ~10x sooner; 1: the beds so far)", JE_FIELD(s.grains.deposition_viscous_cap)).def(1.0).range(0, 1, true),
      K("grains", "contain_at_outlets", T::Boolean, "", "an outlet side holds the grains like the rig's mould while the fluid leaves", JE_FIELD(s.grains.contain_at_outlets)).def(true),
      // [[grain]]
      K("grain", "center", T::Vec2, "m", "centre of an explicit moving grain; two grains may overlap by at most 0.1 of the smaller radius", JE_FIELD(s.grains.list[i].center)).required(),
      K("grain", "radius", T::Number, "m", "its radius", JE_FIELD(s.grains.list[i].radius)).required().positive(),
      K("grain", "velocity", T::Vec2, "m/s", "initial velocity", JE_FIELD(s.grains.list[i].velocity)).def(Vec2{}),
      K("grain", "angular_velocity", T::Number, "rad/s", "initial angular velocity", JE_FIELD(s.grains.list[i].angular_velocity)).def(0.0),
      // [gravity]
      K("gravity", "g", T::Vec2, "m/s^2", "gravity on the grains", JE_FIELD(s.gravity)).def(Vec2{0, -9.81}),
      // [coupling]
      K("coupling", "wall", T::Choice, "", "moving-wall scheme on grain surfaces", JE_FIELD(s.coupling.wall)).def(std::string("bouzidi")).choices({"bouzidi", "simple"}),
      K("coupling", "max_subcycles", T::Integer, "", "cap on DEM sub-steps per LBM step", JE_FIELD(s.coupling.max_subcycles)).def(std::int64_t{2}).range(1, 1000),
      K("coupling", "max_cell_fraction", T::Number, "", "guard: grain displacement per LBM step / dx", JE_FIELD(s.coupling.max_cell_fraction)).def(0.5).range(0, 1, true),
      K("coupling", "relink_tolerance", T::Number, "", "a moving grain's wall fractions are recomputed once it moved this many cells (0: every step)", JE_FIELD(s.coupling.relink_tolerance)).def(1e-3).range(0, 0.5),
      // [output]
      K("output", "every", T::Number, "s", "output interval (0 = only at the end)", JE_FIELD(s.output.every)).def(0.0).range(0, kInf),
      K("output", "fields", T::Strings, "", "derived fields to compute: speed, pressure, vorticity, shear, ux, uy", JE_FIELD(s.output.fields)).def(std::vector<std::string>{}).check(check_fields),
      K("output", "frames", T::Strings, "", "fields to render as PNG frames, and hot_spots (each surface grain filled with its hydraulic force)", JE_FIELD(s.output.frames)).def(std::vector<std::string>{}).check(check_frames),
      K("output", "series", T::Strings, "", "named series: centreline profiles halfwidth energy trajectories surface grains mass inlet", JE_FIELD(s.output.series))
          .def(std::vector<std::string>{}).check(check_series),
      K("output", "snapshots", T::Boolean, "", "write state snapshots", JE_FIELD(s.output.snapshots)).def(false),
      K("output", "vtk", T::Boolean, "", "write VTK files", JE_FIELD(s.output.vtk)).def(false),
      K("output", "frame_width", T::Integer, "px", "maximum frame width (frames are cropped to their content)", JE_FIELD(s.output.frame_width)).def(std::int64_t{1024}).range(64, 8192),
      K("output", "frame_height", T::Integer, "px", "maximum frame height", JE_FIELD(s.output.frame_height)).def(std::int64_t{768}).range(64, 8192),
      K("output", "arrows", T::Boolean, "", "velocity arrows on frames", JE_FIELD(s.output.arrows)).def(false),
      K("output", "track", T::Numbers, "", "grain ids for trajectories (empty: all if <= 20)",
        Access{[](SceneSpec& s, std::size_t, const Value& v) {
                 s.output.track.clear();
                 for (double id : std::get<std::vector<double>>(v)) s.output.track.push_back(std::uint32_t(id));
               },
               [](const SceneSpec& s, std::size_t) {
                 return std::optional<Value>(std::vector<double>(s.output.track.begin(), s.output.track.end()));
               }})
          .def(std::vector<double>{}).check(check_track),
      K("output", "grain_colour", T::Choice, "", "grain colour on frames, on one scale for the whole run", JE_FIELD(s.output.grain_colour))
          .def(std::string("displacement")).choices({"displacement", "speed", "hydraulic_force", "none"}),
      K("output", "theme", T::Choice, "", "dark (screen) or light (print)", JE_FIELD(s.output.theme)).def(std::string("dark")).choices({"dark", "light"}),
      // [onset]
      K("onset", "threshold", T::Number, "of the grain diameter", "displacement counted as moved", JE_FIELD(s.onset.threshold)).def(0.1).range(0, 10, true),
      K("onset", "stop_at_onset", T::Boolean, "", "end the run at the first mover", JE_FIELD(s.onset.stop_at_onset)).def(false),
      K("onset", "record", T::Integer, "", "number of first movers recorded", JE_FIELD(s.onset.record)).def(std::int64_t{5}).range(1, 1000),
      K("onset", "candidates", T::Choice, "", "surface: exposed grains only; all", JE_FIELD(s.onset.candidates)).def(std::string("surface")).choices({"surface", "all"}),
      K("onset", "edge_margin", T::Number, "m", "no candidates this close to the left/right sides", JE_FIELD(s.onset.edge_margin))
          .optional().range(0, kInf).dyn(nullptr, "one mean grain diameter")
          .getter([](const SceneSpec& s, std::size_t) { return s.onset.edge_margin >= 0 ? std::optional<Value>(s.onset.edge_margin) : std::nullopt; }),
      // [analysis]
      K("analysis", "kind", T::Choice, "", "jet analysis", JE_FIELD(s.analysis.kind)).def(std::string()).choices({"", "free_jet", "impinging_jet"}),
      K("analysis", "jet_height", T::Number, "m", "nozzle height H above the surface (impinging)", JE_FIELD(s.analysis.jet_height)).def(0.0).range(0, kInf),
      K("analysis", "prominence", T::Number, "of D_mean", "height above the local mean surface that marks a prominent grain", JE_FIELD(s.analysis.prominence)).def(0.25).range(0, 10),
      K("analysis", "profile_heights", T::Numbers, "m", "heights below the nozzle for jet profiles", JE_FIELD(s.analysis.profile_heights)).def(std::vector<double>{}),
      K("analysis", "fit_from", T::Number, "m", "self-similar fit range start (0 = automatic)", JE_FIELD(s.analysis.fit_from)).def(0.0).range(0, kInf),
      K("analysis", "fit_to", T::Number, "m", "self-similar fit range end (0 = automatic)", JE_FIELD(s.analysis.fit_to)).def(0.0).range(0, kInf),
      K("analysis", "steady_tolerance", T::Number, "relative", "stop a fluid run once the watched quantity (drag on the obstacles, or the mean speed on the jet axis) changes by less than this over steady_window (0 = off)", JE_FIELD(s.analysis.steady_tolerance)).def(0.0).range(0, 1),
      K("analysis", "steady_window", T::Number, "s", "window of the steady-state stop", JE_FIELD(s.analysis.steady_window)).def(0.0).range(0, kInf),
  };
}
#undef JE_FIELD

}  // namespace

const std::vector<Key>& key_table() {
  static const std::vector<Key> t = build_table();
  return t;
}

const std::vector<SectionInfo>& section_table() {
  static const std::vector<SectionInfo> t = {
      {"scene", false, "required", "name, effects, duration"},
      {"domain", false, "required", "the rectangle and the cell size"},
      {"fluid", false, "with effect fluid, required there", "the fluid and the lattice Boltzmann model"},
      {"boundary", false, "with effect fluid or grains", "the four sides: wall, outlet or periodic"},
      {"inlet", true, "with effect fluid", "a nozzle: a segment of a wall side"},
      {"obstacle", true, "with effect obstacles", "a fixed disk"},
      {"obstacles", false, "with effect obstacles", "a fixed bed from a file"},
      {"grains", false, "with effect grains or obstacles", "bed generation and the contact law"},
      {"grain", true, "with effect grains", "an explicit moving grain"},
      {"gravity", false, "with effect gravity", "gravity (grains only)"},
      {"coupling", false, "with effect coupling or obstacles", "fluid-grain coupling"},
      {"output", false, "optional", "what the run writes"},
      {"onset", false, "with effect grains", "first-motion detection"},
      {"analysis", false, "optional", "jet analysis and the steady-state stop"},
  };
  return t;
}

std::vector<std::string> section_names() {
  std::vector<std::string> v;
  for (auto& s : section_table()) v.emplace_back(s.name);
  return v;
}

std::vector<std::string> keys_of(const std::string& section) {
  std::vector<std::string> v;
  for (auto& k : key_table())
    if (section == k.section) v.emplace_back(k.name);
  return v;
}

const Key* find_key(const std::string& section, const std::string& name) {
  for (auto& k : key_table())
    if (section == k.section && name == k.name) return &k;
  return nullptr;
}

bool section_allowed(const SceneSpec& s, const std::string& sec) {
  const bool fluid = s.has(Effect::Fluid), grains = s.has(Effect::Grains), obst = s.has(Effect::Obstacles);
  if (sec == "fluid" || sec == "inlet") return fluid;
  if (sec == "obstacle" || sec == "obstacles") return obst;
  if (sec == "grains") return grains || obst;
  if (sec == "grain" || sec == "onset") return grains;
  if (sec == "gravity") return s.has(Effect::Gravity);
  if (sec == "coupling") return s.has(Effect::Coupling) || obst;
  if (sec == "boundary") return fluid || grains;
  return true;
}

std::size_t entry_count(const SceneSpec& s, const std::string& sec) {
  if (sec == "inlet") return s.inlets.size();
  if (sec == "obstacle") return s.obstacles.size();
  if (sec == "grain") return s.grains.list.size();
  return 1;
}

std::string toml_text(const Value& v) {
  auto num = [](double d) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, d);  // shortest text that reads back to the same bits
    std::string t(buf, r.ptr);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // a TOML float, not an integer
    return t;
  };
  auto str = [](const std::string& s) {
    std::string o = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') o += '\\';
      o += ch;
    }
    return o + "\"";
  };
  return std::visit(
      [&](const auto& x) -> std::string {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, double>) return num(x);
        else if constexpr (std::is_same_v<X, std::int64_t>) return std::to_string(x);
        else if constexpr (std::is_same_v<X, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<X, std::string>) return str(x);
        else if constexpr (std::is_same_v<X, Vec2>) return "[" + num(x.x) + ", " + num(x.y) + "]";
        else if constexpr (std::is_same_v<X, Pick>) return str(x.name);
        else {
          std::string o;
          for (auto& e : x) {
            if constexpr (std::is_same_v<X, std::vector<double>>) o += (o.empty() ? "" : ", ") + num(e);
            else o += (o.empty() ? "" : ", ") + str(e);
          }
          return "[" + o + "]";
        }
      },
      v);
}

}  // namespace je::scene
