#pragma once
// [SECTION] Domain boundaries and fixed solids as static link lists (built once, applied
// before each fused kernel: the "pre-stream fill" of sim/lbm/lattice.hpp).
//
// A link is (fluid cell x_f, direction i) with x_f + c_i outside the fluid. It writes the
// ghost slot src_{opp i}(x_f + c_i) that the kernel pulls into x_f. Cost: O(boundary length),
// independent of the bulk; 12-16 B per link.
//
//  * Wall (half-way bounce-back, He et al. 1997 J. Stat. Phys. 87:115; wall half-way between
//    the last cell centre and the halo): src_opp(x_f + c_i) = src_i(x_f) - 6 w_i rho0 c_i.u_w,
//    u_w the (tangential) wall velocity of the side, 0 by default. rho_w = rho0 = 1: this keeps
//    the wall term linear and the inflow rate independent of the local pressure (Ladd 1994).
//  * Inlet segment (velocity by the same moving-wall bounce-back): u_w = u_peak * profile(s)
//    pointing into the domain, s in [0,1] the position across the segment where the link
//    crosses the side (the cell centre of x_f for the normal link, the cell face for the two
//    diagonals: the wall velocity of a moving bounce-back wall is the one at the link's
//    crossing), profile 4s(1-s) (Poiseuille) or 1 (Uniform). Mass inflow per link =
//    rho0 6 w_i |c_i.n| u_w exactly, per cell 2/3 u_w(centre) + 1/6 (u_w(left face) +
//    u_w(right face)) (Simpson's rule of the profile); the coefficients of each inlet are then
//    scaled so that the total inflow is exactly rho0 u_peak times the integral of the profile
//    (a segment end inside a cell otherwise costs ~0.05 %). The caller passes the current
//    peak velocity per inlet (ramps are its business).
//    Nozzle pressure (measured, free_jet_ci lattice, tau 0.533, 11-cell nozzle): the largest
//    2x2 checkerboard |p00 - p10 - p01 + p11|/4 is 1.0 % of 1/2 rho U^2 with TRT Lambda = 1/4
//    and 1.3 % with MRT magic s_q, but 9 % with MRT s_q = 1.9 and 6.5 % with BGK: these relax
//    the odd non-equilibrium moments at a rate near 2 (Lambda = (1/s_nu - 1/2)(1/s_odd - 1/2)
//    ~ 1e-3), so the grid-scale (staggered) part of the steady solution is hardly coupled to
//    the smooth part (Ginzburg, Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3:427) and
//    the sharp velocity gradients at the nozzle lips show as a standing cell-scale pattern that
//    no inlet rule removes (equilibrium, local-density and regularised inlets: 15-20 %). Jet
//    scenes should use TRT or MRT with mrt_magic_sq.
//  * Outlet: convective (Orlanski/Sommerfeld-type) condition on the populations, Lou, Guo & Shi
//    2013 (PRE 87:063301, "CBC"; Yang 2013), d f/dt + U d f/dn = 0, discretised implicitly:
//        f_cbc^new = (f_halo^old + lambda f_int^new) / (1 + lambda),
//    f_int the post-collision value of the inner cell (the fluid cell next to the halo cell
//    along the inner normal). lambda = max(0, u_n + c_s) (local outward normal velocity plus
//    the sound speed): an outgoing plane acoustic wave then leaves at its own speed (a
//    fixed-pressure outlet reflects it with coefficient -1; plain zero-gradient copying of the
//    incoming populations, d f/dn = 0, reflects +(sqrt 3 - 1)/(sqrt 3 + 1) = +0.27).
//    The result is blended with the equilibrium at rho0 and the inner velocity,
//        f_halo = (1 - k) f_cbc + k f^eq(rho0, u_inner),
//        k = min(1, kappa + beta_in max(0, -Ma_n) + beta_out max(0, Ma_n)),  Ma_n = u_n / c_s,
//    a partially non-reflecting outlet in the spirit of Poinsot & Lele 1992 (J. Comput. Phys.
//    101:104): the relaxation pins the pressure level, which a purely convective outlet leaves
//    floating (in steady state it is zero-gradient, d rho/dn = 0, and cannot carry a pressure
//    gradient: the level rises until the anchor balances the flux deficit, ~ grad(rho)/k).
//    kappa (SideSpec, default 0.005) acts on fluid at rest, so acoustic pulses still leave
//    (tests: residual ~3.5 % of the pulse); where fluid ENTERS (entrainment, backflow) k -> 1
//    within |Ma_n| = 1/beta_in (default 30, i.e. |u_n| ~ 0.02 lattice): a pressure inlet from
//    the ambient reservoir at rho0 with the velocity the interior gives it; where it leaves,
//    k grows with Ma_n (beta_out = 1): the pressure of an outflowing jet or channel is held
//    near rho0 at the rate the fluid crosses the boundary cell.
//    Stability: every halo value is a convex combination of the previous halo value, the
//    inner post-collision population and f^eq(rho0, u_inner) (k, lambda >= 0), so the outlet
//    cannot amplify anything, whatever the flow does at it (backflow, stagnant pores of a
//    granular bed cut by the side, separation).
//    History (why no extrapolation): an earlier version extrapolated the inner value with a
//    low-pass filtered normal gradient, f_int + G, G ~ f_int - f_int2, so that a steady
//    gradient passed the outlet. Extrapolating INCOMING populations from inside is a downwind
//    extrapolation (with pure streaming: g_{n+1} = 2 g_{n-1} - g_{n-2}, root -1.618): the
//    halo injects mass in proportion to the inner gradient, which the injected mass feeds.
//    Where nothing carries it away (the pores of a fixed bed at an open side, stagnant or
//    recirculating cells at the bed surface) the edge density grew e-fold every ~100-200
//    steps and the jet_fixed_bed scene blew up at the outlets (1,400-4,600 steps); in the
//    free jet the same loop gave a slow mass oscillation (outflow/inflow -3 % .. +4 %, period
//    ~20,000 steps).
//    Links: an outlet link whose inner cell is solid (a diagonal link behind a disk cut by the
//    side) or outside the domain (the corner link of two open sides) is a half-way bounce-back
//    wall; across a periodic side the inner cell is the wrapped image. Pores of a bed cut by
//    an open side stay open (they are stable now; closing them made the bed's side a wall).
//    State: one T per link (the previous halo value).
//  * Periodic: wrap_periodic() (collision.hpp) is called by apply() first; links of the other
//    kinds then overwrite the halo slots they own.
//  * Corners / segment ends: a link whose target lies outside two sides (a halo corner) takes
//    the kind of higher priority Wall > Inlet > Outlet > Periodic, so a wall always closes a
//    corner (no-slip corner) and each (x_f, i) gets exactly one link; an inlet link exists iff
//    the link crosses the side inside [start, end] of the segment (a crossing exactly on an
//    end counts half), so a nozzle in a wall meets the wall without gaps or double links.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "sim/lbm/lattice.hpp"

