#pragma once
// [SECTION] DEM throughput benchmark (grain-steps per second), for the lead's bench table.
// Test bed: packed_disks, a hexagonal lattice at pitch D_mean of polydisperse disks (D uniform
// in [D_min, D_max], Table 1: D_mean 3 mm, polydispersity 1.5, radii capped at 0.5025 D_mean so
// capped neighbours overlap by delta/R <= 1 %); box aspect ~3:1 like the paper bed, side and
// bottom walls, gravity on, Table 1 contact law (shear + rolling friction), 2000 settling steps.
// Target (the 2-core development machine): >= 5e6 grain-steps/s with 2 threads at 10,000 grains.
#include <cstddef>
#include <cstdint>

#include "sim/dem/disks.hpp"

namespace je::dem {

struct PackedBox {
  Disks disks;
  double width = 0, height = 0;  // m
};

PackedBox packed_disks(std::size_t n, std::uint64_t seed, double mean_diameter = 3e-3,
                       double polydispersity = 1.5, double density = 2230);

// Runs DemSolver::step on packed_disks(n_grains) with `threads` OpenMP threads for at least
// `seconds` of wall time (after 2000 settling steps, so grains are in contact) and returns
// n_grains * steps / seconds. If contacts_per_grain is given it receives the mean number of
// touching contacts (pairs + walls) per grain over the timed steps, to compare benches.
double measure_grain_steps_per_s(std::size_t n_grains, int threads, double seconds,
                                 double* contacts_per_grain = nullptr);

}  // namespace je::dem
