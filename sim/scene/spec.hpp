#pragma once
// [SECTION] SceneSpec: a scene file as plain data, SI units, validated (see parse.cpp).
// The key names are the public scene-file contract documented in README.md "Scene format".
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/core/core.hpp"
#include "sim/scene/effects.hpp"

namespace je::scene {

enum class Side : int { Left = 0, Right = 1, Bottom = 2, Top = 3 };
enum class SideKind { Wall, Outlet, Periodic };
enum class Collision { Bgk, Trt, Mrt };
enum class Precision { Double, Float };
enum class Profile { Poiseuille, Uniform };
enum class WallScheme { Bouzidi, Simple };

struct InletSpec {
  Side side = Side::Top;
  double center = 0;      // m, along the side (x for top/bottom, y for left/right)
  double width = 0;       // m
  Profile profile = Profile::Poiseuille;
  double velocity = 0;    // peak velocity, m/s (into the domain)
  double ramp = 0;        // m/s^2, after ramp_start
  double ramp_start = 0;  // s
  double smooth_start = 0;  // s, time constant of the smooth start (0 = off)
  // Peak velocity at time t (m/s): smooth start  u0 (1 - exp(-t/ts))-like ramp-in, then
  // a linear ramp after ramp_start (paper Section 4.2: 0.45 m/s + 0.02 m/s^2 t).
  double peak_at(double t) const;
  double max_over(double duration) const { return peak_at(duration) > velocity ? peak_at(duration) : velocity; }
  bool operator==(const InletSpec&) const = default;
};

struct ObstacleSpec {
  Vec2 center;    // m
  double radius;  // m
  bool operator==(const ObstacleSpec&) const = default;
};

struct GrainSpec {  // an explicit [[grain]] entry
  Vec2 center, velocity;
  double radius = 0, angular_velocity = 0;
  bool operator==(const GrainSpec&) const = default;
};

struct FluidSpec {
  double density = 1000;        // kg/m^3
  double viscosity = 1e-6;      // m^2/s (kinematic)
  Collision collision = Collision::Mrt;
  double lattice_speed = 10;    // m/s; dt = dx / lattice_speed
  Precision precision = Precision::Double;
  double trt_magic = 0.25;      // TRT Lambda
  double s_e = 1.64, s_eps = 1.54, s_q = 1.9;  // MRT rates (Lallemand & Luo 2000)
  bool mrt_magic_sq = false;    // s_q = 8(2 - s_nu)/(8 - s_nu)
  Vec2 body_force;              // m/s^2 uniform acceleration of the fluid (Guo forcing)
  double initial_velocity = 0;  // m/s, uniform x velocity at t = 0 (tests, Galilean checks)
  bool operator==(const FluidSpec&) const = default;
};

struct ContactSpec {
  double kn = 1.1e5;              // N/m per m depth
  std::string tangential = "viscous_regularised";  // grains.tangential: the reading of ks (docs/contact_law.md)
  double ks = 1.1e5;              // N s/m per m depth (viscous shear regularisation); N/m per m with "spring"
  double kt = 0;                  // N/m per m depth, tangential spring (0 = the paper's pure viscous law)
  std::optional<double> eta_n;    // N s/m per m depth
  double restitution = 0.5;       // used when eta_n is not given
  double friction = 0.3;          // Coulomb mu
  double rolling_friction = 0;    // mu_omega (needs effect rolling_friction)
  double rolling_viscosity = 0;   // k_omega
  double viscous_cap = 1.0;       // fraction of the one-step caps (dem::ContactParams::viscous_cap)
  bool operator==(const ContactSpec&) const = default;
};

struct GrainsSpec {
  // generated bed ([grains] mean_diameter ...), or explicit [[grain]] entries, or a bed file
  double mean_diameter = 0;   // m (0 = not generated)
  double polydispersity = 1;  // Dmax/Dmin
  double bed_height = 0;      // m
  double density = 2650;      // kg/m^3
  std::string bed_file;       // grains.bed: moving grains loaded from a bed file
  std::vector<GrainSpec> list;
  ContactSpec contact;
  double hydraulic_radius_factor = 0.8;
  double dt_safety = 50;      // DEM steps per contact duration
  double settle_time = 0;     // s of grains-only settling before the fluid starts (onset scenes)
  double deposition_damping = 0;  // Cundall local damping of a generated bed's deposition (0: none)
  double deposition_viscous_cap = 1.0;  // the deposition's viscous cap fraction (ContactParams::viscous_cap)
  // Outlet sides hold the grains like the mould of the test rig (a DEM wall the fluid does not
  // see); false lets grains leave through them (they are then reported as having left).
  bool contain_at_outlets = true;
  bool operator==(const GrainsSpec&) const = default;
};

struct CouplingSpec {
  WallScheme wall = WallScheme::Bouzidi;
  int max_subcycles = 2;               // paper: 2
  double max_cell_fraction = 0.5;      // guard: grain displacement per LBM step / dx
  // A moving grain keeps its links' wall fractions until it has moved this far (cells) since
  // they were computed (coupling/moving_grains.hpp): the fractions are then off by at most this
  // much. Larger: fewer re-fractioned grains per step (solid map cheaper), staler walls.
  double relink_tolerance = 1e-3;
  bool operator==(const CouplingSpec&) const = default;
};

struct OutputSpec {
  double every = 0;                     // s (0 = only at the end)
  std::vector<std::string> fields;      // derived fields to compute (names: je::kFieldNames, sim/view.hpp)
  std::vector<std::string> frames;      // fields to render as PNG frames (je::kFieldNames)
  std::vector<std::string> series;      // named series: centreline profiles halfwidth energy trajectories surface grains
  bool snapshots = false;
  bool vtk = false;
  int frame_width = 1024, frame_height = 768;
  bool arrows = false;
  std::string grain_colour = "displacement";  // displacement | speed | hydraulic_force | none
  std::string theme = "dark";                 // dark (screen) | light (print)
  std::vector<std::uint32_t> track;     // grain ids for trajectories (empty: all if <= 20)
  bool operator==(const OutputSpec&) const = default;
};

struct OnsetSpec {
  double threshold = 0.1;     // displacement / own diameter counted as "moved"
  bool stop_at_onset = false;
  int record = 5;             // number of first movers recorded
  std::string candidates = "surface";  // "surface": exposed grains only; "all"
  // Grains whose centre lies closer than this to the left or right side are no candidates
  // (m; < 0: one mean grain diameter). The truncated domain's sides are not the test's soil.
  double edge_margin = -1;
  bool operator==(const OnsetSpec&) const = default;
};

struct AnalysisSpec {
  std::string kind;                 // "" | "free_jet" | "impinging_jet"
  double jet_height = 0;            // H (m): nozzle height above the surface (impinging)
  double prominence = 0.25;         // fraction of D_mean above the local mean surface
  std::vector<double> profile_heights;  // m below the nozzle for jet profiles
  double fit_from = 0, fit_to = 0;  // m: self-similar range for fits (0 = automatic)
  // Steady-state stop (sim/probe/steady.hpp): the run ends once the monitored quantity (drag on
  // the obstacles, or the jet centreline speed) changes by less than steady_tolerance (relative)
  // over the last steady_window seconds. 0 = off: the run lasts scene.duration.
  double steady_tolerance = 0;
  double steady_window = 0;         // s
  bool operator==(const AnalysisSpec&) const = default;
};

struct SceneSpec {
  std::string file;           // where it came from (for messages)
  std::string name;
  EffectSet effects;
  double duration = 0;        // s
  std::uint64_t seed = 1;
  double lx = 0, ly = 0, dx = 0;  // m
  FluidSpec fluid;
  std::array<SideKind, 4> sides{SideKind::Wall, SideKind::Wall, SideKind::Wall, SideKind::Wall};
  // Outlet pressure level: blend weight per LBM step toward f^eq(rho0, u) at rest (lbm/boundary.hpp).
  // Higher pins each outlet's level harder (less drift between two open sides, more reflection).
  double outlet_pressure_relaxation = 0.005;
  std::vector<InletSpec> inlets;
  std::vector<ObstacleSpec> obstacles;
  std::string obstacle_bed;   // obstacles.bed: fixed bed from a bed file
  GrainsSpec grains;
  Vec2 gravity;               // m/s^2
  CouplingSpec coupling;
  OutputSpec output;
  OnsetSpec onset;
  AnalysisSpec analysis;
  std::vector<std::string> overrides;  // "--set" echo
  // Where each value read came from: dotted key ("fluid.viscosity", "inlet[0].width", and each
  // section, "fluid", "inlet[0]") -> "file:line" or "--set key=value". Checks made after parsing
  // (preflight) name the line with it (scene::locate).
  std::map<std::string, std::string> locations;

  bool has(Effect e) const { return effects.has(e); }
  bool operator==(const SceneSpec&) const = default;
};

const char* name_of(Collision c);
const char* name_of(Precision p);
const char* name_of(SideKind k);
const char* name_of(Side s);
const char* name_of(Profile p);
const char* name_of(WallScheme w);

}  // namespace je::scene
