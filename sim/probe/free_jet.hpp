#pragma once
// [SECTION] free jet probe and analysis: paper Section 3.1, Figures 3-5; docs/references.md §5.
//
// Physics. A laminar plane jet far from the nozzle is self-similar (Bickley 1937):
//   u = u_m sech^2(xi),  u_m = (3K^2/(32 nu x))^{1/3},  b_1/2 = 3.203 (nu^2 x^2/K)^{1/3},
// with x = h + lambda the distance from the virtual origin and K = int u^2 dx the conserved
// momentum flux (per unit density and depth). The paper compares its centreline decay with
//   eq. (2) 2D Poiseuille inlet: u_m = U_j (3/10)(5 Re_j)^{1/3} ((h+lambda)/b)^{-1/3}
//   eq. (3) 2D uniform inlet:    u_m = U_j 0.454 Re_j^{1/3}   ((h+lambda)/b)^{-1/3}
//   eq. (4) 3D round jet:        u_m = U_j (3/32) Re_j        ((h+lambda)/b)^{-1}
//   eq. (5) half-width:          b_u = 3.20 Re_j^{-2/3} b^{1/3} x^{2/3}   (b_u/h form, x = h)
// with Re_j = U_j b / nu. U_j is the MEAN exit velocity: eq. (2) is Bickley with
// K = (6/5) U_j^2 b, the flux of a Poiseuille exit of mean U_j (docs/references.md §5, checked),
// and the paper's inlet is Poiseuille with peak u_peak, so U_j = (2/3) u_peak. The same U_j is
// used for eqs. (3)-(5), as in the paper's Fig. 3 (one jet, three reference curves).
// Eq. (5) is evaluated at x = h + lambda (fitted), consistent with the other curves.
//
// Cost: sampling is (number of heights) x (profile points) bilinear reads; analysis O(same).
#include <cstddef>
#include <span>
#include <vector>

#include "sim/probe/cell_field.hpp"
#include "sim/probe/jet_geometry.hpp"
#include "sim/probe/statistics.hpp"

namespace je::probe {

// What the probe read from one velocity field.
struct FreeJetSamples {
  double dx = 0;                  // m, profile spacing (the field's cell size)
  std::vector<double> h;          // m from the nozzle, one entry per sampled height
  std::vector<double> u_m;        // m/s, centreline (axis) velocity at h
  std::vector<double> half_width; // m, b_1/2(h): mean of both sides; NaN if not found
  std::vector<double> offsets;    // m, x - axis_x of the profile points (symmetric, 0 included)
  std::vector<std::vector<double>> profiles;  // profiles[k][p]: u at (axis + offsets[p], h[k])
};

// Samples the centreline and a cross profile at each height in `h` (m from the nozzle),
// profile points at multiples of dx within +-profile_half_span of the axis.
FreeJetSamples sample_free_jet(const CellField& field, JetVelocity component,
                               const JetGeometry& geometry, std::span<const double> h,
                               double profile_half_span);

// Half-width of one profile: distance from the axis where u first falls below u_m/2 walking
// outward, linearly interpolated between the bracketing points; mean of both sides (one side
// if the other is cut by the profile end or a solid); NaN if neither side crosses.
double profile_half_width(std::span<const double> offsets, std::span<const double> u,
                          double u_m);

// Reference curves (SI). x is the distance used in the law (the analysis passes h + lambda).
double u_m_eq2_poiseuille(double U_j, double Re_j, double x, double b);
double u_m_eq3_uniform(double U_j, double Re_j, double x, double b);
double u_m_eq4_round(double U_j, double Re_j, double x, double b);
double half_width_eq5(double Re_j, double x, double b);
double bickley_centreline(double K, double nu, double x);   // (3K^2/(32 nu x))^{1/3}
double bickley_half_width(double K, double nu, double x);   // 3.203 (nu^2 x^2 / K)^{1/3}

// Profiles within this many half-widths of the axis enter the collapse residual: sech^2 has
// fallen to 0.10 at 2.5 b_1/2, beyond which a tail mismatch would be diluted by zeros.
inline constexpr double kCollapseEtaMax = 2.5;

struct FreeJetAnalysis {
  // Echo of the inputs and the derived jet scales.
  double u_peak_inlet = 0, U_j = 0, b = 0, nu = 0, Re_j = 0, h_min = 0, h_max = 0;
  std::size_t n_fit = 0;  // heights inside [h_min, h_max] with a finite u_m

  // 1. u_m^{-3} = (32 nu / (3 K^2)) (h + lambda): line in h; lambda = intercept / slope.
  LinearFit inv_cube_fit;
  double lambda = 0;          // m, nozzle to virtual origin (> 0: origin above the nozzle)
  double K_from_decay = 0;    // m^3/s^2, sqrt(32 nu / (3 slope)): checks K with the given nu
  double nu_from_decay = 0;   // m^2/s, 3 K_mean^2 slope / 32: checks nu with the measured K
  // Log-log fit ln u_m = c + n ln(h + lambda): exponent n (Bickley: -1/3), its std. error.
  LinearFit loglog_fit;
  double exponent = 0, exponent_se = 0;
  // Free 3-parameter fit ln u_m = c + n ln(h + lambda) with n NOT assumed (least squares
  // in ln u_m; lambda by a 256-point scan of (-0.99 h_min, 4 h_max) refined by golden
  // section, (c, n) linear at each lambda). Unlike `exponent`, whose lambda comes from the
  // -1/3 law itself, this tests the law: a jet decaying as x^-1/2 gives n_free ~ -1/2.
  double exponent_free = 0, lambda_free = 0;
  // 2. b_1/2^{3/2} = 5.73 (nu^2/K)^{1/2} (h + lambda): second estimate of lambda.
  LinearFit half_width_fit;
  double lambda_half_width = 0;  // m

  // Momentum flux K = int u^2 dx (trapezoid), per profile and mean over the fit range,
  // against the Poiseuille exit (6/5) U_j^2 b.
  std::vector<double> K_profile;  // per sampled height (m^3/s^2)
  double K_mean = 0, K_exit_poiseuille = 0;

  // Curves at every sampled height (for CSV/plots) and RMS relative deviations of the
  // measured values from them over [h_min, h_max]: sqrt(mean(((meas - law) / law)^2)).
  std::vector<double> h, u_m, u_eq2, u_eq3, u_eq4, u_bickley, half_width, half_width_eq5;
  double rms_rel_eq2 = 0, rms_rel_eq3 = 0, rms_rel_eq4 = 0, rms_rel_bickley = 0,
         rms_rel_eq5 = 0;

  // 3. Self-similar collapse (Fig. 5): points (eta = offset / b_1/2, u/u_m) of the profiles
  // in the fit range with |eta| <= kCollapseEtaMax, and the RMS of u/u_m - sech^2(0.8814 eta).
  std::vector<double> collapse_eta, collapse_u;
  double collapse_rms = 0;
};

// Throws je::InputError on bad arguments (b, nu, u_peak <= 0; h_max <= h_min; fewer than 3
// heights in the fit range).
FreeJetAnalysis analyse_free_jet(const FreeJetSamples& samples, double u_peak_inlet, double b,
                                 double nu, double h_min, double h_max);

}  // namespace je::probe
