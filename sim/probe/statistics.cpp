#include "sim/probe/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/core/core.hpp"

namespace je::probe {

namespace {

// Two-pass means then centred sums: better conditioned than raw sums of squares when x is
// an offset coordinate (h ~ 0.05 m with spread ~ 0.01 m).
struct Moments {
  std::size_t n = 0;
  double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
};

Moments moments(std::span<const double> x, std::span<const double> y) {
  ensure(x.size() == y.size(), "probe::moments: x and y differ in length");
  Moments m;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    m.mx += x[i];
    m.my += y[i];
    ++m.n;
  }
  if (m.n == 0) return m;
  m.mx /= double(m.n);
  m.my /= double(m.n);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double dx = x[i] - m.mx, dy = y[i] - m.my;
    m.sxx += dx * dx;
    m.syy += dy * dy;
    m.sxy += dx * dy;
  }
  return m;
}

}  // namespace

LinearFit linear_fit(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw InputError("probe", "linear_fit", "x and y have different lengths");
  const Moments m = moments(x, y);
  if (m.n < 2)
    throw InputError("probe", "linear_fit",
                     "fewer than 2 finite points (" + std::to_string(m.n) +
                         "); widen the fit range");
  if (!(m.sxx > 0))
    throw InputError("probe", "linear_fit", "all x values are equal; the slope is undefined");
  LinearFit f;
  f.n = m.n;
  f.slope = m.sxy / m.sxx;
  f.intercept = m.my - f.slope * m.mx;
  const double ssr = std::max(0.0, m.syy - f.slope * m.sxy);
  f.r2 = m.syy > 0 ? 1.0 - ssr / m.syy : 1.0;
  if (m.n > 2) {
    const double s2 = ssr / double(m.n - 2);
    f.se_slope = std::sqrt(s2 / m.sxx);
    f.se_intercept = std::sqrt(s2 * (1.0 / double(m.n) + m.mx * m.mx / m.sxx));
  }
  return f;
}

double pearson(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw InputError("probe", "pearson", "inputs have different lengths");
  const Moments m = moments(a, b);
  if (m.n < 2 || !(m.sxx > 0) || !(m.syy > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double r = m.sxy / std::sqrt(m.sxx * m.syy);
  return std::clamp(r, -1.0, 1.0);
}

}  // namespace je::probe
