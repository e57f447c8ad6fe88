#include "sim/probe/free_jet.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "sim/core/core.hpp"

namespace je::probe {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// arccosh(sqrt 2): sech^2(xi) = 1/2 (docs/references.md §5).
constexpr double kXiHalf = 0.881373587019543;

double sech2(double z) {
  const double c = std::cosh(z);
  return 1.0 / (c * c);
}

// Outward walk from index `axis` in direction `dir` (+1/-1): |offset| where u crosses `half`.
double side_half_width(std::span<const double> o, std::span<const double> u, std::size_t axis,
                       int dir, double half) {
  std::ptrdiff_t prev = std::ptrdiff_t(axis);
  for (std::ptrdiff_t p = prev + dir; p >= 0 && p < std::ptrdiff_t(u.size()); p += dir) {
    if (std::isnan(u[p])) return kNaN;  // a solid cut the profile before it crossed
    if (u[p] < half) {
      const double t = (half - u[prev]) / (u[p] - u[prev]);
      return std::abs(o[prev] + t * (o[p] - o[prev]));
    }
    prev = p;
  }
  return kNaN;
}

double trapezoid_u2(std::span<const double> o, std::span<const double> u) {
  double k = 0;
  for (std::size_t p = 1; p < u.size(); ++p) {
    if (std::isnan(u[p]) || std::isnan(u[p - 1])) continue;
    k += 0.5 * (u[p] * u[p] + u[p - 1] * u[p - 1]) * (o[p] - o[p - 1]);
  }
  return k;
}

double rms_rel(const std::vector<double>& meas, const std::vector<double>& law,
               const std::vector<char>& in_fit) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < meas.size(); ++k) {
    if (!in_fit[k] || !std::isfinite(meas[k]) || !std::isfinite(law[k]) || law[k] == 0) continue;
    const double r = (meas[k] - law[k]) / law[k];
    s += r * r;
    ++n;
  }
  return n ? std::sqrt(s / double(n)) : kNaN;
}

// Sum of squared residuals of ln u = c + n ln(h + lam) and its slope n.
std::pair<double, double> loglog_ssr(const std::vector<double>& h, const std::vector<double>& lu,
                                     double lam) {
  std::vector<double> lx(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) lx[k] = std::log(h[k] + lam);
  const LinearFit f = linear_fit(lx, lu);
  double ssr = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double r = lu[k] - (f.intercept + f.slope * lx[k]);
    ssr += r * r;
  }
  return {ssr, f.slope};
}

// Deterministic 1D minimisation over lambda in (lo, hi): scan then golden section.
std::pair<double, double> fit_free_power_law(const std::vector<double>& h,
                                             const std::vector<double>& lu, double lo,
                                             double hi) {
  constexpr int kScan = 256;
  const double step = (hi - lo) / kScan;
  int best = 0;
  double best_ssr = loglog_ssr(h, lu, lo).first;
  for (int k = 1; k <= kScan; ++k) {
    const double v = loglog_ssr(h, lu, lo + k * step).first;
    if (v < best_ssr) {
      best_ssr = v;
      best = k;
    }
  }
  double a = lo + std::max(0, best - 1) * step, b = lo + std::min(kScan, best + 1) * step;
  constexpr double kG = 0.6180339887498949;
  double c = b - kG * (b - a), d = a + kG * (b - a);
  double fc = loglog_ssr(h, lu, c).first, fd = loglog_ssr(h, lu, d).first;
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) {
      b = d; d = c; fd = fc; c = b - kG * (b - a); fc = loglog_ssr(h, lu, c).first;
    } else {
      a = c; c = d; fc = fd; d = a + kG * (b - a); fd = loglog_ssr(h, lu, d).first;
    }
  }
  const double lam = 0.5 * (a + b);
  return {lam, loglog_ssr(h, lu, lam).second};
}

}  // namespace

