#pragma once
// [SECTION] build_bed: a granular bed deposited under gravity (paper Section 3, Table 1).
// 1. Diameters uniform in [D_min, D_max], D_max/D_min = polydispersity, D_min + D_max =
//    2 D_mean (so the mean diameter is D_mean).
// 2. Random sequential placement WITHOUT overlap in loose rows above the box (row pitch
//    1.05 D_max, random gaps 0-0.3 D_mean, vertical jitter, small random velocities), with
//    enough grains to fill fill_factor x height at packing 0.82.
// 3. Deposition under gravity in a box [0, width] with side and bottom walls, with the bed's
//    friction but a damping ratio of at least 0.5 (e <= 0.3) so the grains stop sooner, and
//    with a tangential spring kt = kn/3 when the material has none: the purely viscous law
//    creeps at ~F_t dt/m_t (contact_law.hpp), ~3e-3 m/s deep in the paper bed, and would
//    never meet the rest criterion. Rolling friction is kept when contact.has_rolling (the
//    ContactParams default): without it grains on the surface keep rolling and the paper bed
//    took > 7 min to meet the criterion (vs 3.6 min). NOTE: the beds of scenes
//    (sim::bed_spec_of) have been deposited without it since the first release, so their last
//    grains above the criterion are often surface grains (1 mm bed at viscous_cap 0.25: 1-6 D
//    deep); kept so every scene's bed keeps its bits.
//    Relaxed until the largest grain speed stays below settle_speed_fraction * sqrt(g D_mean)
//    for settle_hold_time.
// 4. Fill to the target height, then trim: grains whose CENTRE lies above `height` are
//    removed, and the bed relaxes again (same criterion).
// Deterministic for a seed (random.hpp) and for any thread count (DemSolver).
// Cost: paper bed (0.263 x 0.08 m, ~2,400 grains) ~0.5 s of simulated time, ~4e4 steps.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "sim/dem/contact_params.hpp"
#include "sim/dem/disks.hpp"

namespace je::dem {

struct BedSpec {
  double width = 0.263;           // m, box width (Table 1 "L")
  double height = 0.08;           // m, target bed height (Table 1 "H_s")
  double mean_diameter = 3e-3;    // m
  double polydispersity = 1.5;    // D_max / D_min
  double density = 2230;          // kg/m^3
  ContactParams contact;          // the bed's material (friction used during deposition)
  std::uint64_t seed = 1;
  double gravity = 9.81;          // m/s^2, downwards
  double fill_factor = 1.1;       // grains generated / grains estimated for `height`
  double settle_speed_fraction = 0.01;  // threshold = fraction * sqrt(g D_mean)
  double settle_hold_time = 0.02;       // s
  double max_time = 10.0;               // s of simulated time before giving up (InstabilityError)
  // Cundall's local damping during the deposition (DemConfig::local_damping), 0 <= alpha < 1;
  // 0: none (the beds of earlier releases). Fine beds (1 mm: ~24,000 grains) keep a few grains
  // above the rest speed for many simulated seconds without it.
  double local_damping = 0;
  // contact.viscous_cap (ContactParams) applies to the deposition: this law has the spring kt, so
  // a cap of 0.25 removes the multi-contact jitter (contact_law.hpp) at no creep cost; 1 (the
  // default) keeps the beds of earlier releases.
};

struct Bed {
  Disks disks;
  double width = 0;
  double mean_diameter = 0, polydispersity = 0, density = 0;
  std::uint64_t seed = 0;
  double surface_height = 0;   // max(y + R) (m)
  double settle_time = 0;      // simulated deposition time (s)
  std::size_t steps = 0;       // DEM steps used
  double final_max_speed = 0;  // m/s
};

// Where a deposition stands, for a progress line (a Table-1 bed of 1 mm grains, ~22,500 grains,
// takes tens of minutes). Phase 1: the generated rows fall and settle; phase 2: the grains above
// the target height removed, the rest settle again. Settled when the fastest grain stays below
// stop_speed for hold_s of simulated time (calm_s so far).
struct BedProgress {
  int phase = 1;
  double time_s = 0;  // simulated time of this phase
  double max_speed = 0, stop_speed = 0;  // m/s
  double calm_s = 0, hold_s = 0;
  std::size_t grains = 0, steps = 0;  // steps: DEM steps of both phases so far
  // This phase's grains, valid during the call only: fastest_grain(*disks) tells a surface grain
  // rolling from a deep one creeping, at O(N) serial cost, so only for a line actually printed.
  const Disks* disks = nullptr;
};

// The fastest grain of a set (its index), where it is (x, m) and how deep its centre lies below
// the highest grain top, in mean diameters.
struct FastestGrain {
  std::size_t index = 0;
  double x = 0, depth_d = 0;
};
FastestGrain fastest_grain(const Disks& d);
// Called every 20 DEM steps (the speed check); it should throttle itself (app/ prints every
// few seconds of wall time). An empty function costs nothing.
using BedProgressFn = std::function<void(const BedProgress&)>;

// Throws InputError for a bad spec (width < 4 D_max, polydispersity < 1, ...), and
// InstabilityError if the bed does not settle within max_time.
Bed build_bed(const BedSpec& spec, const BedProgressFn& progress = {});

// D_min and D_max for a mean diameter and polydispersity.
double min_diameter(double mean_diameter, double polydispersity);
double max_diameter(double mean_diameter, double polydispersity);

}  // namespace je::dem
