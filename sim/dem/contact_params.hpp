#pragma once
// [SECTION] ContactParams: the material constants of the paper's contact law (Section 2.2,
// Table 1), SI per unit depth, plus the restitution <-> damping-ratio conversions.
//
// NORMAL-FORCE CONVENTION (docs/references.md §6; Schwager & Poeschel 2007, cond-mat/0701278):
// the Kelvin-Voigt force F_n = kn delta + eta_n delta' is CLAMPED at F_n >= 0 (no attraction).
// The contact therefore ends when F_n reaches 0, slightly before delta returns to 0, and the
// restitution is NOT the textbook exp(-pi zeta / sqrt(1 - zeta^2)) but, with beta = zeta w0,
//   e = exp(-beta t_f),  t_f = (pi - 2 atan(beta/w)) / w,      w = w0 sqrt(1 - zeta^2), zeta < 1
//                        t_f = 2 atanh(W/beta) / W,            W = w0 sqrt(zeta^2 - 1), zeta > 1
// (t_f is the duration of the force pulse; e(zeta = 1) = exp(-2) = 0.135, e -> 1/(4 zeta^2)
// for zeta >> 1, so e = 0.1 needs an over-damped zeta = 1.35). damping_ratio_for_restitution(e) inverts THIS law,
// so a scene's `restitution` is the restitution the simulation actually produces.
// kelvin_voigt_damping_ratio(e) is the textbook closed form (contact ending at delta = 0),
// kept for comparison with papers: it gives e_measured > e_set (e.g. 0.5 -> ~0.56).
namespace je::dem {

// The two readings of the paper's k_s (docs/contact_law.md). The paper's text calls k_s "the
// viscous coefficient of shear regularization" of a viscous-regularised Coulomb law (Schaefer,
// Dippel & Wolf 1996) and relies on "residual micro-slips" for static friction; its Table 1
// lists k_s = 1.1e5 with the unit N/m of a stiffness.
enum class TangentialLaw {
  ViscousRegularised,  // the text: F_t = -min(ks |v_t|, mu F_n) sign(v_t), ks in N s/m per m;
                       // kt > 0 adds a Cundall-Strack spring in parallel (static friction)
  Spring,              // Table 1's unit: ks is the stiffness (N/m per m) of a Cundall-Strack
                       // spring capped at mu F_n, dashpot of damping ratio zeta; kt unused
};

struct ContactParams {
  double kn = 1.1e5;            // normal stiffness, N/m per metre of depth (Table 1)
  double damping_ratio = 0.2;   // zeta (may exceed 1); eta_n = 2 zeta sqrt(m* kn) per pair,
                                // so e is the same for every pair whatever its m*
  TangentialLaw tangential = TangentialLaw::ViscousRegularised;
  double ks = 1.1e5;            // Table 1 "k_s": shear viscous regularisation, N s/m per m, or
                                // with tangential = Spring the tangential stiffness, N/m per m
  // Tangential spring added to the viscous reading (Cundall & Strack 1979), N/m per m; 0 = the
  // paper's purely viscous law.
  // > 0 adds true static friction (no creep; see contact_law.hpp), docs/references.md §6 suggests
  // kt = kn/3 for disks. Costs one double of contact history per pair and per wall contact.
  double kt = 0;
  double mu = 0.3;              // Coulomb friction coefficient (Table 1)
  double mu_roll = 0.1;         // rolling friction coefficient mu_omega (Table 1: mu = 3 mu_omega)
  double k_roll = 1.1e4;        // rolling viscous regularisation k_omega, N m s per m (0.1 kn)
  // Fraction f of the one-step caps m_t/dt (shear) and I_r/dt (rolling) on the viscous terms,
  // (0, 1]. 1: each contact alone is brought to rest in one step (the releases so far); grains
  // with several contacts then overshoot into a bounded jitter (contact_law.hpp). 0.25: stable.
  double viscous_cap = 1.0;
  bool has_shear = true;        // false: frictionless (no tangential code runs)
  bool has_rolling = true;      // false: no rolling-friction code runs
};

struct Material {
  ContactParams contact;
  double density = 2230;  // rho_s, kg/m^3 (Table 1)
};

// Checks ranges (kn > 0, 0 <= zeta <= 50, mu >= 0, ...); throws InputError naming `key`.
void validate(const ContactParams& p, const char* key = "grains.contact");

// Clamped Kelvin-Voigt (the convention above): restitution and force-pulse duration t_f / (pi/w0).
double restitution_for_damping_ratio(double zeta);
double contact_time_factor(double zeta);  // t_f * w0 / pi
// Inverse of restitution_for_damping_ratio (bisection, 80 steps, exact to round-off).
// Valid for e in [1e-4, 1] (zeta in [0, 50]); throws InputError otherwise.
double damping_ratio_for_restitution(double e);
// Textbook closed form, contact ending at delta = 0: zeta = -ln e / sqrt(pi^2 + ln^2 e).
double kelvin_voigt_damping_ratio(double e);

}  // namespace je::dem
