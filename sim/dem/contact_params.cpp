#include "sim/dem/contact_params.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "sim/core/core.hpp"

namespace je::dem {

namespace {
constexpr double kZetaMax = 50.0;  // e(50) = 1.0e-4
}

void validate(const ContactParams& p, const char* key) {
  const std::string k(key);
  auto need = [&](bool ok, const char* sub, const char* msg) {
    if (!ok) throw DomainError("dem", k + "." + sub, msg);
  };
  need(p.kn > 0, "kn", "normal stiffness must be > 0 (N/m per m of depth)");
  need(p.damping_ratio >= 0 && p.damping_ratio <= kZetaMax, "damping_ratio",
       "damping ratio must be in [0, 50] (restitution in [1e-4, 1])");
  need(p.ks >= 0, "ks", "shear regularisation must be >= 0");
  need(p.kt >= 0, "kt", "tangential spring stiffness must be >= 0");
  // Spring reading: w_t = sqrt(3 ks/m*) <= sqrt(3) w0 keeps the explicit step stable at dt <= t_c/5
  need(p.tangential != TangentialLaw::Spring || p.ks <= p.kn, "ks",
       "with the spring reading (tangential = spring) the tangential stiffness ks must be <= kn");
  need(p.mu >= 0, "mu", "friction coefficient must be >= 0");
  need(p.mu_roll >= 0, "mu_roll", "rolling friction coefficient must be >= 0");
  need(p.k_roll >= 0, "k_roll", "rolling regularisation must be >= 0");
  need(p.viscous_cap > 0 && p.viscous_cap <= 1, "viscous_cap", "the viscous cap fraction must lie in (0, 1]");
}

double contact_time_factor(double zeta) {
  // t_f w0 / pi; the force pulse of the clamped law ends where kn x + eta x' = 0 (see header).
  const double z2 = zeta * zeta;
  double tw0;
  if (std::abs(z2 - 1.0) < 1e-9) {
    tw0 = 2.0 / zeta;
  } else if (zeta < 1.0) {
    const double s = std::sqrt(1.0 - z2);
    tw0 = (std::numbers::pi - 2.0 * std::atan(zeta / s)) / s;
  } else {
    const double s = std::sqrt(z2 - 1.0);
    tw0 = 2.0 * std::atanh(s / zeta) / s;
  }
  return tw0 / std::numbers::pi;
}

double restitution_for_damping_ratio(double zeta) {
  // e = exp(-beta t_f), beta = zeta w0 (exit speed = |x'(t_f)| exactly; see header).
  return std::exp(-zeta * std::numbers::pi * contact_time_factor(zeta));
}

double damping_ratio_for_restitution(double e) {
  if (!(e >= 1e-4 && e <= 1.0))
    throw DomainError("dem", "restitution", "restitution must be in [1e-4, 1]");
  double lo = 0, hi = kZetaMax;  // e(zeta) decreases monotonically
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double kelvin_voigt_damping_ratio(double e) {
  if (!(e > 0 && e <= 1.0)) throw DomainError("dem", "restitution", "restitution must be in (0, 1]");
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

}  // namespace je::dem
