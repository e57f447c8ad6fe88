#pragma once
// [SECTION] SteadyDetector: has a monitored quantity stopped changing?
//
// A steady quantity (drag on an obstacle, the centreline speed of a free jet) is read once the
// flow has settled, not after a fixed duration: a fixed duration either wastes time or stops
// early (at 10 cells per diameter the cylinder drag still moves by 0.56 % between 20 s and 30 s
// of simulated time). Criterion: over the last `window` seconds, the spread of the samples,
// max - min, is below tolerance * |latest sample| (relative; absolute below a floor of
// 1e-300 to avoid a zero division). The window must be covered by samples (the first sample
// at least `window` before the latest), and at least `min_samples` samples lie in it, so a
// quantity sampled once cannot be declared steady. Decaying transients q(t) = q0 + A e^(-t/T)
// are declared steady when A e^(-t/T) (e^(window/T) - 1) < tol |q|: after about
// T ln(A / (tol q)) for window ~ T. A periodic quantity (vortex shedding) of relative amplitude
// above the tolerance never becomes steady: the run then lasts its duration.
// Cost: O(samples in the window) per update (a deque scan); samples are taken at window/20.
#include <cstddef>
#include <deque>
#include <utility>

namespace je::probe {

class SteadyDetector {
 public:
  // Throws je::InputError for tolerance <= 0 or window <= 0.
  SteadyDetector(double tolerance, double window, std::size_t min_samples = 10);

  // Spacing of samples the caller should use (s).
  double sample_interval() const { return window_ / 20.0; }
  // Adds a sample at time t (s); returns true once steady (and stays true).
  bool update(double t, double q);
  bool steady() const { return steady_; }
  double steady_time() const { return t_steady_; }      // s, when it became steady (-1: not yet)
  double last_value() const { return last_; }
  double relative_change() const { return change_; }    // spread / |q| over the last window

  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp)
    a(s_, steady_, t_steady_, last_, change_);
  }

 private:
  double tol_, window_;
  std::size_t min_samples_;
  std::deque<std::pair<double, double>> s_;
  bool steady_ = false;
  double t_steady_ = -1, last_ = 0, change_ = 1e300;
};

}  // namespace je::probe
