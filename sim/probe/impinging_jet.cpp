#include "sim/probe/impinging_jet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/core/core.hpp"
#include "sim/probe/field_derivatives.hpp"
#include "sim/probe/statistics.hpp"

namespace je::probe {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_H(double H) {
  if (!(H > 0)) throw InputError("probe", "impinging_jet.H", "nozzle height H must be > 0 (m)");
}

// Index of the largest finite value (first one on ties: deterministic); npos if none.
std::size_t argmax(const std::vector<double>& v) {
  std::size_t best = kNoGrain;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (std::isfinite(v[k]) && (best == kNoGrain || v[k] > v[best])) best = k;
  return best;
}

}  // namespace

double u_m_eq6(double U_j, double h, double H, double b) {
  const double s = h / H;
  if (s < 0.75 || s > 1.0) return kNaN;
  return 5.5 * U_j * std::sqrt(1.0 - s) * std::sqrt(b / H);
}

ImpingingCentreline sample_impinging_centreline(const CellField& field, JetVelocity component,
                                                const JetGeometry& g, double H, double U_j,
                                                std::size_t n_samples) {
  check_field(field, "velocity");
  check_H(H);
  if (n_samples < 2)
    throw InputError("probe", "impinging_jet.n_samples", "need at least 2 centreline samples");
  if (!(U_j > 0)) throw InputError("probe", "impinging_jet.U_j", "must be > 0 (m/s)");
  ImpingingCentreline c;
  c.H = H;
  c.U_j = U_j;
  c.b = g.b;
  double s2 = 0;
  for (std::size_t k = 0; k < n_samples; ++k) {
    const double h = H * double(k) / double(n_samples - 1);
    const double u = jet_velocity_at(field, component, g.axis_x, g.y_nozzle - h);
    const double ue = u_m_eq6(U_j, h, H, g.b);
    c.h.push_back(h);
    c.h_over_H.push_back(h / H);
    c.u.push_back(u);
    c.u_eq6.push_back(ue);
    if (std::isfinite(u) && std::isfinite(ue)) {
      s2 += (u - ue) * (u - ue);
      ++c.n_eq6;
    }
  }
  c.rms_dev_eq6 = c.n_eq6 ? std::sqrt(s2 / double(c.n_eq6)) / U_j : kNaN;
  return c;
}

SurfaceProfiles sample_surface_profiles(const CellField& speed, const CellField& pressure,
                                        const CellField& shear, std::span<const double> x,
                                        std::span<const double> y_surface, double clearance,
                                        double axis_x, double H, double p_ref) {
  check_field(speed, "speed");
  check_field(pressure, "pressure");
  check_field(shear, "shear");
  check_H(H);
  if (x.size() != y_surface.size())
    throw InputError("probe", "surface.y", "x and surface elevation differ in length");
  if (!(clearance >= 0))
    throw InputError("probe", "surface.clearance", "clearance must be >= 0 (m)");
  SurfaceProfiles s;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double y = y_surface[k] + clearance;
    s.x.push_back(x[k]);
    s.x_over_H.push_back((x[k] - axis_x) / H);
    s.y.push_back(y);
    s.speed.push_back(sample_bilinear(speed, x[k], y));
    s.pressure.push_back(sample_bilinear(pressure, x[k], y) - p_ref);
    s.shear.push_back(sample_bilinear(shear, x[k], y));
  }
  return s;
}

SurfaceProfiles sample_surface_profiles(const CellField& speed, const CellField& pressure,
                                        const CellField& ux, const CellField& uy, double mu,
                                        std::span<const double> x,
                                        std::span<const double> y_surface, double clearance,
                                        double axis_x, double H, double p_ref) {
  const std::vector<float> tau = shear_stress_from_velocity(ux, uy, mu);
  const CellField shear{tau, ux.nx, ux.ny, ux.dx};
  return sample_surface_profiles(speed, pressure, shear, x, y_surface, clearance, axis_x, H,
                                 p_ref);
}

double ring_maximum(const CellField& f, double cx, double cy, double radius,
                    std::size_t n_points) {
  double best = kNaN;
  for (std::size_t k = 0; k < n_points; ++k) {
    const double a = 2 * std::numbers::pi * double(k) / double(n_points);
    const double v = sample_bilinear(f, cx + radius * std::cos(a), cy + radius * std::sin(a));
    if (std::isfinite(v) && !(v <= best)) best = v;  // !(v <= NaN) is true: first finite wins
  }
  return best;
}

std::size_t ring_points_for(double radius, double dx) {
  const double n = std::ceil(2 * std::numbers::pi * radius / (0.5 * dx));
  return std::max<std::size_t>(16, std::size_t(n));
}

GrainHotSpots analyse_grain_hot_spots(const CellField& pressure, const CellField& shear,
                                      const SurfaceGrains& gr, double axis_x, double H) {
  check_field(pressure, "pressure");
  check_field(shear, "shear");
  check_H(H);
  const std::size_t n = gr.ids.size();
  if (gr.x.size() != n || gr.y.size() != n || gr.r.size() != n || gr.force.size() != n)
    throw InputError("probe", "surface_grains", "ids, x, y, r and force differ in length");
  if (!(gr.hydraulic_factor > 0 && gr.hydraulic_factor <= 1))
    throw InputError("probe", "surface_grains.hydraulic_factor", "must be in (0, 1]");
  const std::vector<float> gp = gradient_magnitude(pressure);
  const CellField grad{gp, pressure.nx, pressure.ny, pressure.dx};

  GrainHotSpots h;
  h.prominent.assign(gr.prominent.begin(), gr.prominent.end());
  for (std::size_t k = 0; k < n; ++k) {
    const double ring = gr.hydraulic_factor * gr.r[k] + 1.5 * pressure.dx;
    const std::size_t np = ring_points_for(ring, pressure.dx);
    h.ids.push_back(gr.ids[k]);
    h.x_over_H.push_back((gr.x[k] - axis_x) / H);
    h.max_grad_p.push_back(ring_maximum(grad, gr.x[k], gr.y[k], ring, np));
    h.max_shear.push_back(ring_maximum(shear, gr.x[k], gr.y[k], ring, np));
    h.force.push_back(gr.force[k]);
  }
  h.corr_gradp_shear = pearson(h.max_grad_p, h.max_shear);
  h.corr_gradp_force = pearson(h.max_grad_p, h.force);
  h.corr_shear_force = pearson(h.max_shear, h.force);
  auto peak = [&](const std::vector<double>& v, std::size_t& id, double& xh) {
    const std::size_t k = argmax(v);
    if (k == kNoGrain) {
      id = kNoGrain;
      xh = kNaN;
    } else {
      id = h.ids[k];
      xh = h.x_over_H[k];
    }
  };
  peak(h.max_grad_p, h.peak_gradp_id, h.peak_gradp_x_over_H);
  peak(h.max_shear, h.peak_shear_id, h.peak_shear_x_over_H);
  peak(h.force, h.peak_force_id, h.peak_force_x_over_H);
  return h;
}

GrainHotSpots analyse_grain_hot_spots(const CellField& pressure, const CellField& ux,
                                      const CellField& uy, double mu, const SurfaceGrains& gr,
                                      double axis_x, double H) {
  const std::vector<float> tau = shear_stress_from_velocity(ux, uy, mu);
  return analyse_grain_hot_spots(pressure, CellField{tau, ux.nx, ux.ny, ux.dx}, gr, axis_x, H);
}

}  // namespace je::probe
