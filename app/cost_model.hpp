#pragma once
// [SECTION] Cost model: a run's wall time and memory predicted before it runs (`jeterosion check`,
// the start of `jeterosion run`, `jeterosion tradeoff`), from the counts the scene fixes and a
// cost per unit of each stage of the step plan:
//
//   t = t_setup + t_bed + t_settle + steps * [ cells * c_cell(model, precision)        lbm.stream_collide + boundary
//                                             + fixed_link_cells * c_fixed * m        coupling.fixed_links
//                                             + moving_link_cells * c_moving * m      grain_links + solid_map
//                                             + c_fixed_step, c_moving_step           (where such links exist)
//                                             + n_sub * grains * c_grain ]            dem.* (contacts ~ 3 per grain)
//       + frames * (cells * c_field + pixels * c_pixel)                                output.frames
//   m = 1 + lattice bytes / 92 MB
//
// The bulk kernel streams the lattice (cost per cell flat with its size); the link stages touch
// it at scattered places around each disk, which costs more once the lattice no longer fits the
// caches: per link cell, 1.92e-8 s on the 5 MB erosion-onset lattice and 3.98e-8 s on the 109 MB
// paper lattice (2 threads, quiet, 2026-12-16); the factor m with 92 MB is the fit through those two
// points (a hypothesis about the memory hierarchy, not a measurement of it).
// "link cells" are the disks' perimeters in cells (sum of 2 pi r_h / dx): the Bouzidi links of a
// disk are proportional to it. t_bed (generated beds): grains * c_bed_grain (the deposition's
// cost per grain at Table-1 stiffness); t_settle: settle steps * (grains * c_grain_dry + c_dem_step).
// Grains-only scenes: steps * (grains * c_grain_dry + c_dem_step). c_dem_step is the fixed cost of
// one DEM step whatever the grain count (three stages, each an OpenMP fork/join and a timer:
// ~7 us at 2 threads, from grain_pile.toml, 6 grains, 7.2 us per step), which dominates small
// dry scenes; in coupled scenes it is folded into c_grain.
// Steps are those of the full duration: a run that stops at onset or when steady is shorter,
// the prediction is then an upper bound (printed "up to").
// Memory: the process itself, kProcessBytes (the executable, its libraries, OSMesa's software
// renderer and the end-of-run plots), plus the scene's data: cells * (2 * 9 * sizeof(real) + 2 B)
// + cells * 24 B (derived fields, float) + link cells * 4 directions * 48 B + grains * 400 B
// (state, neighbour list, contacts). The prediction is a peak resident size, what
// scripts/cost_model_check.sh compares with the run's peak RSS.
//
// The coefficients are per thread count: built-in defaults measured on the 2-core development
// machine (AMD EPYC VM, g++ 12.2 -O3 -march=native, 2026-12-16), replaced by a calibration that
// `jeterosion bench` writes to $XDG_DATA_HOME/jeterosion/cost_model.json (default
// ~/.local/share/jeterosion/cost_model.json). A thread count without coefficients uses the
// nearest one, scaled by the thread ratio (a rough guess, said in the prediction's source).
// Cost of a prediction: the scene's counts (a bed file is read; a generated bed is estimated
// from its area and size distribution, not built).
#include <map>
#include <string>
#include <vector>

namespace je::scene {
struct SceneSpec;
}

namespace je::app {

struct CostInputs {
  double cells = 0, steps = 0;        // lattice cells; LBM steps (DEM steps for grains-only scenes)
  int collision = 2, precision = 0;   // scene::Collision, scene::Precision as int
  double fixed_link_cells = 0;        // sum over fixed disks of 2 pi r_h / dx
  double moving_link_cells = 0;       // same over moving grains (coupled scenes)
  double grains = 0;                  // moving grains
  double subcycles = 1;               // DEM sub-cycles per step
  double contacts = 0;                // estimate: 3 per grain in a bed (folded into c_grain)
  double settle_steps = 0;            // DEM steps of grains.settle_time
  double generated_grains = 0;        // grains of a generated bed (built at start)
  double generated_diameter = 0;      // its mean diameter (m)
  double frames = 0, pixels = 0;      // frames written, pixels per frame (all fields)
  double lattice_bytes = 0;           // the two populations arrays
  bool fluid = false, coupled = false, full_duration_bound = false;
};
CostInputs cost_inputs(const scene::SceneSpec& s);

struct CostCoefficients {  // seconds per unit
  std::map<std::string, double> c_cell;  // "mrt/double" ... per cell-step
  double c_fixed = 0, c_moving = 0;      // per link-cell-step
  double c_fixed_step = 0, c_moving_step = 0;  // per step of a scene with such links, fixed
  double c_grain = 0, c_grain_dry = 0;   // per grain-substep (coupled), per grain-step (settling)
  double c_dem_step = 0;                 // per dry DEM step, fixed (fork/joins, timers)
  double c_bed_grain = 0;                // per generated grain
  double c_field = 0, c_pixel = 0;       // per cell and per pixel of a frame
  double t_setup = 0;                    // s
  int threads = 2;
};

struct CostPrediction {
  double wall_s = 0, memory_bytes = 0;    // memory: peak resident, process + data
  double data_memory_bytes = 0;           // the scene's data alone (predict_memory_bytes)
  std::map<std::string, double> stage_s;  // lbm, fixed_links, moving_links, dem, frames, bed, settle, setup
  std::string source;                     // "built-in defaults (2 threads)" or the calibration file
  bool upper_bound = false;
  std::string note;                       // where the model is known to be off (printed with it)
};
CostPrediction predict(const CostInputs& in, const CostCoefficients& c);
inline constexpr double kLinkCacheBytes = 92e6;  // m = 1 + lattice bytes / kLinkCacheBytes
inline double link_memory_factor(double lattice_bytes) { return 1 + lattice_bytes / kLinkCacheBytes; }
double predict_memory_bytes(const CostInputs& in);  // the scene's data, without kProcessBytes
// Peak resident size of a run whose data is negligible, measured with GNU time on the
// development machine (Debian 12, Mesa 22 llvmpipe, 2026-12-16): grain_pile.toml and bed_small.toml
// 93-98 MB, free_jet_ci.toml at 0.05 s 100-102 MB (`jeterosion check` alone: 57 MB, the renderer
// and plots not loaded). Single runs with frames have reached up to +65 MB more (the software
// renderer's threads and buffers; not reproducible run to run): the spread of this term.
inline constexpr double kProcessBytes = 100e6;

// Built-in coefficients for a thread count (measured on the development machine).
CostCoefficients default_coefficients(int threads);
// The calibration file's path ($XDG_DATA_HOME or ~/.local/share) and its loader: coefficients
// for `threads` (nearest calibrated count, scaled), falling back to the built-in defaults.
std::string cost_model_path();
CostCoefficients load_coefficients(int threads, std::string* source);
// Prediction of a scene with the coefficients in effect (what `check` and `run` print).
CostPrediction predict_scene_cost(const scene::SceneSpec& s, int threads);
std::string format_prediction(const CostPrediction& p);

// Measures the coefficients on this machine with the current OpenMP thread count (small
// fluid-only, fixed-disk and coupled scenes through the full Simulation, each stage timed by the
// step plan) and writes them to cost_model_path() (other thread counts kept). `jeterosion bench`
// calls it at the end. quick: shorter runs.
CostCoefficients calibrate_cost_model(bool quick);

}  // namespace je::app
