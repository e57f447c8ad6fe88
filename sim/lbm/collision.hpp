#pragma once
// [SECTION] Fused pull stream-collide kernels: {BGK, TRT, MRT} x {NoForce, GuoForce} x {float, double}.
//
// Physics (lattice units, dx = dt = 1, c_s^2 = 1/3, rho0 = 1):
//  * BGK: f*_i = f_i - (f_i - f_i^eq)/tau, nu = (tau - 1/2)/3.
//  * TRT (Ginzburg, Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3:427): symmetric part
//    relaxed with w+ = 1/tau (sets nu), antisymmetric with w- from the magic parameter
//    Lambda = (1/w+ - 1/2)(1/w- - 1/2). Lambda = 3/16: half-way bounce-back Poiseuille exact for
//    any tau; 1/4 (default): best stability.
//  * MRT (Lallemand & Luo 2000, PRE 61:6546, Eq. 7 order):
//    m = M f, m* = m - S (m - m^eq) + (I - S/2) m_F, f* = M^-1 m* with
//    M^-1 = M^T diag(1/9,1/36,1/36,1/6,1/12,1/6,1/12,1/4,1/4), written out in straight-line code.
//    S = diag(0, s_e, s_eps, 0, s_q, 0, s_q, s_nu, s_nu), s_nu = 1/tau. magic_sq sets
//    s_q = 8(2 - s_nu)/(8 - s_nu) (equivalent to TRT Lambda = 3/16).
//  * Guo, Zheng & Shi 2002 (PRE 65:046308) forcing for a uniform body force F (force density,
//    lattice units): u = (sum f c + F/2)/rho in f^eq, source (1 - w/2) w_i[3(c-u) + 9(c.u)c].F
//    relaxed per moment (TRT: symmetric/antisymmetric parts with w+/w-; MRT: (I - S/2) m_F).
//  * Equilibria are the compressible second-order ones (rho in front of everything).
//
// Kernel contract (sim/lbm/lattice.hpp): reads src_i(x - c_i) for all x in [0,nx)x[0,ny)
// (halo and ghost slots must be filled beforehand: wrap_periodic / DomainBoundary::apply /
// SolidLinks::apply), writes dst_i(x) for those cells only, and does NOT swap; the caller calls
// Lattice::swap() (or use step()). Cells flagged kSolid are streamed but not collided
// (dst = pulled values), so their ghost content stays finite whatever it is. The SIMD loop
// computes every cell as fluid; a fix-up pass stores the pulled values into the solid cells of
// the rows that have any (the flag byte is read once per cell, outside the SIMD loop).
// Cost: memory bound, 144 B/node (double) or 72 B/node (float) plus 72/36 B of write-allocate
// with regular stores, plus 1 flag byte; OpenMP static schedule over rows in round-robin chunks
// of 4 rows (a bed band is split between the threads), each thread writes only its own rows ->
// results are bit-identical for any thread count.
#include "sim/lbm/lattice.hpp"

namespace je::lbm {

enum class Collision { Bgk, Trt, Mrt };

struct CollisionParams {
  Collision model = Collision::Bgk;
  double tau = 0.6;            // s_nu = 1/tau; nu_lu = (tau - 1/2)/3
  double trt_lambda = 0.25;    // TRT magic parameter
  double s_e = 1.64, s_eps = 1.54, s_q = 1.9;  // MRT rates (LL2000 optimum)
  bool magic_sq = false;       // MRT: s_q = 8(2 - s_nu)/(8 - s_nu)
  double force_x = 0, force_y = 0;  // uniform body force density, lattice units
};

// Rates actually used by the MRT kernel (resolves magic_sq); handy for tests and output.
double mrt_s_q(const CollisionParams& p);
// TRT antisymmetric rate w- from Lambda and tau.
double trt_omega_minus(const CollisionParams& p);
bool has_force(const CollisionParams& p);

template <class T>
using StreamCollideFn = void (*)(Lattice<T>&, const CollisionParams&);

// Picks the variant once (GuoForce iff force nonzero). Throws je::InputError for tau <= 1/2
// or rates outside (0, 2).
template <class T>
StreamCollideFn<T> pick_stream_collide(const CollisionParams& p);

// The same kernels (same bits) writing dst with streaming (non-temporal) stores through a
// per-thread L1 buffer, for `jeterosion bench`; nullptr where the build has no such stores.
// The product uses pick_stream_collide: streaming stores did not gain >= 5 % on the development
// machine (docs/benchmarks.md).
template <class T>
StreamCollideFn<T> pick_stream_collide_streaming(const CollisionParams& p);

// Periodic wrap (pre-stream): copies the post-collision src values of the opposite edge into
// the halo for each periodic axis, corners included when both are periodic. O(perimeter).
// Call BEFORE wall/inlet/outlet links, which overwrite the halo slots they own.
template <class T>
void wrap_periodic(Lattice<T>& lat, bool periodic_x, bool periodic_y);

// Convenience for fully periodic boxes: wrap both axes, kernel, swap.
template <class T>
void step_periodic(Lattice<T>& lat, StreamCollideFn<T> fn, const CollisionParams& p);

}  // namespace je::lbm
