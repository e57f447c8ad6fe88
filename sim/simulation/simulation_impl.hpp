#pragma once
// [SECTION] Simulation::Impl: the state a Simulation owns (internal to sim/simulation: the build
// and step in simulation.cpp, the observers in simulation_observers.cpp, the checkpoint in
// checkpoint.cpp read and write it).
#include <memory>
#include <string>
#include <vector>

#include "sim/dem/dem_solver.hpp"
#include "sim/probe/steady.hpp"
#include "sim/simulation/analysis.hpp"
#include "sim/simulation/fluid_part.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::sim {

// ---------------------------------------------------------------------------------------
struct Simulation::Impl {
  std::unique_ptr<FluidBase> fluid;
  DiskSet fixed;
  std::unique_ptr<dem::Disks> disks;
  std::unique_ptr<dem::DemSolver> dem;
  std::vector<double> settled_x, settled_y;
  std::unique_ptr<Analysis> analysis;
  FluidFields fields;
  bool fields_valid = false;
  std::vector<DiskDraw> draw;
  std::vector<Segment> nozzles;
  std::vector<double> body_fx, body_fy;  // gravity + buoyancy per grain (coupled scenes)
  std::vector<std::string> warnings;
  std::uint64_t guard_every = 200;
  double dem_dt = 0;
  bool stopped = false;
  // steady-state stop (analysis.steady_tolerance / steady_window), see steady_quantity()
  std::unique_ptr<probe::SteadyDetector> steady;
  double next_steady_sample = 0;
};

}  // namespace je::sim
