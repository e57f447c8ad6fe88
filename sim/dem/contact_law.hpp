#pragma once
// [SECTION] Contact law of the paper (Section 2.2), composed from independent parts:
//   normal   NormalKelvinVoigt                     (always)
//   shear    NoShear | ShearViscousCoulomb | ShearSpringViscousCoulomb | ShearSpringCoulomb
//            (optional; which one follows ContactParams::tangential, the reading of Table 1's
//            k_s, and kt: docs/contact_law.md)
//   rolling  NoRolling | RollingViscousCoulomb      (optional)
// ContactLaw<Shear, Rolling> is picked ONCE per material (pick_contact_law) and visited once
// per contact loop, so a scene without rolling friction compiles and runs no rolling code
// (architecture.md §3.6). Everything is SI per unit depth.
//
// Pair geometry: n is the unit normal from disk i to body j (a disk or a wall), t = (-n_y, n_x).
// Overlap delta = R_i + R_j - |x_j - x_i| > 0. Forces are returned ON i; j gets the opposite
// force. Sliding velocity at the contact point, including rotation (CCW omega):
//   v_t = (v_i - v_j).t + omega_i R_i + omega_j R_j.
// The shear force F_t (along t, on i) exerts torque l_i F_t on i and l_j F_t on j: the radius is
// the lever arm (paper Section 2.2), measured to the contact point at the middle of the
// overlap, l = R - delta/2 (= R to O(delta/R) ~ 1e-3). With l_i + l_j = |x_j - x_i| the pair
// conserves angular momentum about any point to round-off, and v_t below uses the same l, so
// the shear force can only dissipate energy (power F_t v_t <= 0).
//   v_t = (v_i - v_j).t + omega_i l_i + omega_j l_j.
//
// ONE-STEP CAPS (unconditional stability of the viscous regularisations). The paper's
// ks = 1.1e5 N s/m per m acting on m* ~ 5e-3 kg/m has a relaxation time m_t/ks ~ 3e-8 s, far
// below the DEM step (~1e-5 s): explicit F_t = -ks v_t would overshoot and blow up. We also cap
// |F_t| <= m_t |v_t| / dt, the force that brings the sliding velocity to zero in exactly one
// (symplectic Euler) step if it acted alone. m_t is the tangential effective mass of the contact:
//   1/m_t = 1/m_i + 1/m_j + l_i^2/I_i + l_j^2/I_j   (= 3/m* for two disks, I = m R^2/2;
//   = 3/m_i against a wall; = 1/m_i for a disk with locked rotation).
// So F_t = -sign(v_t) min(ks|v_t|, mu F_n, m_t|v_t|/dt): the Coulomb limit is untouched, and
// below it the contact keeps the micro-slip character of the regularised law (residual creep
// v_t ~ F_t dt/m_t instead of F_t/ks, e.g. ~1e-4 m/s for F_t ~ m g, dt = 1e-5 s).
// MANY CONTACTS: each cap is deadbeat for its contact ALONE. A grain with z contacts gets z such
// forces at once; on its rotation (neighbours held) omega(n+1) = omega(n) (1 - f sum_k 2 m_t,k/m),
// 2 m_t/m = 2/3 against a held neighbour or wall, and slip doubles when neighbours spin the same
// way: |1 - 4 z f/3| > 1 (unstable, bounded only by Coulomb: a sustained jitter of slip speed
// ~ mu F_n dt/(f m_t), largest at the deepest, most loaded contacts) once z f > 3/2 ... 3. With
// f = viscous_cap = 1 (the default, the releases so far) a grain with 3 or more held contacts
// is past it; f = 0.25 is stable below z = 12 with held neighbours, below 6 with doubled slip
// (6: marginal); rolling's I_r cap the same way, with 1 - z f for held neighbours. Measured
// (docs/contact_law.md): a 1 mm bed column 0.03 m wide, 0.08 m deep deposits in 0.46 s simulated
// at f = 0.25 against 4.6 s at f = 1, whose last moving grains are the deepest.
// Same for rolling: M_r = -sign(w_rel) min(k_roll|w_rel|, mu_roll R_eff F_n, I_r|w_rel|/dt),
// w_rel = omega_i - omega_j, 1/I_r = 1/I_i + 1/I_j, R_eff = R_i R_j/(R_i + R_j) (= R_i on a wall).
// CREEP OF THE VISCOUS LAW: a loaded contact below the Coulomb limit slides at v_t = F_t dt/m_t
// (capped branch). Deep in a bed F_t ~ 0.5 N/m, m_t ~ 3e-3 kg/m, dt ~ 1.5e-5 s -> ~3e-3 m/s.
// Measured on a resting bed (docs/contact_law.md) this is mostly a bounded jitter (~3e-4 m/s at
// dt = 2.3e-5 s, 10x less at 10x smaller dt): the surface shifts ~0.01 D, then locks.
// ShearSpringViscousCoulomb (viscous reading + kt > 0) adds a tangential spring kt in parallel
// (Cundall & Strack 1979; docs/references.md §6): the elastic tangential displacement xi
// (history, one double per contact) holds the static load, so the contact sticks
// (v_t -> 0) below mu F_n; the capped viscous term still damps; at the Coulomb limit the
// spring is reset to xi = -(F_t + c v_t)/kt (slip). With c = m_t/dt the spring is over-damped:
// sticking is reached as exp(-t/tau), tau = c/kt = m_t/(dt kt) (~6 ms for Table 1 grains at
// dt = 1.35e-5 s, kt = kn/3; measured on a bed it does not remove the jitter, see the doc).
// Stability: kt <= kn keeps sqrt(kt/m_t) <= sqrt(3) omega0, inside the bound at dt = t_c/50.
// Cost: ~40 flops + 1 sqrt (eta_n) per touching pair, no branches beyond the min/clamps.
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "sim/dem/contact_params.hpp"