double u_m_eq2_poiseuille(double U_j, double Re_j, double x, double b) {
  return x > 0 ? U_j * 0.3 * std::cbrt(5 * Re_j) / std::cbrt(x / b) : kNaN;
}
double u_m_eq3_uniform(double U_j, double Re_j, double x, double b) {
  return x > 0 ? U_j * 0.454 * std::cbrt(Re_j) / std::cbrt(x / b) : kNaN;
}
double u_m_eq4_round(double U_j, double Re_j, double x, double b) {
  return x > 0 ? U_j * (3.0 / 32.0) * Re_j / (x / b) : kNaN;
}
double half_width_eq5(double Re_j, double x, double b) {
  // b_u / x = 3.20 Re_j^{-2/3} (x/b)^{-1/3}
  return x > 0 ? 3.20 * x * std::pow(Re_j, -2.0 / 3.0) / std::cbrt(x / b) : kNaN;
}
double bickley_centreline(double K, double nu, double x) {
  return x > 0 ? std::cbrt(3 * K * K / (32 * nu * x)) : kNaN;
}
double bickley_half_width(double K, double nu, double x) {
  // b_1/2 = xi_half / (K/(48 nu^2 x^2))^{1/3} = 3.203 (nu^2 x^2 / K)^{1/3}
  return x > 0 ? kXiHalf * std::cbrt(48 * nu * nu * x * x / K) : kNaN;
}

double profile_half_width(std::span<const double> offsets, std::span<const double> u,
                          double u_m) {
  ensure(offsets.size() == u.size(), "profile_half_width: sizes differ");
  if (u.empty() || !(u_m > 0)) return kNaN;
  std::size_t axis = 0;
  for (std::size_t p = 1; p < offsets.size(); ++p)
    if (std::abs(offsets[p]) < std::abs(offsets[axis])) axis = p;
  const double half = 0.5 * u_m;
  const double r = side_half_width(offsets, u, axis, +1, half);
  const double l = side_half_width(offsets, u, axis, -1, half);
  if (std::isnan(r)) return l;
  if (std::isnan(l)) return r;
  return 0.5 * (l + r);
}

FreeJetSamples sample_free_jet(const CellField& field, JetVelocity component,
                               const JetGeometry& g, std::span<const double> h,
                               double profile_half_span) {
  check_field(field, "velocity");
  if (!(profile_half_span > 0))
    throw InputError("probe", "free_jet.profile_half_span", "must be > 0 (m)");
  FreeJetSamples s;
  s.dx = field.dx;
  const int kmax = int(std::floor(profile_half_span / field.dx));
  for (int k = -kmax; k <= kmax; ++k) s.offsets.push_back(k * field.dx);
  for (double hk : h) {
    if (!(hk >= 0)) throw InputError("probe", "free_jet.h", "heights must be >= 0 (m)");
    const double y = g.y_nozzle - hk;
    std::vector<double> prof(s.offsets.size());
    for (std::size_t p = 0; p < prof.size(); ++p)
      prof[p] = jet_velocity_at(field, component, g.axis_x + s.offsets[p], y);
    const double um = prof[std::size_t(kmax)];  // offset 0 is the axis
    s.h.push_back(hk);
    s.u_m.push_back(um);
    s.half_width.push_back(profile_half_width(s.offsets, prof, um));
    s.profiles.push_back(std::move(prof));
  }
  return s;
}

