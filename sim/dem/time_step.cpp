#include "sim/dem/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/core/core.hpp"

namespace je::dem {

double smallest_pair_mass(double r_min, double density) {
  return 0.5 * density * std::numbers::pi * r_min * r_min;
}

double contact_duration(const ContactParams& p, double m_star) {
  const double w0 = std::sqrt(p.kn / m_star);
  const double z = p.damping_ratio;
  return z < 1.0 ? std::numbers::pi / (w0 * std::sqrt(1.0 - z * z)) : std::numbers::pi / w0;
}

double stability_bound(const ContactParams& p, double m_star) { return 2.0 / std::sqrt(p.kn / m_star); }

double recommended_dt(const ContactParams& p, double m_star) {
  const double dt = contact_duration(p, m_star) / 50.0;
  const double z = p.damping_ratio;
  return z > 0.5 ? std::min(dt, 0.005 / (z * z * std::sqrt(p.kn / m_star))) : dt;
}

int subcycles(double dt_lbm, double dt_dem_max, int cap) {
  if (!(dt_lbm > 0) || !(dt_dem_max > 0) || cap < 1)
    throw DomainError("dem", "subcycles", "subcycles needs dt_lbm > 0, dt_dem_max > 0, cap >= 1");
  const double n = std::floor(dt_lbm / dt_dem_max) + 1.0;
  return n >= cap ? cap : static_cast<int>(n);
}

double damped_stability_bound(const ContactParams& p, double m_star) {
  const double z = p.damping_ratio;
  return 2.0 / std::sqrt(p.kn / m_star) * (std::sqrt(1.0 + z * z) - z);
}

double product_dt(double contact_time, const ContactParams& p, double m_star, double steps_per_contact) {
  return std::min(contact_time / steps_per_contact, 0.5 * damped_stability_bound(p, m_star));
}

double peak_impact_overlap(const ContactParams& p, double m_eff, double v) {
  const double scale = std::abs(v) * std::sqrt(m_eff / p.kn);  // v / w0
  const double z = p.damping_ratio;
  if (z <= 0) return scale;
  if (std::abs(z - 1) < 1e-9) return scale * std::exp(-1.0);
  if (z < 1) {
    const double q = std::sqrt(1 - z * z);
    return scale * std::exp(-z / q * std::atan(q / z));
  }
  const double q = std::sqrt(z * z - 1);
  return scale * std::exp(-z / q * std::atanh(q / z));
}

}  // namespace je::dem
