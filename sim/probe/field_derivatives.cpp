#include "sim/probe/field_derivatives.hpp"

#include <cmath>
#include <limits>

#include "sim/core/core.hpp"

namespace je::probe {

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// d f / d x (axis 0) or d f / d y (axis 1) at cell (i, j), per metre.
double derivative(const CellField& f, int i, int j, int axis) {
  const int di = axis == 0 ? 1 : 0, dj = axis == 0 ? 0 : 1;
  const int n = axis == 0 ? f.nx : f.ny;
  const int k = axis == 0 ? i : j;
  const double c = f.at(i, j);
  const double m = k - 1 >= 0 ? double(f.at(i - di, j - dj)) : std::nan("");
  const double p = k + 1 < n ? double(f.at(i + di, j + dj)) : std::nan("");
  const bool hm = !std::isnan(m), hp = !std::isnan(p);
  if (hm && hp) return (p - m) / (2 * f.dx);
  if (hp) return (p - c) / f.dx;
  if (hm) return (c - m) / f.dx;
  return std::nan("");
}

}  // namespace

std::vector<float> gradient_magnitude(const CellField& p) {
  check_field(p, "pressure");
  std::vector<float> out(p.data.size(), kNaNf);
  for (int j = 0; j < p.ny; ++j)
    for (int i = 0; i < p.nx; ++i) {
      if (std::isnan(p.at(i, j))) continue;
      const double gx = derivative(p, i, j, 0), gy = derivative(p, i, j, 1);
      if (std::isnan(gx) || std::isnan(gy)) continue;
      out[std::size_t(j) * p.nx + i] = float(std::hypot(gx, gy));
    }
  return out;
}

std::vector<float> shear_stress_from_velocity(const CellField& ux, const CellField& uy,
                                              double mu) {
  check_field(ux, "ux");
  check_field(uy, "uy");
  if (ux.nx != uy.nx || ux.ny != uy.ny || ux.dx != uy.dx)
    throw InputError("probe", "uy", "ux and uy fields differ in size or cell size");
  if (!(mu > 0)) throw InputError("probe", "mu", "dynamic viscosity must be > 0 (mu = rho nu)");
  std::vector<float> out(ux.data.size(), kNaNf);
  for (int j = 0; j < ux.ny; ++j)
    for (int i = 0; i < ux.nx; ++i) {
      if (std::isnan(ux.at(i, j)) || std::isnan(uy.at(i, j))) continue;
      const double s = derivative(ux, i, j, 1) + derivative(uy, i, j, 0);
      if (std::isnan(s)) continue;
      out[std::size_t(j) * ux.nx + i] = float(mu * std::abs(s));
    }
  return out;
}

}  // namespace je::probe
