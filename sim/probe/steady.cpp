// SteadyDetector: spread of the samples over a trailing window (see steady.hpp).
#include "sim/probe/steady.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/core.hpp"

namespace je::probe {

SteadyDetector::SteadyDetector(double tolerance, double window, std::size_t min_samples)
    : tol_(tolerance), window_(window), min_samples_(std::max<std::size_t>(2, min_samples)) {
  if (!(tolerance > 0)) throw InputError("steady", "analysis.steady_tolerance", "must be > 0");
  if (!(window > 0)) throw InputError("steady", "analysis.steady_window", "must be > 0 s");
}

bool SteadyDetector::update(double t, double q) {
  last_ = q;
  s_.emplace_back(t, q);
  // window start, inclusive: a sample taken exactly one window earlier (up to the rounding of
  // accumulated times) belongs to it
  const double t0 = t - window_ * (1 + 1e-9);
  // keep one sample at or before the window start so that the window is known to be covered
  while (s_.size() > 2 && s_[1].first <= t0) s_.pop_front();
  if (steady_) return true;
  if (s_.front().first > t0 || s_.size() < min_samples_) return false;
  double lo = q, hi = q;
  for (auto& [ti, qi] : s_)
    if (ti >= t0) {
      lo = std::min(lo, qi);
      hi = std::max(hi, qi);
    }
  change_ = (hi - lo) / std::max(std::abs(q), 1e-300);
  if (std::isfinite(change_) && change_ < tol_) {
    steady_ = true;
    t_steady_ = t;
  }
  return steady_;
}

}  // namespace je::probe