FreeJetAnalysis analyse_free_jet(const FreeJetSamples& s, double u_peak_inlet, double b,
                                 double nu, double h_min, double h_max) {
  if (!(u_peak_inlet > 0)) throw InputError("probe", "free_jet.u_peak", "must be > 0 (m/s)");
  if (!(b > 0)) throw InputError("probe", "free_jet.b", "nozzle width must be > 0 (m)");
  if (!(nu > 0)) throw InputError("probe", "free_jet.nu", "viscosity must be > 0 (m^2/s)");
  if (!(h_max > h_min))
    throw InputError("probe", "free_jet.h_max", "fit range needs h_max > h_min");
  FreeJetAnalysis a;
  a.u_peak_inlet = u_peak_inlet;
  a.U_j = (2.0 / 3.0) * u_peak_inlet;  // mean of a Poiseuille exit
  a.b = b;
  a.nu = nu;
  a.Re_j = a.U_j * b / nu;
  a.h_min = h_min;
  a.h_max = h_max;
  a.h = s.h;
  a.u_m = s.u_m;
  a.half_width = s.half_width;

  const std::size_t n = s.h.size();
  std::vector<char> in_fit(n, 0);
  std::vector<double> fh, inv3, hw15, fhw;
  for (std::size_t k = 0; k < n; ++k) {
    if (s.h[k] < h_min || s.h[k] > h_max || !(s.u_m[k] > 0)) continue;
    in_fit[k] = 1;
    fh.push_back(s.h[k]);
    inv3.push_back(1.0 / (s.u_m[k] * s.u_m[k] * s.u_m[k]));
    if (std::isfinite(s.half_width[k])) {
      fhw.push_back(s.h[k]);
      hw15.push_back(std::pow(s.half_width[k], 1.5));
    }
  }
  a.n_fit = fh.size();
  if (a.n_fit < 3)
    throw InputError("probe", "free_jet.h_min",
                     "fewer than 3 sampled heights with u_m > 0 in [h_min, h_max]");

  // 1. Linearised decay law; the slope is 32 nu / (3 K^2).
  a.inv_cube_fit = linear_fit(fh, inv3);
  a.lambda = a.inv_cube_fit.intercept / a.inv_cube_fit.slope;
  a.K_from_decay = a.inv_cube_fit.slope > 0 ? std::sqrt(32 * nu / (3 * a.inv_cube_fit.slope)) : kNaN;

  std::vector<double> lx, lu;
  for (std::size_t k = 0; k < n; ++k)
    if (in_fit[k] && s.h[k] + a.lambda > 0) {
      lx.push_back(std::log(s.h[k] + a.lambda));
      lu.push_back(std::log(s.u_m[k]));
    }
  if (lx.size() >= 2) {
    a.loglog_fit = linear_fit(lx, lu);
    a.exponent = a.loglog_fit.slope;
    a.exponent_se = a.loglog_fit.se_slope;
  } else {
    a.exponent = a.exponent_se = kNaN;
  }

  {
    std::vector<double> lu;
    for (std::size_t k = 0; k < fh.size(); ++k) lu.push_back(-std::log(inv3[k]) / 3.0);
    const auto [lam, nexp] = fit_free_power_law(fh, lu, -0.99 * h_min, 4 * h_max);
    a.lambda_free = lam;
    a.exponent_free = nexp;
  }

  // 2. Half-width law.
  if (fhw.size() >= 2) {
    a.half_width_fit = linear_fit(fhw, hw15);
    a.lambda_half_width = a.half_width_fit.intercept / a.half_width_fit.slope;
  } else {
    a.lambda_half_width = kNaN;
  }

  // Momentum flux.
  a.K_exit_poiseuille = 1.2 * a.U_j * a.U_j * b;
  double ksum = 0;
  std::size_t kn = 0;
  for (std::size_t k = 0; k < n; ++k) {
    a.K_profile.push_back(trapezoid_u2(s.offsets, s.profiles[k]));
    if (in_fit[k]) {
      ksum += a.K_profile.back();
      ++kn;
    }
  }
  a.K_mean = kn ? ksum / double(kn) : kNaN;
  a.nu_from_decay = 3 * a.K_mean * a.K_mean * a.inv_cube_fit.slope / 32;

  // Reference curves at x = h + lambda.
  for (std::size_t k = 0; k < n; ++k) {
    const double x = s.h[k] + a.lambda;
    a.u_eq2.push_back(u_m_eq2_poiseuille(a.U_j, a.Re_j, x, b));
    a.u_eq3.push_back(u_m_eq3_uniform(a.U_j, a.Re_j, x, b));
    a.u_eq4.push_back(u_m_eq4_round(a.U_j, a.Re_j, x, b));
    a.u_bickley.push_back(bickley_centreline(a.K_mean, nu, x));
    a.half_width_eq5.push_back(half_width_eq5(a.Re_j, x, b));
  }
  a.rms_rel_eq2 = rms_rel(a.u_m, a.u_eq2, in_fit);
  a.rms_rel_eq3 = rms_rel(a.u_m, a.u_eq3, in_fit);
  a.rms_rel_eq4 = rms_rel(a.u_m, a.u_eq4, in_fit);
  a.rms_rel_bickley = rms_rel(a.u_m, a.u_bickley, in_fit);
  a.rms_rel_eq5 = rms_rel(a.half_width, a.half_width_eq5, in_fit);

  // 3. Collapse onto sech^2.
  double r2 = 0;
  std::size_t rn = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double bh = s.half_width[k];
    if (!in_fit[k] || !(bh > 0)) continue;
    for (std::size_t p = 0; p < s.offsets.size(); ++p) {
      const double eta = s.offsets[p] / bh, u = s.profiles[k][p];
      if (std::abs(eta) > kCollapseEtaMax || std::isnan(u)) continue;
      const double un = u / s.u_m[k];
      a.collapse_eta.push_back(eta);
      a.collapse_u.push_back(un);
      const double r = un - sech2(kXiHalf * eta);
      r2 += r * r;
      ++rn;
    }
  }
  a.collapse_rms = rn ? std::sqrt(r2 / double(rn)) : kNaN;
  return a;
}

}  // namespace je::probe
