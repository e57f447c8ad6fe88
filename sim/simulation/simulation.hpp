#pragma once
// [SECTION] Simulation: State + StepPlan + probes, built once from a validated SceneSpec.
// Owns only what the scene's effects call for (bytes_by_module() proves it); app/ drives it
// (advance, sample, frames) and owns files, cadence and run names.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/dem/bed.hpp"
#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/spec.hpp"
#include "sim/simulation/plan.hpp"
#include "sim/units/preflight.hpp"
#include "sim/view.hpp"

namespace je::sim {

// Instabilities during construction carry the phase they happened in as a message prefix
// ("bed generation: ..."), so app can name it in summary.json.
inline constexpr const char* kPhaseBedGeneration = "bed generation";
inline constexpr const char* kPhaseSettling = "grain settling (grains.settle_time)";

struct DiskSet {  // plain disk list in SI (fixed obstacles or initial grains)
  std::vector<double> x, y, r;  // r: contact radius R
  std::vector<double> rh;       // radius the lattice sees (R * hydraulic factor for beds and grains)
  std::size_t size() const { return x.size(); }
};

// Loads the disks a scene names: [[obstacle]] / obstacles.bed (fixed), [[grain]] / grains.bed /
// generated bed (moving). Bed files are resolved relative to the scene file's folder first.
// Throws InputError (file, line, what) for unreadable beds or disks outside the domain.
// A generated bed is deposited here (dem::build_bed); `progress` sees the deposition.
DiskSet load_fixed_disks(const scene::SceneSpec& s, const dem::BedProgressFn& progress = {});
DiskSet load_grains(const scene::SceneSpec& s, const dem::BedProgressFn& progress = {});

// The deposition a scene's generated bed is built with (width, height, sizes, seed, contact law,
// settling criterion): one definition for the runs and `jeterosion bed`, so a bed written by the
// tool is the bed a run with grains.bed = "" deposits.
dem::BedSpec bed_spec_of(const scene::SceneSpec& s);
// The scene key through which a bed file replaces the bed the scene would generate ("grains.bed"
// for moving grains, "obstacles.bed" for a fixed bed), or "" when it generates none (a bed file
// given, or no grains.mean_diameter). load_grains / load_fixed_disks generate exactly then.
std::string generated_bed_key(const scene::SceneSpec& s);

struct FluidFields {  // SI, cell-centred, row-major j*nx+i, NaN in solid cells
  int nx = 0, ny = 0;
  double dx = 0;
  std::vector<float> ux, uy, speed, pressure, vorticity, shear;
};

// The stage table: every stage a step can have, in order, with the effects it needs.
struct StageInfo {
  const char* name;
  std::vector<scene::Effect> needs;
  int repeat_block;
};
const std::vector<StageInfo>& stage_table();
// The plan a scene gets (names), without building anything: `jeterosion check`.
std::vector<std::string> planned_stages(const scene::SceneSpec& s);

// 64-bit fingerprint of the resolved scene: every key of the scene-key table (so a key added to
// the format is compared without being listed) except scene.duration (a run may be continued
// longer), the bed file paths (the bed's disks are compared instead) and the output keys that
// only choose files and the look of frames (checkpoint.cpp, may_differ).
std::uint64_t scene_fingerprint(const scene::SceneSpec& s);
// The "key = value" lines that fingerprint hashes (and a checkpoint's header carries).
std::string restart_key_lines(const scene::SceneSpec& s);
// The keys a restart refuses, as "key (checkpoint V, this scene W)", from the checkpoint's key
// lines and this scene's (`s` resolves dynamic defaults): keys whose values differ, except a key
// the checkpoint lacks that has its default here (added to the format after the checkpoint was
// written; its default keeps the earlier behaviour), so a study's checkpoints survive a build
// that adds keys. A key the checkpoint has and this build lacks is refused.
std::vector<std::string> restart_key_differences(const std::string& theirs, const std::string& mine,
                                                 const scene::SceneSpec& s);

class Simulation {
 public:
  // bed_progress: sees the deposition of a generated bed (long for fine grains; app prints it).
  explicit Simulation(scene::SceneSpec spec, const dem::BedProgressFn& bed_progress = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const scene::SceneSpec& spec() const { return spec_; }
  const units::Preflight& units() const { return pre_; }
  const StepPlan& plan() const { return plan_; }
  StepPlan& plan() { return plan_; }

  // One step of the plan: an LBM step (with its DEM sub-cycles) or a DEM step (grains only).
  void step();
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  double dt() const { return dt_; }
  bool finished() const;          // duration reached, stopped at onset or steady (analysis.steady_*)
  double steady_quantity();       // the quantity the steady-state stop watches (see simulation.cpp)
  std::uint64_t cells() const;    // fluid lattice cells (0 without fluid)

  // Throws InstabilityError with a diagnosis (called by the guard stage and by app at the end).
  void check_health();
  // The fluid guard alone: "" when the lattice is healthy, else the diagnosis (time, cell, cause).
  // app asks it when another part (the DEM) reports an instability, to name the part that failed.
  std::string fluid_health() const;
  // What failed, from the message of an InstabilityError the run caught (diagnosis.cpp):
  // failed_part "fluid" or "grains", and the diagnosis to print and record. A fluid that has blown
  // up throws the grains apart, so the fluid guard is asked before the reporting part is blamed;
  // with coupled grains lighter than the fluid, a failure at or next to such grains is theirs
  // (the added-mass instability), named with their ids, the density ratio and the fix.
  struct Diagnosis {
    std::string failed_part, text;
  };
  Diagnosis diagnose(const std::string& reported) const;

  // Observers (called by app at output cadence).
  const FluidFields& compute_fields();  // derived fields on request only
  FrameView view();                     // built from the last compute_fields() + disks
  void sample_series();                 // append one row to the time series
  std::map<std::string, io::CsvTable> series() const;
  io::Json results();                   // end-of-run analysis (free jet, bed, onset)
  std::map<std::string, io::CsvTable> result_tables();  // analysis tables (profiles, grains)
  // flat scalar results of the last results() call ("onset.time_s", ...) for results.tsv
  const std::vector<std::pair<std::string, double>>& scalars() const;

  double inlet_velocity() const;        // current peak inlet velocity (m/s), 0 if none
  // The onset candidate nearest the threshold at the last onset check (Analysis::onset_leader):
  // progress = displacement / (threshold x its diameter), < 0 when there is none yet.
  struct OnsetLeader {
    double progress = -1;
    std::size_t grain = 0;
  };
  OnsetLeader onset_leader() const;
  std::map<std::string, std::size_t> bytes_by_module() const;
  std::vector<std::string> warnings() const;

  // For tests: counts of moving grains / fixed disks; grain state pointer-free accessors.
  std::size_t grain_count() const;
  std::size_t fixed_disk_count() const;
  double total_fluid_mass() const;
  double fixed_force_x() const;  // total momentum-exchange force on fixed disks (N/m)
  double fixed_force_y() const;

  // Restart (checkpoint.cpp): the whole state later steps read (populations, flags, grains,
  // DEM contact history and pair list, coupling covers and links, onset tracker, series,
  // steady detector, step and time), written atomically to `path` with `app_state` (the
  // driver's own bytes: output counters). read_checkpoint() restores it into a Simulation
  // freshly built from the same resolved scene and returns app_state; a checkpoint of another
  // scene (scene_fingerprint, the built disks), a truncated or corrupt file is refused with
  // InputError (path, "--restart", why) before any state is touched; only a checkpoint of
  // another state layout (another build) fails midway: then discard this Simulation.
  struct CheckpointCost {
    std::size_t bytes = 0;
    double seconds = 0;  // serialise + write + rename
  };
  CheckpointCost write_checkpoint(const std::string& path, const std::string& app_state);
  std::string read_checkpoint(const std::string& path);

  struct Impl;

 private:
  scene::SceneSpec spec_;
  units::Preflight pre_;
  StepPlan plan_;
  std::unique_ptr<Impl> impl_;
  double time_ = 0, dt_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace je::sim
