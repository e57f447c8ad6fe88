#include "render/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace je::render {

namespace {
double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}
}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double step = nice_step(hi - lo, target);
  const double eps = 1e-9 * (hi - lo);
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1) {
    double v = k * step;
    if (std::abs(v) < 1e-12 * step) v = 0;
    t.push_back(v);
    if (t.size() > 100) break;
  }
  return t;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> t;
  if (!(lo > 0) || !(hi > lo)) return t;
  const double a = std::log10(lo), b = std::log10(hi);
  if (b - a < 1.0) {
    for (double v : nice_ticks(lo, hi, 4)) if (v > 0) t.push_back(v);
    return t;
  }
  const int step = std::max(1, static_cast<int>(std::ceil((b - a) / 8)));
  for (int k = static_cast<int>(std::ceil(a - 1e-9)); k <= b + 1e-9; k += step)
    t.push_back(std::pow(10.0, k));
  if (b - a < 2.5) {  // short log axis: 1, 2, 5 per decade so it has more than two labels
    t.clear();
    for (int k = static_cast<int>(std::floor(a)); k <= static_cast<int>(std::ceil(b)); ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
      }
  }
  return t;
}

std::string format_tick(double v) {
  if (v == 0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  std::string s = buf;
  // "1e-03" -> "1e-3", "1e+03" -> "1e3"
  auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '-' || ex[0] == '+')) ex = ex.substr(1);
    while (ex.size() > 1 && ex[0] == '0') ex = ex.substr(1);
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}

std::vector<std::string> format_ticks(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  double amax = 0;
  for (double t : ticks)
    if (std::isfinite(t)) amax = std::max(amax, std::abs(t));
  const bool sci = amax >= 1e5 || (amax > 0 && amax < 1e-3);
  const int ex = sci ? static_cast<int>(std::floor(std::log10(amax))) : 0;
  const double scale = std::pow(10.0, -ex);
  // fewest decimals at which every (scaled) tick is exact to 1e-6 of the largest
  int dec = 0;
  for (; dec < 12; ++dec) {
    const double m = std::pow(10.0, dec);
    bool exact = true;
    for (double t : ticks) {
      if (!std::isfinite(t)) continue;
      const double v = t * scale * m;
      exact = exact && std::abs(v - std::round(v)) <= 1e-6 * std::max(1.0, amax * scale * m);
    }
    if (exact) break;
  }
  for (double t : ticks) {
    char buf[48];
    if (!std::isfinite(t)) {
      out.emplace_back("nan");
      continue;
    }
    double v = t * scale;
    if (std::abs(v) < 0.5 * std::pow(10.0, -dec)) v = 0;  // no "-0"
    if (sci && v != 0) std::snprintf(buf, sizeof buf, "%.*fe%d", dec, v, ex);
    else std::snprintf(buf, sizeof buf, "%.*f", dec, v);
    out.emplace_back(v == 0 ? "0" : buf);
  }
  return out;
}

}  // namespace je::render
