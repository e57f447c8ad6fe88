#pragma once
// [SECTION] MovingGrains<T>: solid map, links, refill and momentum bookkeeping of DEM grains.
//
// Each LBM step (after the DEM sub-steps) update() re-marks the cells of the grains that need it
// and rebuilds their links, touching only the bounding box of each such grain (never a
// full-lattice sweep, no allocation once the buffers have grown):
//  Work only where a grain's boundary can have crossed a lattice link since the last update:
//  * Cover (cells, refill, bookkeeping) recomputed when the grain moved at least its margin
//    since its cover was last computed (margin: lower bound of the distance of the nearest cell
//    centre to its circle then, so a smaller move cannot change its cover), when its radius
//    changed, or when a cell released inside its circle by a neighbour may be taken over. Most
//    recomputed covers come out the same (the margin is a lower bound): those grains keep their
//    links and only re-fraction them (below). Cost ~(2 r_h + 3)^2 cell tests.
//  * Links rebuilt (which (x_f, q), from the cover and the flags) only for grains whose cover
//    changed or with a cell within 2 cells of them that changed state (fluid node at distance
//    1, Bouzidi second node at distance 2). Cost 8 x covered cells tests + one wall fraction
//    per link (~100 links at r_h = 2.5-5).
//  * Links re-fractioned (same (x_f, q), new wall fractions and Bouzidi branches) when the grain
//    moved more than relink_tolerance since its links' fractions were computed (fractions are
//    then off by at most that much). Cost one wall fraction per link.
//  * The links are kept per grain, compiled for the fill (link.hpp, GrainLink): no flattening
//    per update; links() builds the flat LinkSet on request (diagnostics, tests).
//  A bed at rest costs ~nothing (one distance test per grain).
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
//  * Wall velocity seen by the fluid (links and refill): wall_motion(), the MEAN of the
//    end-of-cycle velocities of the last two cycles, (U_n + U_{n-1}) / 2. Why: a grain resting
//    on a wall (or on another grain) leaves a 1-cell fluid gap between two bounce-back surfaces;
//    its populations bounce across it with a 2-step period, an undamped (collision-invariant)
//    lattice mode. Fed with the raw U_n, the explicit coupling closes a loop at the Nyquist
//    frequency of the LBM step (grain velocity alternating +/- each step pumps that mode, whose
//    force response near a wall is ~10^2-10^4 x the bulk one, > 2 m per unit velocity): the
//    grain and the gap cell then blow up together (tests/coupling/test_resting_bed.cpp). The
//    two-cycle mean has a zero at that frequency and lags by half a step only (O(dt dU/dt)).
//  * Guard: a grain moving more than max_cells_per_step cells in one LBM step throws
//    je::InstabilityError (grain id, speed, limit, fix in SI).
//  * Domain edges: cells beyond a closed edge are skipped (the domain boundary owns them), so a
//    grain overlapping a wall, an inlet or leaving the domain never crashes; it is reported once
//    in warnings() (inlet segments are given by the caller).
// Determinism: per-grain work in parallel (MovingGrainsOptions::parallel_grains) writes only
// per-grain buffers; all changes of the shared flags/owner/populations are applied serially in
// grain order, so any thread count gives the same bits (tests/coupling/test_grain_fill.cpp).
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
  // A grain that moved less than this (lattice lengths) since its last rebuild keeps its links
  // (Bouzidi fractions then off by at most this much); 0: rebuild every grain every step.
  double relink_tolerance = 1e-3;
  bool refill_nonequilibrium = true;  // false: plain f^eq(rho_bar, u_w) refill
  // Above this many grains to rebuild or re-fraction in one update the per-grain passes run in
  // parallel (per-grain buffers, shared state changed serially in grain order: same bits at any
  // thread count). Below, an OpenMP fork/join is not repaid (the work is ~1-3 us per grain).
  // Measured on the quiet 2-core machine, paper-scale onset bed after 200 steps (300-660 grains
  // re-fractioned per update), `jeterosion bench --only coupled` side by side, twice:
  // coupling.solid_map 0.46-0.48x the bulk kernel with 1024 (serial there), 0.28-0.29x with 64;
  // the whole coupled step 2-11 % faster. (On the loaded machine of an earlier session the
  // parallel passes were slower, 6.5-7.3 vs 1.6-2.7 ms per update: a join waits for a
  // descheduled thread.)
  std::size_t parallel_grains = 64;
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

  // The links of all grains as one LinkSet (built on request from the per-grain lists, for
  // diagnostics and tests; the step's fill reads grain_links()).
  const LinkSet& links() const;
  // Per grain, its compiled links (link.hpp, GrainLink), and their total count.
  const std::vector<std::vector<GrainLink>>& grain_links() const { return grain_links_; }
  std::size_t n_links() const { return n_links_; }
  const Grid& grid() const { return grid_; }
  // The motion the links see: positions and radii of `m` (the motion last passed to update()
  // or initialise()), velocities (m + velocities of the cycle before) / 2; see above.
  const BodyMotion& wall_motion(const BodyMotion& m);
  // Grains rebuilt by the last update() (diagnostics, tests).
  std::size_t rebuilt_last_update() const { return rebuilt_; }
  // Adds the pending Aidun bookkeeping impulses to `forces` (lattice units) and clears them.
  void take_bookkeeping(BodyForces& forces);
  const BodyForces& pending_bookkeeping() const { return pending_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t covered_cells(std::size_t grain) const { return covered_[grain].size(); }
  std::size_t bytes_allocated() const;

  // The state a restart needs (sim/io/checkpoint.hpp); links_ is rebuilt on request.
  template <class A>
  void checkpoint(A& a) {
    a(owner_, covered_, scratch_, grain_links_, clipped_, warned_, dirty_, todo_, relink_, full_, mark_, same_,
      built_x_, built_y_, built_r_, margin_, link_x_, link_y_, released_, prev_x_, prev_y_, last_ux_, last_uy_,
      last_omega_, prev_ux_, prev_uy_, prev_omega_, pending_.fx, pending_.fy, pending_.tz, n_links_, warnings_,
      rebuilt_);
    links_stale_ = true;
  }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;  // owner_: no grain
  // Per-grain passes (grain_geometry.cpp).
  bool cover_of(std::size_t b, const BodyMotion& m, const std::uint8_t* flags);
  void links_of(std::size_t b, const BodyMotion& m, const std::uint8_t* flags);
  void relink_of(std::size_t b, const BodyMotion& m);
  void rebuild(lbm::Lattice<T>& lat, const BodyMotion& m, bool first);
  void mark_neighbours_dirty(std::uint32_t cell, bool released, const BodyMotion& m);
  void guard(const BodyMotion& m) const;
  void report_edges(const BodyMotion& m);

  Grid grid_;
  MovingGrainsOptions opt_;
  std::vector<std::uint32_t> owner_;                   // per cell (with halo)
  std::vector<std::vector<std::uint32_t>> covered_;    // per grain, sorted cell indices
  std::vector<std::vector<std::uint32_t>> scratch_;    // per grain, new cover
  std::vector<std::vector<GrainLink>> grain_links_;    // per grain
  std::vector<std::uint8_t> clipped_, warned_;
  std::vector<std::uint8_t> dirty_;                    // 1: rebuild links now, 2: cover next step
  std::vector<std::uint32_t> todo_;                    // grains rebuilt this update
  std::vector<std::uint32_t> relink_;                  // grains only re-fractioned (relink_of)
  std::vector<std::uint32_t> full_;                    // grains whose links are rebuilt
  std::vector<std::uint8_t> mark_, same_;              // scratch per grain (0 between updates)
  std::vector<double> built_x_, built_y_, built_r_, margin_;  // cover state at the last rebuild
  std::vector<double> link_x_, link_y_;                // position of the last link fractions
  struct Released { std::uint32_t cell, grain; };
  std::vector<Released> released_;
  std::vector<double> prev_x_, prev_y_;
  std::vector<double> last_ux_, last_uy_, last_omega_;  // velocities passed to the last update
  std::vector<double> prev_ux_, prev_uy_, prev_omega_;  // ... and to the one before
  BodyMotion wall_;                                     // wall_motion() buffer
  BodyForces pending_;
  std::size_t n_links_ = 0;
  mutable LinkSet links_;  // links(): built on request
  mutable bool links_stale_ = true;
  std::vector<std::string> warnings_;
  std::size_t rebuilt_ = 0;
};

extern template class MovingGrains<float>;
extern template class MovingGrains<double>;

}  // namespace je::coupling
