#pragma once
// [SECTION] Wall schemes (pre-stream ghost fill) fused with the momentum exchange.
//
// For each link (x_f, i) of a body, i into the solid, ibar = opp(i), f* = post-collision src,
// the population that streams back into x_f is written into the ghost slot
// src_ibar(x_f + c_i) (Lattice<T> contract) BEFORE the fused kernel:
//  * Bouzidi, Firdaouss & Lallemand 2001 (Phys. Fluids 13:3452, Eqs. 5a/5b), linear
//    interpolated bounce-back with the moving-wall term (Lallemand & Luo 2003, JCP 184:406):
//      q <  1/2: f_ibar = 2q f*_i(x_f) + (1-2q) f*_i(x_f - c_i) - 6 w_i rho0 c_i.u_w
//      q >= 1/2: f_ibar = f*_i(x_f)/(2q) + (2q-1)/(2q) f*_ibar(x_f) - (3/q) w_i rho0 c_i.u_w
//    falling back to simple bounce-back when x_f - c_i is not fluid (q < 1/2 branch only; narrow
//    gaps between grains), as HemeLB does. Second order for any q; Couette is exact.
//  * Simple: half-way bounce-back f_ibar = f*_i(x_f) - 6 w_i rho0 c_i.u_w, whatever q
//    (staircase geometry, first order in the wall position); the cheap option.
// rho0 = 1 in the wall term (lattice units, weakly compressible; Lallemand & Luo 2003).
// Wall velocity at the wall point x_b = x_f + q c_i: u_w = U + Omega x (x_b - X).
//
// Momentum exchange, Galilean-invariant form of Wen, Zhang, Tu, Wang & Fang 2014 (JCP 266:161):
//   F = sum_links [(c_i - u_w) f*_i(x_f) - (c_ibar - u_w) f_ibar(x_f, t+1)],
//   T = sum_links (x_b - X) x dF.
// Why this form: Ladd's / Mei's F = sum c_i (f*_i + f_ibar) counts the mass that a moving wall
// pushes through the link (f*_i - f_ibar ~ 6 w_i rho c_i.u_w) as momentum, which gives a
// spurious force proportional to the body velocity; Wen's form removes it by measuring the
// momentum relative to the wall, so the force on a body at rest in a flow at -U equals the
// force on the body moving at U in fluid at rest (tested).
// Reference pressure: the populations carry the lattice reference density rho0 = 1, i.e. a
// pressure rho0 c_s^2 = 1/3 (in SI rho_f c_s^2, tens of kPa) that is no physical load: each
// link's share of it, 2 w_i rho_ref c_i, is subtracted from dF (and from its torque). Summed
// over a closed surface that share is exactly zero (links along +c_i and -c_i pair up), so a
// fully wetted body is unchanged to round-off. A body whose surface is only partly wetted (a
// grain whose cells touch the domain edge, another grain's cells or static solid) would
// otherwise get rho c_s^2 times its dry projected length: ~0.05-1.7 lattice force units per
// grain at r_h ~2.5 cells, 10^2-10^4 x the buoyant weight of a bed grain, which threw the
// grains of a bed at rest. rho_ref (LinkSet::local_reference):
//  * static sets (walls, obstacles, fixed beds): rho_ref = rho0 = 1, so the forces on all the
//    surfaces closing a fluid region still sum to its exact momentum change;
//  * moving grains: rho_ref = the body's mean wall density sum(f*_i + f_ibar) / sum(2 w_i), so
//    a uniform pressure level (e.g. the slow density rise of a closed box fed by an inlet) puts
//    no force on a partly dry grain either: the dry part is taken at the mean wetted pressure.
// (The fluid carries no hydrostatic pressure either; body_force.hpp.)
// Output per body, lattice units, overwriting `out` for the bodies of this set.
//
// Determinism: each body is summed by one thread in link order (OpenMP over bodies); ghost
// slots are disjoint, so any thread count gives identical bits.
// Cost: one pass over the links, ~5 loads + 1 store of T per link, no allocation. Threads only
// above 4096 links: an OpenMP region costs more than a few hundred links on a loaded machine.
#include <vector>

#include "sim/coupling/body_motion.hpp"
#include "sim/coupling/link.hpp"
#include "sim/lbm/lattice.hpp"

namespace je::coupling {

enum class WallScheme { Bouzidi, Simple };

template <class T>
using WallFillFn = void (*)(lbm::Lattice<T>& lat, const LinkSet& links, const BodyMotion& motion,
                            BodyForces& out);

template <class T>
void fill_bouzidi(lbm::Lattice<T>& lat, const LinkSet& links, const BodyMotion& motion,
                  BodyForces& out);
template <class T>
void fill_simple(lbm::Lattice<T>& lat, const LinkSet& links, const BodyMotion& motion,
                 BodyForces& out);

// Chosen once per scene (no per-link test of a run-time option).
template <class T>
WallFillFn<T> pick_wall_fill(WallScheme scheme);

// The same fill and momentum exchange over moving grains' compiled links (link.hpp,
// GrainLink; links[b] are grain b's, built by MovingGrains). Same formulas as above, with the
// Bouzidi branch chosen by the link's kind instead of a test on delta, and the coefficients
// written with one division per link (1/(2q) times f*_i instead of f*_i / (2q)): ghosts and
// forces equal those of fill_bouzidi over the same links to round-off (tested), summed in the
// same link order. Per link: 3 loads + 1 store of T, no branch, ~40 flops.
// Memory: a grain's links touch ~9 population arrays x ~15 rows, too many streams for the
// hardware prefetcher, so the loads wait on memory; the populations of the links of the grain
// two places ahead are prefetched in software. Measured on the paper bed (2,494 grains,
// 251,784 links, 1 thread, loaded shared machine): 27 ns/link without the prefetch, 10.5 with,
// 7-8 with the populations in cache (the arithmetic bound).
// Threads above `n_links` > 4096 (OpenMP over grains, each grain summed by one thread).
template <class T>
using GrainFillFn = void (*)(lbm::Lattice<T>& lat, const Grid& grid,
                             const std::vector<std::vector<GrainLink>>& links,
                             std::size_t n_links, const BodyMotion& motion, BodyForces& out);

template <class T>
GrainFillFn<T> pick_grain_fill(WallScheme scheme);

}  // namespace je::coupling
