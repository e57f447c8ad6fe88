#include "sim/probe/cell_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <limits>

#include "sim/core/core.hpp"

namespace je::probe {

void check_field(const CellField& f, const char* what) {
  if (f.nx < 2 || f.ny < 2 || !(f.dx > 0) ||
      f.data.size() != std::size_t(f.nx) * std::size_t(f.ny))
    throw InputError("probe", what,
                     std::string("field '") + what +
                         "' needs nx, ny >= 2, dx > 0 and nx*ny values");
}

double sample_bilinear(const CellField& f, double x, double y) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double lx = f.nx * f.dx, ly = f.ny * f.dx;
  if (!(x >= 0 && x <= lx && y >= 0 && y <= ly)) return kNaN;
  // Fractional index relative to cell centres.
  double fx = x / f.dx - 0.5, fy = y / f.dx - 0.5;
  fx = std::clamp(fx, 0.0, double(f.nx - 1));
  fy = std::clamp(fy, 0.0, double(f.ny - 1));
  int i0 = std::min(int(fx), f.nx - 2);
  int j0 = std::min(int(fy), f.ny - 2);
  const double tx = fx - i0, ty = fy - j0;
  const double w[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
  const float v[4] = {f.at(i0, j0), f.at(i0 + 1, j0), f.at(i0, j0 + 1), f.at(i0 + 1, j0 + 1)};
  double sw = 0, s = 0;
  for (int k = 0; k < 4; ++k) {
    if (std::isnan(v[k]) || w[k] == 0) continue;
    sw += w[k];
    s += w[k] * double(v[k]);
  }
  return sw > 0 ? s / sw : kNaN;
}

}  // namespace je::probe
