#pragma once
// [SECTION] FirstMotionDetector: which grains move first, when, where (paper Section 4,
// Fig. 10 first-mover topology, Fig. 11 critical inlet velocity).
//
// Criterion: displacement from the SETTLED position >= threshold_fraction x own diameter,
// holding for `persist_checks` consecutive checks. A speed threshold would not work with the
// paper's viscous-regularised Coulomb friction (F_t = -min(k_s |v_t|, mu F_n) sign v_t): a
// contact under a sub-critical tangential load is never stuck, it creeps at v_t = F_t / k_s.
// For Table 1 (D = 3 mm, rho_s = 2230, rho_f = 847 -> submerged weight ~ 0.1 N/m,
// mu = 0.3, k_s = 1.1e5) that is v_t <~ mu F_n / k_s ~ 3e-7 m/s (~1e-6 m/s at the most
// loaded contacts): < 1e-3 D over a 10 s run. A grain that is set in motion accelerates at
// a fraction of g and moves a diameter in well under a second (0.1 g -> 1 D in ~0.08 s).
// The settling jitter is the contact overlap, delta ~ F_n / k_n ~ 1e-6 m ~ 3e-4 D.
// Default 0.1 D sits between with two decades of margin on each side (kDefaultThresholdFraction).
// Default persistence: 3 checks (kDefaultPersistChecks) rejects a single-sample excursion
// (a rattler knocked and falling back) at a latency of 2 check intervals; the RECORDED time,
// position and inlet velocity are those of the first check of the run, i.e. of the onset.
//
// Ordering: by onset time; grains whose runs start at the same check by larger displacement,
// then by id. Deterministic, serial. Cost per update: O(n) (one squared distance per grain);
// an update after keep_first_n movers are recorded returns false at once.
#include <cstddef>
#include <span>
#include <vector>

namespace je::probe {

inline constexpr double kDefaultThresholdFraction = 0.1;
inline constexpr unsigned kDefaultPersistChecks = 3;

struct FirstMover {
  std::size_t id = 0;          // index into the arrays given at construction
  double t = 0;                // s, onset (first check above threshold)
  double x = 0, y = 0;         // m, position at onset
  double settled_x = 0, settled_y = 0;  // m
  double x_over_H = 0;         // (settled_x - axis_x) / H: where on the bed it started
  double inlet_velocity = 0;   // m/s at onset (Fig. 11: critical inlet velocity)
  double displacement = 0;     // m at onset
  double displacement_over_d = 0;
};

class FirstMotionDetector {
 public:
  // settled_x, settled_y, diameters: one entry per grain (m). Throws je::InputError on
  // mismatched sizes, non-positive diameters or H, threshold_fraction <= 0, persist_checks 0.
  FirstMotionDetector(std::span<const double> settled_x, std::span<const double> settled_y,
                      std::span<const double> diameters, double threshold_fraction,
                      double axis_x, double H, std::size_t keep_first_n = 5,
                      unsigned persist_checks = kDefaultPersistChecks);

  // One check at time t with current positions (n entries each). Returns true if at least
  // one new first mover was recorded by this call.
  bool update(double t, const double* x, const double* y, double inlet_velocity);

  const std::vector<FirstMover>& movers() const { return movers_; }
  bool done() const { return movers_.size() >= keep_; }
  std::size_t grain_count() const { return x0_.size(); }

  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp)
    a(x0_, y0_, thr2_, d_, run_, onset_, recorded_, movers_);
  }

 private:
  std::vector<double> x0_, y0_, thr2_, d_;
  std::vector<unsigned> run_;          // consecutive checks above threshold
  std::vector<FirstMover> onset_;      // state at the first check of the current run
  std::vector<char> recorded_;
  std::vector<FirstMover> movers_;
  double axis_x_, H_;
  std::size_t keep_;
  unsigned persist_;
};

}  // namespace je::probe
