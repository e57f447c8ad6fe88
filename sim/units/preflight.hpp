#pragma once
// [SECTION] Units table and preflight: SI scene -> lattice parameters, stability checks.
// Decides once, before anything is allocated or written, whether a run can be stable and
// meaningful. Refusals are InputError (exit 2) naming the parameter to change and to what.
//
// Conversion (sim/core/scale.hpp): dt = dx / lattice_speed, nu_lu = nu dt / dx^2,
// tau = 3 nu_lu + 1/2, u_lu = u dt/dx, Ma = u_lu / c_s with c_s = 1/sqrt(3).
// DEM (2D per unit depth, m = rho_s pi R^2): Kelvin-Voigt contact duration
// t_c = pi / (omega0 sqrt(1 - zeta^2)), omega0 = sqrt(kn/m*), for the lightest pair
// (m* = m_min/2); DEM step dt_dem = t_c / dt_safety (default 50 steps per contact);
// sub-cycles n = floor(dt_lbm / dt_dem) + 1 (Feng, Han & Owen 2007), capped by
// coupling.max_subcycles. Table 1 of the paper gives tau = 0.565 and n = 2.
#include <limits>
#include <string>
#include <vector>

#include "sim/core/scale.hpp"
#include "sim/lbm/collision.hpp"
#include "sim/scene/spec.hpp"

