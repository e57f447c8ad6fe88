#include "sim/probe/first_motion.hpp"

#include <algorithm>
#include <cmath>

#include "sim/core/core.hpp"

namespace je::probe {

FirstMotionDetector::FirstMotionDetector(std::span<const double> sx, std::span<const double> sy,
                                         std::span<const double> d, double threshold_fraction,
                                         double axis_x, double H, std::size_t keep_first_n,
                                         unsigned persist_checks)
    : x0_(sx.begin(), sx.end()),
      y0_(sy.begin(), sy.end()),
      d_(d.begin(), d.end()),
      axis_x_(axis_x),
      H_(H),
      keep_(keep_first_n),
      persist_(persist_checks) {
  const char* where = "probe.first_motion";
  if (sy.size() != sx.size() || d.size() != sx.size())
    throw InputError(where, "settled", "x, y and diameters differ in length");
  if (!(threshold_fraction > 0))
    throw InputError(where, "threshold_fraction", "must be > 0 (fraction of the diameter)");
  if (!(H > 0)) throw InputError(where, "H", "nozzle height must be > 0 (m)");
  if (persist_checks == 0) throw InputError(where, "persist_checks", "must be >= 1");
  thr2_.resize(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0)) throw InputError(where, "diameters", "grain diameters must be > 0 (m)");
    const double t = threshold_fraction * d[i];
    thr2_[i] = t * t;
  }
  run_.assign(d.size(), 0);
  onset_.resize(d.size());
  recorded_.assign(d.size(), 0);
}

bool FirstMotionDetector::update(double t, const double* x, const double* y,
                                 double inlet_velocity) {
  if (done()) return false;
  std::vector<FirstMover> fresh;
  for (std::size_t i = 0; i < x0_.size(); ++i) {
    if (recorded_[i]) continue;
    const double ex = x[i] - x0_[i], ey = y[i] - y0_[i];
    const double r2 = ex * ex + ey * ey;
    if (!(r2 >= thr2_[i])) {  // NaN positions count as not moved
      run_[i] = 0;
      continue;
    }
    if (run_[i] == 0) {
      FirstMover& m = onset_[i];
      m.id = i;
      m.t = t;
      m.x = x[i];
      m.y = y[i];
      m.settled_x = x0_[i];
      m.settled_y = y0_[i];
      m.x_over_H = (x0_[i] - axis_x_) / H_;
      m.inlet_velocity = inlet_velocity;
      m.displacement = std::sqrt(r2);
      m.displacement_over_d = m.displacement / d_[i];
    }
    if (++run_[i] >= persist_) fresh.push_back(onset_[i]);
  }
  if (fresh.empty()) return false;
  std::sort(fresh.begin(), fresh.end(), [](const FirstMover& a, const FirstMover& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.displacement != b.displacement) return a.displacement > b.displacement;
    return a.id < b.id;
  });
  for (const FirstMover& m : fresh) {
    if (done()) break;
    movers_.push_back(m);
    recorded_[m.id] = 1;
  }
  return true;
}

}  // namespace je::probe
