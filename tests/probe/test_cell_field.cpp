// CellField bilinear sampling and derived fields (|grad p|, shear stress).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/probe/cell_field.hpp"
#include "sim/probe/field_derivatives.hpp"

using namespace je::probe;

namespace {
// Cell-centred field f(x, y) on nx x ny cells of size dx.
template <class F>
std::vector<float> make_field(int nx, int ny, double dx, F f) {
  std::vector<float> v(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) v[std::size_t(j) * nx + i] = float(f((i + 0.5) * dx, (j + 0.5) * dx));
  return v;
}
}  // namespace

TEST_CASE("bilinear sampling is exact for a linear field and respects cell centres", "[unit]") {
  // Reference: bilinear interpolation reproduces f = 3 + 2x - 5y exactly (float storage:
  // tolerance 1e-5 relative).
  const double dx = 0.01;
  auto f = [](double x, double y) { return 3 + 2 * x - 5 * y; };
  const auto v = make_field(20, 10, dx, f);
  const CellField cf{v, 20, 10, dx};
  for (double x : {0.0051, 0.0333, 0.1, 0.19})
    for (double y : {0.0051, 0.047, 0.0949}) CHECK(sample_bilinear(cf, x, y) == Approx(f(x, y)).epsilon(1e-5));
  CHECK(std::isnan(sample_bilinear(cf, -0.001, 0.05)));
  CHECK(std::isnan(sample_bilinear(cf, 0.05, 0.1001)));
}

TEST_CASE("bilinear sampling drops solid (NaN) corners", "[unit]") {
  // Reference: with corner (1,1) solid, the sample is the renormalised mean of the three
  // fluid corners; at a solid cell centre it is NaN. Tolerance 1e-6.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> v{1, 2, 3, nan};  // 2 x 2
  const CellField cf{v, 2, 2, 1.0};
  // Centre of the 4 cells: weights 1/4 each, fluid corners 1, 2, 3 -> mean 2.
  CHECK(sample_bilinear(cf, 1.0, 1.0) == Approx(2.0).epsilon(1e-6));
  CHECK(std::isnan(sample_bilinear(cf, 1.5, 1.5)));
}

TEST_CASE("derived fields: |grad p| and simple-shear stress are exact for linear fields", "[unit]") {
  // Reference: p = 7 + 300 x + 400 y has |grad p| = 500 Pa/m everywhere (central and
  // one-sided differences are exact for linear fields, also next to a solid hole);
  // simple shear u = (G y, 0) has tau_xy = mu G (Newtonian). Tolerance 1e-4 (float storage).
  const int n = 16;
  const double dx = 1e-3;
  auto p = make_field(n, n, dx, [](double x, double y) { return 7 + 300 * x + 400 * y; });
  p[std::size_t(8) * n + 8] = std::numeric_limits<float>::quiet_NaN();  // a solid cell
  const CellField pf{p, n, n, dx};
  const auto g = gradient_magnitude(pf);
  CHECK(std::isnan(g[std::size_t(8) * n + 8]));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (!(i == 8 && j == 8)) CHECK(g[std::size_t(j) * n + i] == Approx(500).epsilon(1e-4));

  const double G = 40, mu = 847 * 5e-5;
  auto ux = make_field(n, n, dx, [&](double, double y) { return G * y; });
  auto uy = make_field(n, n, dx, [](double, double) { return 0.0; });
  const auto tau = shear_stress_from_velocity(CellField{ux, n, n, dx}, CellField{uy, n, n, dx}, mu);
  for (float t : tau) CHECK(t == Approx(mu * G).epsilon(1e-4));
}