namespace je::units {

struct Row {
  std::string key;    // machine name (summary.json)
  std::string label;  // human label
  double value;
  std::string unit;
};

// Mach limits. The guard (lbm/guard.hpp) stops a run whose local Mach number anywhere reaches
// lbm::kGuardMachLimit = 0.35; preflight refuses a scene whose fastest prescribed speed (inlet peak
// over the run, fluid.initial_velocity, or an explicit grain's surface speed |v| + |omega| R)
// reaches kMaxMach = 0.25. The margin (x 1.4) is room for the flow to be locally faster than
// what is prescribed (a jet's core near the nozzle, the flow between grains) without an accepted
// run being stopped at the same number it was accepted with.
inline constexpr double kMaxMach = 0.25;
// Above 0.1 the compressibility error (~Ma^2) is worth stating; up to kNoteMach (Table 1 of the
// paper runs at 0.104) it is a note in the units table, above it a warning.
inline constexpr double kNoteMach = 0.15;

// Cells across the smallest hydraulic diameter below which a grain can fall between lattice
// nodes and cover none (a disk covers a node wherever it lies only if its diameter is at least
// the cell diagonal sqrt(2) dx): the fluid does not see it, the coupling is meaningless.
inline constexpr double kMinCellsPerHydraulicDiameter = 1.4142135623730951;
// Below this many cells per hydraulic diameter the under-resolution is a warning; from it up to
// 10 cells a note (the 4-cell target the refusal's fix names; the shipped scenes use 4.2 and 8.35).
inline constexpr double kWarnCellsPerHydraulicDiameter = 4;
// A coupled [[grain]] is caged when the fluid the lattice sees along both its row and its column
// (the line's length minus the hydraulic chords of every [[grain]] on it, itself included) is
// less than this many cells: measured unstable at 1.8 (one grain) and 2.6 (four grains caging
// each other), stable at 2.8, 4.4 and 4.6 (preflight.cpp check_cages); 1.2 x the largest failed.
inline constexpr double kMinCageClearanceCells = 3.2;

// A coupled grain lighter than the fluid is refused where rho_s / rho_f < kLightGrainC / R_h, R_h
// the smallest hydraulic radius in cells (the added-mass instability of the explicit coupling;
// measured unstable up to C = 0.37, stable from 0.43; preflight.cpp check_light_grains).
inline constexpr double kLightGrainC = 0.45;

struct MemoryEstimate {  // bytes, estimated from the scene before anything is allocated
  double lattice = 0, fields = 0, coupling = 0, dem = 0;
  double total() const { return lattice + fields + coupling + dem; }
};

struct Preflight {
  LatticeScale scale;
  int nx = 0, ny = 0;
  double tau = 0, nu_lu = 0;
  double s_e = 0, s_eps = 0, s_q = 0, s_nu = 0;  // MRT rates (if MRT)
  double u_max = 0, u_max_lu = 0, mach = 0;      // fastest prescribed speed over the run
  std::string u_max_source;                      // what sets u_max ("inlet 0", "fluid.initial_velocity", ...)
  double re_jet = 0, re_grid = 0;                // U b / nu; u_lu / nu_lu
  double cells_per_diameter = 0, cells_per_hydraulic_diameter = 0;
  double dem_contact_time = 0, dem_stability_dt = 0, dem_dt = 0;
  int subcycles = 0;
  double lbm_steps = 0, dem_steps = 0;
  MemoryEstimate memory;
  double grain_count_estimate = 0;
  std::vector<Row> rows;
  std::vector<std::string> warnings;  // something the user probably did not intend (stderr)
  // deliberate, documented choices the user should know of but not act on (printed once in the
  // units table): Mach in (0.1, 0.15], a sub-cycle cap the scene sets itself
  std::vector<std::string> notes;
};

struct GrainRange {  // radii actually present (from the bed file when it is loaded)
  double rmin = 0, rmax = 0, rmean = 0;
};

// Largest grid Reynolds number u_lu/nu_lu each collision model is allowed (refused above).
// BGK's shear and ghost modes are damped only by (tau - 1/2); MRT/TRT damp the non-hydrodynamic
// modes with their own rates and tolerate an under-resolved shear layer far longer
// (Lallemand & Luo 2000 §IV; Dellar 2001). Values from our own runs, see README "Stability".
double max_grid_reynolds(scene::Collision c);

GrainRange grain_range(const scene::SceneSpec& s);

// Throws InputError for what cannot be stable or meaningful; fills warnings and notes otherwise.
Preflight preflight(const scene::SceneSpec& s, GrainRange radii);
inline Preflight preflight(const scene::SceneSpec& s) { return preflight(s, grain_range(s)); }

std::string format_table(const Preflight& p);

// The collision parameters of the scene's fluid (model, tau, TRT Lambda, MRT rates, Guo body
// force in lattice units), made in this one place: the fluid solver runs them, and preflight
// validates them with the solver's own check (lbm::pick_stream_collide), so that `check` and
// `run` refuse the same rates (e.g. fluid.s_e = 2) with the same message.
lbm::CollisionParams collision_params(const scene::SceneSpec& s, const Preflight& p);

// Errors measured by the accuracy ladders (`jeterosion tradeoff`, docs/tradeoff.md) at one
// resolution, in cells per mean grain diameter, each against the ladder's finest level (%): the
// onset time and the critical inlet velocity of the reduced onset scenes (moving grains), and the
// largest of the fixed bed's peak wall shear, pressure peak and load on its most loaded grains.
// NaN: not measured at that level. The rows, their ladders and date are in measured_errors.cpp.
struct MeasuredResolutionError {
  double cells_per_mean_diameter;
  double onset_time_pct, critical_velocity_pct, fixed_bed_pct;
};
const std::vector<MeasuredResolutionError>& measured_resolution_errors();
// The sentence a resolution warning or note quotes: the errors of the nearest measured level at
// or below `cells_per_mean_diameter` (the error there bounds the error here where the ladder
// converges; at or above a ladder's finest level, "<= " that figure), or, below the coarsest
// level, that level's errors as a lower bound (picked by quoted_resolution_error). moving_grains:
// quote the onset figures (a coupled bed), otherwise the fixed bed's.
std::string measured_error_text(double cells_per_mean_diameter, bool moving_grains);

// The one picker both measured_error_text and the study figures use (issue 15): the error of one
// ladder to quote at `cells_per_mean_diameter`. Measured: the nearest level at or below it;
// Bound: at or above the ladder's finest level (its reference, error 0 by construction), whose
// error is at most that of the finest level below it where the ladder converges, quoted as
// "<= "; Unmeasured: coarser than every level of the ladder (no figure to quote; level and
// level_pct then name the coarsest level, whose error a coarser run likely exceeds). Levels are
// labelled to 3 significant figures, so a resolution within 0.5 % of a level counts as at it.
enum class Ladder { OnsetTime, CriticalVelocity, FixedBed };
struct QuotedResolutionError {
  enum Kind { Measured, Bound, Unmeasured };
  Kind kind = Unmeasured;
  double pct = std::numeric_limits<double>::quiet_NaN();        // to quote (%); NaN when Unmeasured
  double level = std::numeric_limits<double>::quiet_NaN();      // cells per mean diameter of the level used
  double level_pct = std::numeric_limits<double>::quiet_NaN();  // the ladder's error at `level` (%)
  double finest = std::numeric_limits<double>::quiet_NaN();     // the ladder's reference level
};
QuotedResolutionError quoted_resolution_error(Ladder ladder, double cells_per_mean_diameter);
// "2.4 %", "<= 12.7 %", "unmeasured (coarser than any measured level)"
std::string quoted_error_text(const QuotedResolutionError& q);

// Refuses (InputError, key domain.dx) a run whose estimated memory exceeds `available_bytes`,
// naming both and the cell size that would fit. available_bytes <= 0: unknown, nothing checked.
void check_memory(const scene::SceneSpec& s, const Preflight& p, double available_bytes);
std::string format_bytes(double bytes);

}  // namespace je::units