namespace je::dem {

struct PairInput {
  double nx, ny;          // unit normal i -> j
  double delta;           // overlap (m), > 0
  double dvx, dvy;        // v_i - v_j (m/s)
  double omega_i, omega_j;
  double r_i, r_j;        // lever arms l = R - delta/2 (l_j = 0 for a wall)
  double r_eff;           // R_i R_j/(R_i+R_j), R_i for a wall
  double inv_m_i, inv_m_j;
  double inv_i_i, inv_i_j;  // inverse inertia (0 for a wall)
  double xi = 0;            // tangential spring elongation (m), history (spring law only)
};

struct PairForce {
  double fx = 0, fy = 0;   // force on i (N/m); j gets -f
  double tz_i = 0, tz_j = 0;  // torques on i and j (N m/m)
  double fn = 0;           // normal force magnitude (for diagnostics)
  double xi = 0;           // updated tangential spring elongation (spring law only)
};

// Kelvin-Voigt, clamped at F_n >= 0 (see contact_params.hpp for the restitution it implies).
// eta_n = 2 zeta sqrt(m* kn), m* of the pair.
struct NormalKelvinVoigt {
  static double force(const ContactParams& p, const PairInput& c) {
    const double m_star = 1.0 / (c.inv_m_i + c.inv_m_j);
    const double eta = 2.0 * p.damping_ratio * std::sqrt(m_star * p.kn);
    const double delta_dot = c.dvx * c.nx + c.dvy * c.ny;  // > 0 while approaching
    return std::max(0.0, p.kn * c.delta + eta * delta_dot);
  }
};

struct NoShear {
  static void apply(const ContactParams&, const PairInput&, double, double, PairForce&) {}
};

// Tangent t = (-n_y, n_x), slip velocity v_t at the contact point and the inverse tangential
// mass 1/m_t = 1/m_i + 1/m_j + R_i^2/I_i + R_j^2/I_j: what every shear law starts from.
struct TangentialKinematics {
  double tx, ty, vt, inv_mt;
};
inline TangentialKinematics tangential_of(const PairInput& c) {
  const double tx = -c.ny, ty = c.nx;
  return {tx, ty, c.dvx * tx + c.dvy * ty + c.omega_i * c.r_i + c.omega_j * c.r_j,
          c.inv_m_i + c.inv_m_j + c.r_i * c.r_i * c.inv_i_i + c.r_j * c.r_j * c.inv_i_j};
}

// Viscous-regularised Coulomb (Schaefer, Dippel & Wolf 1996), with the one-step cap above.
struct ShearViscousCoulomb {
  static void apply(const ContactParams& p, const PairInput& c, double fn, double dt,
                    PairForce& out) {
    const auto [tx, ty, vt, inv_mt] = tangential_of(c);
    const double avt = std::abs(vt);
    const double mag = std::min({p.ks * avt, p.mu * fn, p.viscous_cap * avt / (inv_mt * dt)});
    const double ft = vt > 0 ? -mag : mag;  // along t, on i
    out.fx += ft * tx;
    out.fy += ft * ty;
    out.tz_i += c.r_i * ft;
    out.tz_j += c.r_j * ft;
  }
};

namespace detail {
// Cundall-Strack spring kt in parallel with a dashpot c, capped at Coulomb (shared by the two
// spring laws below). xi is the elastic tangential elongation (m), one double per contact.
inline void spring_dashpot_coulomb(double kt, double c_visc, double mu, const PairInput& c, double fn,
                                   double dt, double vt, double tx, double ty, PairForce& out) {
  double xi = c.xi + vt * dt;
  double ft = -kt * xi - c_visc * vt;
  const double lim = mu * fn;
  if (std::abs(ft) > lim) {
    ft = ft > 0 ? lim : -lim;
    xi = -(ft + c_visc * vt) / kt;  // slip: the spring keeps what Coulomb allows
  }
  out.xi = fn > 0 ? xi : 0.0;  // a contact that lost its load forgets its history
  out.fx += ft * tx;
  out.fy += ft * ty;
  out.tz_i += c.r_i * ft;
  out.tz_j += c.r_j * ft;
}
}  // namespace detail

// Viscous reading + spring kt in parallel (see the header comment). xi is stored per contact.
struct ShearSpringViscousCoulomb {
  static void apply(const ContactParams& p, const PairInput& c, double fn, double dt,
                    PairForce& out) {
    const auto [tx, ty, vt, inv_mt] = tangential_of(c);
    const double visc = std::min(p.ks, p.viscous_cap / (inv_mt * dt));  // N s/m, capped as above
    detail::spring_dashpot_coulomb(p.kt, visc, p.mu, c, fn, dt, vt, tx, ty, out);
  }
};

// SPRING READING of Table 1 (k_s = 1.1e5 "N/m": a tangential stiffness). Cundall & Strack
// (1979, Geotechnique 29:47) spring of stiffness ks, capped at mu F_n, with a dashpot of the
// normal contact's damping ratio on the tangential mode: c = 2 zeta sqrt(m_t ks) (the paper
// gives no tangential damping; this choice makes a sticking contact's tangential oscillation,
// frequency w_t = sqrt(ks/m_t) = sqrt(3 ks/m*) for two disks, decay like the normal one), capped
// at m_t/dt like the viscous law. Stability: ks <= kn keeps w_t dt <= sqrt(3) w0 dt (0.11 at
// dt = t_c/50; the bound is 2), checked by validate(). Cost: the viscous law's + 1 sqrt.
struct ShearSpringCoulomb {
  static void apply(const ContactParams& p, const PairInput& c, double fn, double dt,
                    PairForce& out) {
    const auto [tx, ty, vt, inv_mt] = tangential_of(c);
    const double m_t = 1.0 / inv_mt;
    const double visc = std::min(2.0 * p.damping_ratio * std::sqrt(m_t * p.ks), p.viscous_cap * m_t / dt);
    detail::spring_dashpot_coulomb(p.ks, visc, p.mu, c, fn, dt, vt, tx, ty, out);
  }
};

struct NoRolling {
  static void apply(const ContactParams&, const PairInput&, double, double, PairForce&) {}
};

// Rolling friction (Richefeu 2005; McNamara 2011 in the paper): resisting moment on the
// relative rotation, regularised like the shear force, with the one-step cap on I_r.
struct RollingViscousCoulomb {
  static void apply(const ContactParams& p, const PairInput& c, double fn, double dt,
                    PairForce& out) {
    const double w = c.omega_i - c.omega_j;
    const double aw = std::abs(w);
    const double mag =
        std::min({p.k_roll * aw, p.mu_roll * c.r_eff * fn, p.viscous_cap * aw / ((c.inv_i_i + c.inv_i_j) * dt)});
    const double m = w > 0 ? -mag : mag;  // on i
    out.tz_i += m;
    out.tz_j -= m;
  }
};

template <class Shear, class Rolling>
struct ContactLaw {
  static constexpr bool kHasShear = !std::is_same_v<Shear, NoShear>;
  static constexpr bool kHasRolling = !std::is_same_v<Rolling, NoRolling>;
  static constexpr bool kHasHistory =
      std::is_same_v<Shear, ShearSpringViscousCoulomb> || std::is_same_v<Shear, ShearSpringCoulomb>;
  // Full contact force for a touching pair (delta > 0).
  static PairForce evaluate(const ContactParams& p, const PairInput& c, double dt) {
    PairForce out;
    const double fn = NormalKelvinVoigt::force(p, c);
    out.fn = fn;
    out.fx = -fn * c.nx;  // repulsion pushes i away from j
    out.fy = -fn * c.ny;
    Shear::apply(p, c, fn, dt, out);
    Rolling::apply(p, c, fn, dt, out);
    return out;
  }
};

using AnyContactLaw =
    std::variant<ContactLaw<NoShear, NoRolling>, ContactLaw<ShearViscousCoulomb, NoRolling>,
                 ContactLaw<NoShear, RollingViscousCoulomb>,
                 ContactLaw<ShearViscousCoulomb, RollingViscousCoulomb>,
                 ContactLaw<ShearSpringViscousCoulomb, NoRolling>,
                 ContactLaw<ShearSpringViscousCoulomb, RollingViscousCoulomb>,
                 ContactLaw<ShearSpringCoulomb, NoRolling>,
                 ContactLaw<ShearSpringCoulomb, RollingViscousCoulomb>>;

// Decide once: the composition follows has_shear / has_rolling (and a zero mu or mu_roll
// drops the part, since it would produce no force), then the reading of ks (p.tangential).
inline AnyContactLaw pick_contact_law(const ContactParams& p) {
  const bool shear = p.has_shear && p.mu > 0 && p.ks > 0;
  const bool roll = p.has_rolling && p.mu_roll > 0 && p.k_roll > 0;
  if (shear && p.tangential == TangentialLaw::Spring)
    return roll ? AnyContactLaw{ContactLaw<ShearSpringCoulomb, RollingViscousCoulomb>{}}
                : AnyContactLaw{ContactLaw<ShearSpringCoulomb, NoRolling>{}};
  if (shear && p.kt > 0)
    return roll ? AnyContactLaw{ContactLaw<ShearSpringViscousCoulomb, RollingViscousCoulomb>{}}
                : AnyContactLaw{ContactLaw<ShearSpringViscousCoulomb, NoRolling>{}};
  if (shear && roll) return ContactLaw<ShearViscousCoulomb, RollingViscousCoulomb>{};
  if (shear) return ContactLaw<ShearViscousCoulomb, NoRolling>{};
  if (roll) return ContactLaw<NoShear, RollingViscousCoulomb>{};
  return ContactLaw<NoShear, NoRolling>{};
}

}  // namespace je::dem
