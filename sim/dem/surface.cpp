#include "sim/dem/surface.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/core.hpp"

namespace je::dem {

Surface detect_surface(const DiskView& d, const SurfaceSpec& spec) {
  if (!(spec.x_end > spec.x_begin)) throw DomainError("dem", "surface.x_end", "x_end must exceed x_begin");
  if (!(spec.mean_diameter > 0)) throw DomainError("dem", "surface.mean_diameter", "must be > 0");
  const double h = spec.sample_dx > 0 ? spec.sample_dx : spec.mean_diameter / 15.0;
  const long ns = static_cast<long>(std::floor((spec.x_end - spec.x_begin) / h)) + 1;
  Surface s;
  s.xs.resize(ns);
  s.elevation.assign(ns, -std::numeric_limits<double>::infinity());
  std::vector<long> owner(ns, -1);
  for (long k = 0; k < ns; ++k) s.xs[k] = spec.x_begin + k * h;
  for (std::size_t i = 0; i < d.n; ++i) {
    const double r = d.r[i], xc = d.x[i];
    const long k0 = std::max(0L, static_cast<long>(std::ceil((xc - r - spec.x_begin) / h)));
    const long k1 = std::min(ns - 1, static_cast<long>(std::floor((xc + r - spec.x_begin) / h)));
    for (long k = k0; k <= k1; ++k) {
      const double dx = s.xs[k] - xc;
      const double top = d.y[i] + std::sqrt(std::max(0.0, r * r - dx * dx));
      if (top > s.elevation[k]) {  // strict: ties keep the lower index (deterministic)
        s.elevation[k] = top;
        owner[k] = static_cast<long>(i);
      }
    }
  }
  // Prefix sums of the (finite) elevation for the running mean.
  std::vector<double> csum(ns + 1, 0.0);
  std::vector<long> ccount(ns + 1, 0);
  for (long k = 0; k < ns; ++k) {
    const bool ok = std::isfinite(s.elevation[k]);
    csum[k + 1] = csum[k] + (ok ? s.elevation[k] : 0.0);
    ccount[k + 1] = ccount[k] + (ok ? 1 : 0);
  }
  std::vector<long> ids;
  for (long o : owner)
    if (o >= 0) ids.push_back(o);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const double half_w = 0.5 * spec.window_diameters * spec.mean_diameter;
  for (long i : ids) {
    SurfaceGrain g;
    g.id = static_cast<std::size_t>(i);
    g.x = d.x[i];
    g.top = d.y[i] + d.r[i];
    const long k0 = std::max(0L, static_cast<long>(std::ceil((g.x - half_w - spec.x_begin) / h)));
    const long k1 = std::min(ns - 1, static_cast<long>(std::floor((g.x + half_w - spec.x_begin) / h)));
    const long cnt = k1 >= k0 ? ccount[k1 + 1] - ccount[k0] : 0;
    const double mean = cnt > 0 ? (csum[k1 + 1] - csum[k0]) / cnt : g.top;
    g.prominence = g.top - mean;
    s.grains.push_back(g);
  }
  std::sort(s.grains.begin(), s.grains.end(),
            [](const SurfaceGrain& a, const SurfaceGrain& b) { return a.x < b.x || (a.x == b.x && a.id < b.id); });
  for (const auto& g : s.grains)
    if (g.prominence > spec.prominence_fraction * spec.mean_diameter &&
        std::abs(g.x - spec.axis_x) < spec.half_range)
      s.prominent.push_back(g);
  return s;
}

}  // namespace je::dem
