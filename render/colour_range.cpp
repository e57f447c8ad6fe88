#include "render/colour_range.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/colormap.hpp"

namespace je::render {

ColourRange fix_range(const FieldView& f, std::string_view kind, double quantile) {
  const std::size_t n = std::min(f.data.size(), static_cast<std::size_t>(f.nx) * f.ny);
  if (n == 0) return {};
  if (!is_diverging(kind)) {
    float mx = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(f.data[k])) mx = std::max(mx, f.data[k]);
    return {0.0f, mx};
  }
  constexpr std::size_t kMaxSamples = 262144;
  const std::size_t stride = std::max<std::size_t>(1, n / kMaxSamples);
  std::vector<float> a;
  a.reserve(n / stride + 1);
  for (std::size_t k = 0; k < n; k += stride)
    if (std::isfinite(f.data[k])) a.push_back(std::abs(f.data[k]));
  if (a.empty()) return {};
  const double q = std::clamp(quantile, 0.0, 1.0);
  const std::size_t idx = std::min(a.size() - 1, static_cast<std::size_t>(q * (a.size() - 1) + 0.5));
  std::nth_element(a.begin(), a.begin() + idx, a.end());
  const float m = a[idx];
  return {-m, m};
}

ColourRange merge(ColourRange a, ColourRange b) {
  if (!a.valid()) return b;
  if (!b.valid()) return a;
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

}  // namespace je::render
