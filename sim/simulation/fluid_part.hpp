#pragma once
// [SECTION] Fluid part of a Simulation: lattice, domain boundary, fixed-disk links and
// moving-grain links, behind one interface so the precision (float / double) is decided once
// at build time. One virtual call per stage per step (never per cell).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/core/scale.hpp"
#include "sim/dem/disks.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/lbm/guard.hpp"
#include "sim/scene/spec.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/units/preflight.hpp"

namespace je::sim {

struct FluidBase {
  virtual ~FluidBase() = default;
  virtual void boundary_static(double t) = 0;
  virtual void fixed_links() = 0;
  virtual void update_fixed_forces() = 0;
  virtual void grain_links(dem::Disks& d) = 0;
  virtual void stream_collide() = 0;
  virtual void update_solid_map(const dem::Disks& d) = 0;
  virtual lbm::GuardReport guard() const = 0;
  virtual void fields(FluidFields& out, const LatticeScale& s) const = 0;
  virtual double mass() const = 0;
  virtual double flux_row(int y) const = 0;
  virtual double flux_column(int x) const = 0;
  virtual std::size_t bytes_lattice() const = 0;
  virtual std::size_t bytes_boundary() const = 0;
  virtual std::size_t bytes_coupling() const = 0;
  virtual const std::uint8_t* flags() const = 0;
  virtual int nx() const = 0;
  virtual int ny() const = 0;
  // Restart (checkpoint.cpp): populations (the post-collision copy, in the run's precision),
  // cell flags and the moving-grain coupling state; static links are rebuilt by construction.
  virtual void checkpoint(io::Archive& a) = 0;
  std::vector<double> fixed_fx, fixed_fy;  // SI per unit depth, momentum exchange on fixed disks
  std::vector<std::string> warnings;
};

// The fluid part a scene asks for (fluid.precision picks float or double). `fixed`: the fixed
// disks (built into static links when the scene has obstacles); `moving`: the grains (coupled
// scenes only, may be null).
std::unique_ptr<FluidBase> make_fluid_part(const scene::SceneSpec& s, const units::Preflight& p, const DiskSet& fixed,
                                           const dem::Disks* moving);

}  // namespace je::sim
