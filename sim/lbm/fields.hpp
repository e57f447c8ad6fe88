#pragma once
// [SECTION] Initialisation and derived fields (computed on request only, never every step).
//
// All outputs are lattice units over [0,nx)x[0,ny), row-major (j*nx + i), NaN on solid cells.
// rho and u come from the post-collision src populations at the cell (collision conserves rho;
// with Guo forcing sum c f* = rho u + F/2, so u = (sum c f* - F/2)/rho is the half-force
// velocity of Guo 2002). Pressure p_lu = (rho - 1)/3.
// Stress needs PRE-collision populations, which are pulled: f_i(x) = src_i(x - c_i). So call
// deviatoric_stress() with the ghost slots current (DomainBoundary/SolidLinks/wrap applied on
// src since the last swap), i.e. right before the next kernel call.
#include <functional>

#include "sim/lbm/collision.hpp"

namespace je::lbm {

// f_i = f_i^eq(rho, u) in every cell including the halo (so the first pull is sane) and in
// both copies.
template <class T>
void init_equilibrium(Lattice<T>& lat, double rho, double ux, double uy);

// Per-cell version: fn(x, y, rho, ux, uy) for x in [0,nx), y in [0,ny); halo gets rho = 1, u = 0.
using InitFn = std::function<void(int x, int y, double& rho, double& ux, double& uy)>;
template <class T>
void init_equilibrium(Lattice<T>& lat, const InitFn& fn);

// Density and half-force-corrected velocity; any of the pointers may be null.
template <class T>
void macroscopic(const Lattice<T>& lat, const CollisionParams& p, float* rho, float* ux,
                 float* uy);

// Vorticity w = dv/dx - du/dy by central differences on (ux, uy) of size nx*ny; one-sided next
// to solids / domain edges, 0 where a cell has no fluid neighbour along an axis. NaN on solids.
void vorticity(int nx, int ny, const std::uint8_t* flags_with_halo, const float* ux,
               const float* uy, float* w);

// Deviatoric viscous stress from the non-equilibrium part of the pulled populations
// (Krueger et al. 2017, "The Lattice Boltzmann Method", Springer: viscous stress with the
// Guo-forcing correction term):
//   sigma_ab = -(1 - s_nu/2) [Pi^neq_ab - tr/2 delta_ab] - (1 - s_nu/2)/2 (F_a u_b + u_a F_b)^dev
// with s_nu = 1/tau for BGK, TRT (the symmetric rate sets the viscous stress) and MRT (the
// p_xx, p_xy moments relax with s_nu). Outputs sxx (= -syy) and sxy, lattice units
// (rho0 (dx/dt)^2). Strain rate S_ab = sigma_ab / (2 rho nu). Wall shear stress on a wall with
// normal y is sxy at the first fluid cell (first-order location; half a cell off the wall).
template <class T>
void deviatoric_stress(const Lattice<T>& lat, const CollisionParams& p, float* sxx, float* sxy);

// Total mass over fluid cells of src, double accumulation: per-row sums then a fixed-order
// sum, so the result does not depend on the thread count.
template <class T>
double total_mass(const Lattice<T>& lat);

// Mass flux (lattice units, per unit depth) through column x (sum over fluid cells of rho u_x,
// half-force corrected) and through row y (sum of rho u_y). In steady flow the column flux is
// the same for every x: inflow = outflow checks.
template <class T>
double mass_flux_column(const Lattice<T>& lat, const CollisionParams& p, int x);
template <class T>
double mass_flux_row(const Lattice<T>& lat, const CollisionParams& p, int y);

}  // namespace je::lbm
