#pragma once
// [SECTION] probe statistics: least-squares line with standard errors, Pearson correlation.
// Plain serial sums in index order, so results are bit-identical for identical input
// (no thread count dependence). Cost O(n). Pairs with a NaN in either coordinate are skipped,
// because probes sample fields whose solid cells are NaN.
#include <cstddef>
#include <span>

namespace je::probe {

// y = intercept + slope * x, ordinary least squares.
// Standard errors from the residual variance s^2 = SSR / (n - 2) (Montgomery & Runger,
// "Applied Statistics", simple linear regression): se_slope = s / sqrt(Sxx),
// se_intercept = s * sqrt(1/n + mean_x^2 / Sxx). With n = 2 the errors are 0 (exact fit).
struct LinearFit {
  double slope = 0, intercept = 0;
  double se_slope = 0, se_intercept = 0;
  double r2 = 0;       // coefficient of determination (1 when all points lie on the line)
  std::size_t n = 0;   // points used (finite pairs)
  bool valid() const { return n >= 2; }
};

// Throws je::InputError when fewer than 2 finite pairs or x has zero spread.
LinearFit linear_fit(std::span<const double> x, std::span<const double> y);

// Pearson product-moment correlation in [-1, 1] over the finite pairs. NaN when fewer than
// 2 pairs or one of the variables is constant (correlation undefined).
double pearson(std::span<const double> a, std::span<const double> b);

}  // namespace je::probe
