#pragma once
// [SECTION] DemSolver: one DEM step = neighbours -> contacts (pairs + walls) -> integrate.
// Stages are public so the lead can time them: step(dt) == update_neighbours();
// compute_contacts(dt); integrate(dt).
//
// INTEGRATOR: symplectic (semi-implicit) Euler, v += a dt then x += v dt (same for omega,
// theta). Why: one force evaluation per step, symplectic (no secular energy drift for the
// elastic contact), and the velocity-dependent forces (damping, regularised friction, the
// one-step caps of contact_law.hpp) use the velocity they cap, which velocity Verlet would
// need a predictor for. First order in dt for dissipative forces; e and t_c are reproduced to
// < 1 % at dt = t_c/50 (tests/dem).
//
// BROAD PHASE: CellList with a Verlet skin (skin = skin_fraction * R_min): the pair list holds
// pairs closer than R_i + R_j + skin and is rebuilt only when some disk moved more than skin/2
// since the last build (or the disk count changed). Checking that costs one pass over x, y.
//
// DETERMINISM (1 vs 2 threads give identical bits): pair forces are written into a per-pair
// buffer (each pair by one thread), then each disk sums its pairs in the fixed pair order from
// a CSR list built with the pair list, then adds its own wall contacts. No atomics, no
// thread-order-dependent sums; the kinetic energy is summed in fixed 4096-disk blocks.
//
// External loads (Disks::fx_ext, ...) are added by the integrator unchanged over sub-steps.
// Gravity is a stage that exists only when Config::gravity != 0 (picked once: template).
// Memory: 7 doubles + 2 uint32 per disk, 5 doubles + 8 B per candidate pair (+ cell list),
// plus one double per disk and wall for the tangential-spring history.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/core/core.hpp"
#include "sim/dem/cell_list.hpp"
#include "sim/dem/contact_law.hpp"
#include "sim/dem/contact_params.hpp"
#include "sim/dem/disks.hpp"
#include "sim/dem/walls.hpp"

namespace je::dem {

struct DemConfig {
  ContactParams grain;         // grain-grain contacts
  ContactParams wall;          // grain-wall contacts (often = grain)
  Walls walls;
  Vec2 gravity{0, 0};          // m/s^2; (0, 0) = no gravity stage
  double skin_fraction = 0.2;  // Verlet skin / R_min; 0 = rebuild every step
  // InstabilityError when an overlap exceeds this fraction of the smaller radius.
  double max_overlap_ratio = 0.5;
  // Cundall's local non-viscous damping (Cundall 1987; PFC's "local damping", Yade's
  // NewtonIntegrator.damping): each force and torque component is reduced by alpha |F| in the
  // direction of the velocity, F_i -= alpha |F_i| sign(v_i). It removes kinetic energy in every
  // oscillation without a drag on steady motion under a constant load and leaves static
  // equilibrium (F = 0) unchanged. For bed preparation only (build_bed): it is not physics of
  // the grains in a fluid. 0: off (a separate loop variant, no cost).
  double local_damping = 0;
};

// Per-step diagnostics (cheap: reductions fused into the loops).
struct StepStats {
  double max_overlap_ratio = 0;  // max delta / min(R_i, R_j) over pair and wall contacts
  double kinetic_energy = 0;     // sum m v^2/2 + I w^2/2 (J/m), after the step
  std::size_t contacts = 0;      // touching pairs + wall contacts
  bool rebuilt = false;          // the Verlet list was rebuilt in this step
  // field by field for a checkpoint: a raw copy would carry the 7 padding bytes after `rebuilt`,
  // whose contents are indeterminate (two equal states gave different checkpoint bytes)
  template <class A>
  void checkpoint(A& a) {
    a(max_overlap_ratio, kinetic_energy, contacts, rebuilt);
  }
};

class DemSolver {
 public:
  DemSolver(Disks& disks, DemConfig cfg);

  void step(double dt);
  void update_neighbours();
  void compute_contacts(double dt);
  void integrate(double dt);
  // Forces the next update_neighbours() to rebuild (call after moving disks by hand).
  void invalidate_neighbours() { force_rebuild_ = true; }

  const StepStats& stats() const { return stats_; }
  const DemConfig& config() const { return cfg_; }
  std::span<const Pair> candidate_pairs() const { return cells_.pairs(); }
  // Contact force/torque on each disk from the last compute_contacts (SI per unit depth).
  std::span<const double> contact_fx() const { return fcx_; }
  std::span<const double> contact_fy() const { return fcy_; }
  std::span<const double> contact_tz() const { return tcz_; }
  std::size_t rebuild_count() const { return rebuilds_; }
  std::size_t bytes_allocated() const;

  // The state a restart needs (sim/io/checkpoint.hpp): the pair list with its history, the
  // positions of the last rebuild and the per-pair / per-disk buffers (config is rebuilt).
  template <class A>
  void checkpoint(A& a) {
    a(cells_, xb_, yb_, csr_start_, csr_, pfx_, pfy_, pti_, ptj_, fcx_, fcy_, tcz_, ke_blocks_, xi_, wall_xi_,
      skin_, force_rebuild_, rebuilds_, stats_);
  }

 private:
  template <class Law>
  void contacts_impl(double dt);
  template <bool Gravity, bool Damped>
  void integrate_impl(double dt);
  void rebuild();

 public:
  // A planar wall: outward normal n (grains -> wall), offset c: the wall is the line n.x = c,
  // a centre is at distance c - n.x from it.
  struct Plane {
    double nx, ny, c;
  };

 private:

  Disks* d_;
  DemConfig cfg_;
  AnyContactLaw grain_law_;
  AnyContactLaw wall_law_;
  CellList cells_;
  std::vector<double> xb_, yb_;                   // positions at the last rebuild
  std::vector<std::uint32_t> csr_start_, csr_;  // per disk: (pair << 1 | side)
  std::vector<double> pfx_, pfy_, pti_, ptj_;     // per-pair forces
  std::vector<double> fcx_, fcy_, tcz_;           // per-disk contact loads
  std::vector<double> ke_blocks_;
  std::vector<double> xi_;       // per-pair tangential spring history (spring law only)
  std::vector<double> wall_xi_;  // per disk x wall history
  std::vector<Plane> planes_;
  std::size_t n_walls_ = 0;
  bool grain_history_ = false, wall_history_ = false;
  double skin_ = 0;
  bool force_rebuild_ = true;
  std::size_t rebuilds_ = 0;
  StepStats stats_;
};

// Total kinetic energy (J/m), block-summed (deterministic for any thread count).
double kinetic_energy(const Disks& d);
// Largest translational speed |v| (m/s); max is exact, so thread-count independent.
double max_speed(const Disks& d);

}  // namespace je::dem
