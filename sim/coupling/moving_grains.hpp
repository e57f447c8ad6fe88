#pragma once
// [SECTION] MovingGrains<T>: solid map, links, refill and momentum bookkeeping of DEM grains.
//
// Each LBM step (after the DEM sub-steps) update() re-marks the cells of every grain and
// rebuilds its links, touching only the bounding box of each grain (never a full-lattice
// sweep): cost ~ (2 r_h + 3)^2 cells per grain, e.g. ~150 cell tests at r_h = 5 cells.
//  * Owner map (4 B/cell, the only per-cell array here): which grain covers a cell; cells that
//    are solid with no owner belong to static geometry and are never touched.
//  * Covered cells (fluid -> solid): Aidun, Lu & Ding 1998 (JFM 373:287) bookkeeping: the
//    fluid momentum rho u of the node (from its post-collision populations) is added to the
//    grain, so momentum is conserved and the force does not spike at lattice-line crossings.
//  * Released cells (solid -> fluid), refill (Fang et al. 2002, PRE 65:051925 + non-equilibrium
//    part): f_i = f_i^eq(rho_bar, u_w) + [f*_i - f_i^eq(rho, u)](x_f), rho_bar the mean density of
//    the fluid neighbours, u_w = U + Omega x (x - X) the grain velocity at the node, x_f the
//    fluid neighbour along the outward normal (its non-equilibrium part carries the local
//    strain rate; it has zero mass and momentum). Bookkeeping: -rho_bar u_w per released node.
//    The bookkeeping impulses (lattice momentum per step = force) are kept per grain and added
//    to the momentum-exchange force of the next links() call (take_bookkeeping()).
//  * Guard: a grain moving more than max_cells_per_step cells in one LBM step throws
//    je::InstabilityError (grain id, speed, limit, fix in SI).
//  * Domain edges: cells beyond a closed edge are skipped (the domain boundary owns them), so a
//    grain overlapping a wall, an inlet or leaving the domain never crashes; it is reported once
//    in warnings() (inlet segments are given by the caller).
// Determinism: per-grain work in parallel writes only per-grain buffers; all changes of the
// shared flags/owner/populations are applied serially in grain order.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/scale.hpp"
#include "sim/coupling/body_motion.hpp"
#include "sim/coupling/link.hpp"
#include "sim/lbm/lattice.hpp"

namespace je::coupling {

struct Segment {  // lattice coordinates (e.g. an inlet on the domain edge)
  double x0, y0, x1, y1;
};

struct MovingGrainsOptions {
  double max_cells_per_step = 0.5;  // guard (fraction of a cell per LBM step)
  bool refill_nonequilibrium = true;  // false: plain f^eq(rho_bar, u_w) refill
  LatticeScale scale;                 // only for SI in the diagnostics
  std::vector<Segment> inlets;        // a grain touching one is reported
};

template <class T>
class MovingGrains {
 public:
  MovingGrains() = default;
  MovingGrains(const Grid& grid, MovingGrainsOptions opt);

  // First marking and links, no refill, no bookkeeping, no guard. motion.r = hydraulic radius.
  void initialise(lbm::Lattice<T>& lat, const BodyMotion& motion);
  // Cover/uncover, refill, bookkeeping, links for the new positions (end of the DEM cycle).
  void update(lbm::Lattice<T>& lat, const BodyMotion& motion);

  const LinkSet& links() const { return links_; }
  // Adds the pending Aidun bookkeeping impulses to `forces` (lattice units) and clears them.
  void take_bookkeeping(BodyForces& forces);
  const BodyForces& pending_bookkeeping() const { return pending_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t covered_cells(std::size_t grain) const { return covered_[grain].size(); }
  std::size_t bytes_allocated() const;

 private:
  void mark_and_link(lbm::Lattice<T>& lat, const BodyMotion& m, bool first);
  void guard(const BodyMotion& m) const;
  void report_edges(const BodyMotion& m);

  Grid grid_;
  MovingGrainsOptions opt_;
  std::vector<std::uint32_t> owner_;                   // per cell (with halo)
  std::vector<std::vector<std::uint32_t>> covered_;    // per grain, sorted cell indices
  std::vector<std::vector<std::uint32_t>> scratch_;    // per grain, new cover
  std::vector<std::vector<Link>> grain_links_;         // per grain
  std::vector<std::uint8_t> clipped_, warned_;
  struct Released { std::uint32_t cell, grain; };
  std::vector<Released> released_;
  std::vector<double> prev_x_, prev_y_;
  BodyForces pending_;
  LinkSet links_;
  std::vector<std::string> warnings_;
};

extern template class MovingGrains<float>;
extern template class MovingGrains<double>;

}  // namespace je::coupling
