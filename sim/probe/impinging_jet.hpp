#pragma once
// [SECTION] impinging jet probes: paper Section 3.2, Figures 7-9.
//
// Centreline (Fig. 7): u from the nozzle (h = 0) to the surface (h = H, H = nozzle height
// above the surface top under the axis) against the paper's eq. (6), credited to Beltaos &
// Rajaratnam 1977:  u_m = 5.5 U_j sqrt(1 - h/H) sqrt(b/H),  valid for 0.75 <= h/H <= 1.
// U_j is passed by the caller; for consistency with free_jet.hpp pass the MEAN exit velocity
// ((2/3) u_peak for the paper's Poiseuille inlet). Because u -> 0 at the wall, the deviation
// is reported as RMS(u - u_eq6) / U_j over the valid range, not as a relative error.
//
// Surface profiles (Fig. 8): speed, pressure and shear stress sampled along a line that follows
// the granular surface elevation y_s(x) (from the grain module) plus a clearance of 1-2 cells,
// so the samples sit in the fluid just above the top grains.
//
// Per-grain hot spots (Fig. 9): for each surface grain, the largest |grad p| and the largest
// shear stress on a ring of radius r_h + 1.5 dx around its centre (r_h = hydraulic factor x R,
// the radius the lattice sees), i.e. in the first fluid cells outside the solid; the
// momentum-exchange hydraulic force magnitude is carried through. The paper reports a "strong
// correlation" between the three: we give the pairwise Pearson coefficients and where each
// peaks. 1.5 dx keeps every bilinear corner (<= sqrt 2 dx from the sample) outside r_h.
//
// Cost: per frame; O(nx ny) once for |grad p| (and shear if derived), then
// (grains x ring points) bilinear reads.
#include <cstddef>
#include <span>
#include <vector>

#include "sim/probe/cell_field.hpp"
#include "sim/probe/jet_geometry.hpp"

namespace je::probe {

// ---- centreline ------------------------------------------------------------------------
struct ImpingingCentreline {
  double H = 0, U_j = 0, b = 0;
  std::vector<double> h, h_over_H, u;  // samples from the nozzle to the surface
  std::vector<double> u_eq6;           // eq. (6) where 0.75 <= h/H <= 1, NaN elsewhere
  double rms_dev_eq6 = 0;              // RMS(u - u_eq6) / U_j over the valid range
  std::size_t n_eq6 = 0;               // samples in the valid range (finite u)
};

double u_m_eq6(double U_j, double h, double H, double b);  // NaN outside 0.75 <= h/H <= 1

// n_samples equally spaced h in [0, H] (both ends included). Solid samples are NaN.
ImpingingCentreline sample_impinging_centreline(const CellField& field, JetVelocity component,
                                                const JetGeometry& geometry, double H,
                                                double U_j, std::size_t n_samples);

// ---- profiles just above the surface ----------------------------------------------------
struct SurfaceProfiles {
  std::vector<double> x, x_over_H, y;       // sample points (m; x/H from the jet axis)
  std::vector<double> speed, pressure, shear;  // m/s, Pa (minus p_ref), Pa
};

// x and y_surface: the surface elevation profile (same length, m); samples at
// (x[k], y_surface[k] + clearance). `shear` is any SI shear-stress field (e.g. the solver's
// |sigma_xy| deviatoric stress), or the one from shear_stress_from_velocity().
SurfaceProfiles sample_surface_profiles(const CellField& speed, const CellField& pressure,
                                        const CellField& shear, std::span<const double> x,
                                        std::span<const double> y_surface, double clearance,
                                        double axis_x, double H, double p_ref = 0);

// Same, the shear derived from the velocity gradient with mu = rho_f nu
// (field_derivatives.hpp), for solvers that do not export their stress.
SurfaceProfiles sample_surface_profiles(const CellField& speed, const CellField& pressure,
                                        const CellField& ux, const CellField& uy, double mu,
                                        std::span<const double> x,
                                        std::span<const double> y_surface, double clearance,
                                        double axis_x, double H, double p_ref = 0);

// ---- per-grain hot spots ----------------------------------------------------------------
struct SurfaceGrains {
  std::span<const std::size_t> ids;        // grain ids (the grain module's numbering)
  std::span<const double> x, y, r;         // centre (m), contact radius R (m)
  std::span<const double> force;           // |F_hydro| from momentum exchange (N/m)
  double hydraulic_factor = 0.8;           // r_h / R (paper Table 1)
  std::span<const std::size_t> prominent;  // ids of the prominent grains (carried through)
};

// Largest finite value of `f` on a ring of `radius` around `centre`, n_points equally spaced
// starting at angle 0 (+x). NaN if every ring point is solid/outside.
double ring_maximum(const CellField& f, double cx, double cy, double radius,
                    std::size_t n_points);

// Ring points: one per half cell of circumference, at least 16: the hot spot of a grain is
// a few cells wide, so half-cell spacing resolves it. Chosen once per grain.
std::size_t ring_points_for(double radius, double dx);

inline constexpr std::size_t kNoGrain = std::size_t(-1);

struct GrainHotSpots {
  std::vector<std::size_t> ids;
  std::vector<double> x_over_H;    // (x - axis_x) / H
  std::vector<double> max_grad_p;  // Pa/m on the ring
  std::vector<double> max_shear;   // Pa on the ring
  std::vector<double> force;       // N/m
  double corr_gradp_shear = 0, corr_gradp_force = 0, corr_shear_force = 0;  // Pearson
  // Id and x/H of the grain where each quantity peaks (first grain on ties);
  // kNoGrain and NaN when no grain has a finite value.
  std::size_t peak_gradp_id = 0, peak_shear_id = 0, peak_force_id = 0;
  double peak_gradp_x_over_H = 0, peak_shear_x_over_H = 0, peak_force_x_over_H = 0;
  std::vector<std::size_t> prominent;
};

// `pressure` in Pa (|grad p| is derived here once); `shear` an SI shear-stress field.
GrainHotSpots analyse_grain_hot_spots(const CellField& pressure, const CellField& shear,
                                      const SurfaceGrains& grains, double axis_x, double H);

// Same, the shear derived from the velocity gradient with mu = rho_f nu.
GrainHotSpots analyse_grain_hot_spots(const CellField& pressure, const CellField& ux,
                                      const CellField& uy, double mu,
                                      const SurfaceGrains& grains, double axis_x, double H);

}  // namespace je::probe