namespace je::lbm {

enum class SideKind { Wall, Outlet, Periodic };
struct SideSpec {
  SideKind left = SideKind::Wall, right = SideKind::Wall, bottom = SideKind::Wall,
           top = SideKind::Wall;
  // Tangential velocity of each wall side (lattice units; +x for bottom/top, +y for
  // left/right), indexed like InletSpec::side. Couette flow, lid-driven cavity.
  double wall_tangential_velocity[4] = {0, 0, 0, 0};
  // Outlet pressure anchoring in [0, 1] for fluid at rest: blend of the convective value with
  // f^eq(rho0, u_inner) (see the outlet notes above). 0 = purely convective (level floats),
  // 1 = fixed-pressure outlet (reflects acoustic waves fully).
  double outlet_pressure_relaxation = 0.005;
  // Growth of the anchoring with the normal Mach number of the inner cell, for entering
  // (backflow, entrainment) and leaving fluid: k = kappa + beta * |u_n| / c_s, capped at 1.
  double outlet_backflow_anchor = 30.0;
  double outlet_outflow_anchor = 1.0;
};

enum class Profile { Poiseuille, Uniform };
struct InletSpec {
  int side = 3;             // 0 left, 1 right, 2 bottom, 3 top
  double start = 0, end = 0;  // cell-face coordinate range along the side (x for bottom/top)
  Profile profile = Profile::Poiseuille;
};

template <class T>
class DomainBoundary {
 public:
  // flags (with halo, may be null): cells flagged solid get no links. Throws je::InputError
  // for unpaired periodic sides, inlets on periodic sides or outside the side.
  void build(int nx, int ny, const SideSpec& sides, const std::vector<InletSpec>& inlets,
             const std::uint8_t* flags = nullptr);
  // Pre-stream fill. inlet_peak_velocity_lu[k] is the current peak speed of inlet k (>= 0
  // flows into the domain). Not thread-parallel: O(perimeter).
  void apply(Lattice<T>& lat, std::span<const double> inlet_peak_velocity_lu);

  std::size_t wall_links() const { return walls_.size(); }
  std::size_t inlet_links() const { return inlets_.size(); }
  std::size_t outlet_links() const { return outlets_.size(); }
  std::size_t inlet_count() const { return n_inlets_; }
  std::size_t bytes_allocated() const;
  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp): the convective outlet's memory
    a(outlet_started_, outlet_prev_);
  }

 private:
  struct Link {          // bounce-back: src_opp(q)[to] = src_q[from] + coef
    std::uint32_t from, to;
    std::uint8_t q;
    T coef;
  };
  struct InletLink {     // src_opp(q)[to] = src_q[from] + coef * u_peak[inlet]
    std::uint32_t from, to;
    std::uint8_t q;
    std::uint16_t inlet;
    T coef;
  };
  struct OutletLink {    // convective outflow into slot (opp(q), to) from cell `inner`
    std::uint32_t to, inner;  // halo slot, inner cell (1 cell inward along the normal)
    std::uint8_t q_slot;
    std::int8_t nx, ny;  // outward normal
  };
  int nx_ = 0, ny_ = 0;
  bool periodic_x_ = false, periodic_y_ = false, outlet_started_ = false;
  double kappa_ = 0.005, beta_in_ = 30.0, beta_out_ = 1.0;
  std::size_t n_inlets_ = 0;
  std::vector<Link> walls_;
  std::vector<InletLink> inlets_;
  std::vector<OutletLink> outlets_;
  std::vector<T> outlet_prev_;  // previous halo value per outlet link
};

// Half-way bounce-back around cells flagged kSolid inside [0,nx)x[0,ny) (fixed staircase
// geometry). Links to halo cells are DomainBoundary's business. 12 B per link.
template <class T>
class SolidLinks {
 public:
  void build(const Lattice<T>& lat);
  void apply(Lattice<T>& lat) const;
  std::size_t links() const { return links_.size(); }
  std::size_t bytes_allocated() const { return links_.capacity() * sizeof(Link); }

 private:
  struct Link {
    std::uint32_t from, to;
    std::uint8_t q;
  };
  std::vector<Link> links_;
};

// Flags every cell whose centre (x + 0.5, y + 0.5) (lattice units) satisfies inside() as kSolid.
template <class T>
void mark_solid(Lattice<T>& lat, const std::function<bool(double x, double y)>& inside);

extern template class DomainBoundary<float>;
extern template class DomainBoundary<double>;
extern template class SolidLinks<float>;
extern template class SolidLinks<double>;

}  // namespace je::lbm
