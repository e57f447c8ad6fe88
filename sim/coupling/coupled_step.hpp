#pragma once
// [SECTION] The coupled DEM-LBM step: stage order, sub-cycling, and a stepper the lead can call
// stage by stage (each stage timed separately) or as one step().
//
// ORDER OF ONE COUPLED STEP (t -> t + dt_LB). Between steps, lattice src holds post-collision
// populations f* (Lattice<T> contract), the solid map and links match the grain positions X(t),
// and the grain velocities are those at the end of the previous cycle.
//   1. boundary.static       domain walls / inlets / outlets / periodic wrap: pre-stream fills
//                            of the halo ghost slots (lbm::wrap_periodic first, then walls).
//   2. coupling.links        fixed bodies and grains: Bouzidi (or simple) ghost fill + Wen 2014
//                            momentum exchange, with u_w from the grain velocities at the END of
//                            the last two cycles, (U_n + U_{n-1}) / 2 (Feng, Han & Owen 2007 use
//                            the end-of-cycle velocity; we do not average over the sub-steps,
//                            but over two cycles: the mean has a zero at the Nyquist frequency
//                            of the LBM step, which cuts the odd-even grain/fluid instability of
//                            a grain resting on a wall or a grain; MovingGrains::wall_motion(),
//                            moving_grains.hpp). Grain forces get the pending Aidun bookkeeping
//                            of the last solid-map update.
//                            Output: F_lu per body -> SI into DiskLoads (dem fx_ext, fy_ext, tz_ext).
//   3. lbm.stream_collide    fused pull kernel, then Lattice::swap().
//   4. dem x n_s             contacts + integrate, n_s sub-steps of dt_LB / n_s with the
//                            hydrodynamic load HELD CONSTANT (plus gravity_buoyancy(), which the
//                            fluid does not carry; body_force.hpp).
//   5. coupling.update_solid_map   new positions: cover (momentum to the grain), uncover
//                            (refill f^eq(rho_bar, u_w) + f^neq, momentum from the grain) where a
//                            cell centre may have crossed a grain's circle; links rebuilt where
//                            a cover or a nearby cell changed, re-fractioned where a grain moved
//                            beyond MovingGrainsOptions::relink_tolerance; guard on grain speed.
//                            Cost O(links of the grains that moved).
// Fixed bodies (obstacles, fixed beds) skip stage 5: their links are built once
// (build_fixed_disks / build_static_links).
//
// Sub-cycling (Feng, Han & Owen 2007, IJNME 72:1111): n_s = floor(dt_LB / dt_cr) + 1,
// dt_DEM = dt_LB / n_s, optionally capped (the target paper caps n_s at 2; a cap below the
// stability need is refused).
#include <utility>

#include "sim/coupling/moving_grains.hpp"
#include "sim/coupling/wall_fill.hpp"

namespace je::coupling {

// n_s = floor(dt_lbm / dt_critical) + 1. cap > 0: n_s = min(n_s, cap) only if the capped DEM
// step stays below dt_critical, else je::InputError (raise the cap or the lattice speed).
int subcycles(double dt_lbm, double dt_critical, int cap = 0);

template <class T>
class CoupledStepper {
 public:
  explicit CoupledStepper(WallScheme scheme)
      : fill_(pick_wall_fill<T>(scheme)), grain_fill_(pick_grain_fill<T>(scheme)) {}

  WallFillFn<T> wall_fill() const { return fill_; }

  // Stage 2 for a static set (obstacles, flat walls): ghost fill + momentum exchange.
  void links(lbm::Lattice<T>& lat, const LinkSet& set, const BodyMotion& motion,
             BodyForces& forces) const {
    fill_(lat, set, motion, forces);
  }
  // Stage 2 for grains: fill + momentum exchange + pending bookkeeping of the last update.
  // `motion` is the one passed to the last update_solid_map() (or initialise()); the links see
  // its positions and the two-cycle mean velocity (grains.wall_motion()).
  void links(lbm::Lattice<T>& lat, MovingGrains<T>& grains, const BodyMotion& motion,
             BodyForces& forces) const {
    grain_fill_(lat, grains.grid(), grains.grain_links(), grains.n_links(),
                grains.wall_motion(motion), forces);
    grains.take_bookkeeping(forces);
  }
  // Stage 5.
  void update_solid_map(lbm::Lattice<T>& lat, MovingGrains<T>& grains,
                        const BodyMotion& motion) const {
    grains.update(lat, motion);
  }

  // One whole coupled step, stages 1-5 in the order above. Callables:
  //   boundary_static(): stage 1;  stream_collide(): kernel + swap;
  //   dem(const BodyForces& grain_forces_lu): the n_s DEM sub-steps with the held force;
  //   motion(): the grains' BodyMotion after the DEM cycle (lattice units).
  template <class Static, class Kernel, class Dem, class Motion>
  void step(lbm::Lattice<T>& lat, MovingGrains<T>& grains, BodyForces& grain_forces,
            Static&& boundary_static, Kernel&& stream_collide, Dem&& dem, Motion&& motion) const {
    boundary_static();
    links(lat, grains, motion(), grain_forces);
    stream_collide();
    dem(std::as_const(grain_forces));
    update_solid_map(lat, grains, motion());
  }

 private:
  WallFillFn<T> fill_;
  GrainFillFn<T> grain_fill_;
};

}  // namespace je::coupling
