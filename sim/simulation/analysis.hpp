#pragma once
// [SECTION] Analysis: the probes a scene asks for, fed by Simulation at output cadence, and
// the end-of-run analyses (free jet: paper Figs. 3-5; jet on a bed: Figs. 7-9; onset: Fig. 10-11).
// Reads only plain arrays (fields in SI, disk coordinates); writes tables and JSON.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/io/files.hpp"
#include "sim/io/json.hpp"
#include "sim/scene/spec.hpp"
#include "sim/units/preflight.hpp"

namespace je::dem {
class Disks;
}
namespace je::probe {
class FirstMotionDetector;
}

namespace je::sim {

struct DiskSet;
struct FluidFields;

// Surface grains, elevation profile and prominent grains of a disk set (dem/surface.hpp).
struct SurfaceResult {
  std::vector<std::size_t> surface_ids;      // by increasing x
  std::vector<double> prominence;            // m, per surface grain
  std::vector<std::size_t> prominent;        // ids within (axis - half_range, axis + half_range)
  std::vector<double> profile_x, profile_y;  // elevation samples (m); NaN where no grain
  double mean_elevation = 0;                 // m
};
SurfaceResult find_surface(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                           double x_end, double mean_diameter, double prominence_fraction, double axis_x,
                           double half_range);

struct SeriesSample {
  double t = 0, inlet_velocity = 0;
  double mass = 0, inflow = 0, outflow = 0;  // lattice mass; kg/(m s) per unit depth
  double kinetic_energy = 0, max_overlap = 0;
  const std::vector<double>* fixed_fx = nullptr;
  const std::vector<double>* fixed_fy = nullptr;
  const dem::Disks* disks = nullptr;
};

class Analysis {
 public:
  Analysis(const scene::SceneSpec& s, const units::Preflight& p, const DiskSet& fixed,
           const std::vector<double>& settled_x, const std::vector<double>& settled_y,
           const std::vector<double>& grain_r);
  ~Analysis();

  void sample(const SeriesSample& smp);
  bool update_onset(double t, const double* x, const double* y, double inlet_velocity);
  // The candidate nearest the threshold at the last onset check: displacement / (threshold x
  // its own diameter) (>= 1: it moved) and its grain id; progress < 0 before the first check or
  // without candidates. O(candidates): for progress reports at output cadence.
  struct Leader {
    double progress = -1;
    std::size_t grain = 0;
  };
  Leader onset_leader() const;
  std::vector<std::size_t> mover_ids() const;
  std::vector<double> mover_times() const;  // s, onset time of each of mover_ids() (same order)
  const std::vector<std::size_t>& surface_fixed() const { return surface_fixed_; }    // for frames
  const std::vector<std::size_t>& surface_grains() const { return surface_grains_; }
  const std::vector<std::size_t>& prominent_fixed() const { return prominent_fixed_; }
  const std::vector<std::size_t>& prominent_grains() const { return prominent_grains_; }

  std::map<std::string, io::CsvTable> series() const { return series_; }
  std::map<std::string, io::CsvTable> tables() const { return tables_; }
  io::Json results(const FluidFields* f, const std::vector<double>* fixed_fx, const std::vector<double>* fixed_fy,
                   const dem::Disks* disks, double t);
  // flat scalar results (results.tsv), filled by results()
  const std::vector<std::pair<std::string, double>>& scalars() const { return scalars_; }
  void add_scalar(const std::string& key, double v) { scalars_.push_back({key, v}); }  // after results()

  // The state a restart needs (sim/io/checkpoint.hpp): series, tables, onset tracker.
  template <class A>
  void checkpoint(A& a) {
    a(fx_, fy_, fr_, sx_, sy_, sr_, prominent_fixed_, prominent_grains_, surface_ids_, surface_fixed_,
      surface_grains_, cand_, edge_margin_, cx_, cy_, surface_x_, surface_top_, leading_, leading_time_,
      onset_check_every_, last_onset_check_, series_, tables_, scalars_, track_);
    if (onset_) a(*onset_);
  }

 private:
  void free_jet(const FluidFields& f, io::Json& out);
  void impinging(const FluidFields& f, const std::vector<double>* fx, const std::vector<double>* fy, io::Json& out);
  void record_leading_candidates(double t);
  // displacement / (threshold x own diameter) of candidate k at the last check (1: it moved)
  double progress_of(std::size_t k) const;
  void obstacle_coefficients(const std::vector<double>& fx, const std::vector<double>& fy, double t, io::Json& out);
  void surface(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
               std::vector<std::size_t>& prominent, io::Json& out, const char* what);

  const scene::SceneSpec& s_;
  const units::Preflight& p_;
  std::vector<double> fx_, fy_, fr_;  // fixed disks
  std::vector<double> sx_, sy_, sr_;  // grains (settled)
  std::vector<std::size_t> prominent_fixed_, prominent_grains_;
  std::vector<std::size_t> surface_ids_;
  std::vector<std::size_t> surface_fixed_, surface_grains_;  // surface ids of each disk set
  std::vector<std::size_t> cand_;     // grains watched for first motion
  double edge_margin_ = 0;           // m: candidates keep this far from the left/right sides
  std::vector<double> cx_, cy_;       // their current positions (gathered per check)
  std::vector<double> surface_x_, surface_top_;
  std::unique_ptr<probe::FirstMotionDetector> onset_;
  static constexpr std::size_t kLeadingCandidates = 5;
  std::vector<std::pair<double, std::size_t>> leading_;  // (progress to threshold, candidate index)
  double leading_time_ = -1;
  double onset_check_every_ = 0, last_onset_check_ = -1;
  std::map<std::string, io::CsvTable> series_, tables_;
  std::vector<std::pair<std::string, double>> scalars_;
  std::vector<std::uint32_t> track_;
};

}  // namespace je::sim
