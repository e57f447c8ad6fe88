// Impinging-jet probes: eq. (6) centreline, surface profiles, per-grain hot spots
// (Cuellar et al., Section 3.2, Figs. 7-9).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "sim/probe/impinging_jet.hpp"

using namespace je::probe;

namespace {

constexpr double kDx = 2.3e-4;  // paper Table 1 lattice
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

template <class F>
std::vector<float> make_field(int nx, int ny, F f) {
  std::vector<float> v(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) v[std::size_t(j) * nx + i] = float(f((i + 0.5) * kDx, (j + 0.5) * kDx));
  return v;
}

// Cells whose centre lies inside any of the circles become solid (NaN).
void carve(std::vector<float>& v, int nx, const std::vector<double>& cx,
           const std::vector<double>& cy, const std::vector<double>& rh) {
  for (std::size_t k = 0; k < cx.size(); ++k)
    for (std::size_t c = 0; c < v.size(); ++c) {
      const double x = (double(c % nx) + 0.5) * kDx, y = (double(c / nx) + 0.5) * kDx;
      if (std::hypot(x - cx[k], y - cy[k]) < rh[k]) v[c] = kNaNf;
    }
}

}  // namespace

TEST_CASE("eq. (6) near-wall centreline law matches hand values", "[unit]") {
  // Reference: paper eq. (6), U_j = 0.4 m/s, b = 5 mm, H = 70 mm, h/H = 0.9:
  // 5.5 * 0.4 * sqrt(0.1) * sqrt(5/70) = 0.185934 m/s; zero at the wall; NaN outside
  // 0.75 <= h/H <= 1. Tolerance 1e-6 relative.
  CHECK(u_m_eq6(0.4, 0.063, 0.07, 5e-3) == Approx(0.18593394).epsilon(1e-6));
  CHECK(u_m_eq6(0.4, 0.07, 0.07, 5e-3) == Approx(0).margin(1e-15));
  CHECK(std::isnan(u_m_eq6(0.4, 0.035, 0.07, 5e-3)));
}

TEST_CASE("impinging centreline deviation from eq. (6) separates a matching and a free jet", "[validation]") {
  // Reference: a synthetic axis velocity equal to eq. (6) for h/H >= 0.75 (constant above)
  // over a flat solid bed H = 300 cells below the nozzle: RMS(u - u_eq6)/U_j < 0.02 (bilinear
  // error of sqrt(1 - h/H) in the last cell only). A jet that ignores the wall (u = 0.5 m/s
  // on the axis) must deviate by > 0.5 U_j.
  const int nx = 64, ny = 320, bed = 20;
  const double H = (ny - bed) * kDx, U_j = 0.4, b = 5e-3;
  const JetGeometry g{0.5 * nx * kDx, ny * kDx, b};
  auto law = [&](double, double y) {
    if (y < bed * kDx) return std::nan("");
    const double h = std::min(g.y_nozzle - y, H);
    return -u_m_eq6(U_j, std::max(h, 0.75 * H), H, b);
  };
  const auto v = make_field(nx, ny, law);
  const auto c = sample_impinging_centreline(CellField{v, nx, ny, kDx}, JetVelocity::MinusUy, g, H, U_j, 121);
  CHECK(c.h.size() == 121);
  CHECK(c.n_eq6 >= 30);
  INFO("rms dev " << c.rms_dev_eq6);
  CHECK(c.rms_dev_eq6 < 0.02);
  const auto w = make_field(nx, ny, [&](double, double y) { return y < bed * kDx ? std::nan("") : -0.5; });
  const auto cw = sample_impinging_centreline(CellField{w, nx, ny, kDx}, JetVelocity::MinusUy, g, H, U_j, 121);
  CHECK(cw.rms_dev_eq6 > 0.5);
}

TEST_CASE("surface profiles sample the fields along the surface line", "[unit]") {
  // Reference: linear fields are reproduced exactly by bilinear sampling (float storage,
  // 1e-5); the velocity-gradient shear of simple shear u = (G y, 0) is mu G exactly.
  const int n = 80;
  auto fs = make_field(n, n, [](double x, double y) { return 0.1 + 2 * x + 3 * y; });
  auto fp = make_field(n, n, [](double x, double y) { return 50 - 300 * x + 100 * y; });
  auto ft = make_field(n, n, [](double x, double) { return 0.2 + 10 * x; });
  const double G = 30, mu = 847 * 5e-5;
  auto ux = make_field(n, n, [&](double, double y) { return G * y; });
  auto uy = make_field(n, n, [](double, double) { return 0.0; });
  const CellField S{fs, n, n, kDx}, P{fp, n, n, kDx}, T{ft, n, n, kDx}, UX{ux, n, n, kDx}, UY{uy, n, n, kDx};
  std::vector<double> x{0.004, 0.009, 0.013}, ys{0.002, 0.0031, 0.0025};
  const double cl = 1.5 * kDx, axis = 0.009, H = 0.07, p_ref = 40;
  const auto s = sample_surface_profiles(S, P, T, x, ys, cl, axis, H, p_ref);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double y = ys[k] + cl;
    CHECK(s.y[k] == Approx(y));
    CHECK(s.x_over_H[k] == Approx((x[k] - axis) / H));
    CHECK(s.speed[k] == Approx(0.1 + 2 * x[k] + 3 * y).epsilon(1e-5));
    CHECK(s.pressure[k] == Approx(50 - 300 * x[k] + 100 * y - p_ref).epsilon(1e-5));
    CHECK(s.shear[k] == Approx(0.2 + 10 * x[k]).epsilon(1e-5));
  }
  const auto s2 = sample_surface_profiles(S, P, UX, UY, mu, x, ys, cl, axis, H);
  for (double t : s2.shear) CHECK(t == Approx(mu * G).epsilon(1e-4));
}

TEST_CASE("ring sampling finds the analytic maximum around grains, skipping solids", "[validation]") {
  // Reference: p = 100 + 2000 x + 1500 y has |grad p| = 2500 Pa/m everywhere (exact also with
  // one-sided differences at the solid); tau = 3 + 50 x + 20 y peaks on a ring of radius
  // rho at tau(c) + rho sqrt(50^2 + 20^2) (direction atan(20/50)); ring discretisation error
  // < rho*53.9*(dtheta/2)^2/2 ~ 1e-7 Pa. Tolerance 1e-4 relative. The grain interiors
  // (r < r_h = 0.8 R) are NaN, so any read inside r_h would poison the maximum.
  const int n = 120;
  std::vector<double> gx{0.006, 0.0125, 0.019}, gy{0.010, 0.0135, 0.0115}, R{1.5e-3, 1.2e-3, 1.8e-3};
  std::vector<double> rh;
  for (double r : R) rh.push_back(0.8 * r);
  auto p = make_field(n, n, [](double x, double y) { return 100 + 2000 * x + 1500 * y; });
  auto t = make_field(n, n, [](double x, double y) { return 3 + 50 * x + 20 * y; });
  carve(p, n, gx, gy, rh);
  carve(t, n, gx, gy, rh);
  std::vector<std::size_t> ids{11, 22, 33}, prom{22};
  std::vector<double> force{0.01, 0.03, 0.02};
  SurfaceGrains sg{ids, gx, gy, R, force, 0.8, prom};
  const double axis = 0.0125, H = 0.07;
  const auto h = analyse_grain_hot_spots(CellField{p, n, n, kDx}, CellField{t, n, n, kDx}, sg, axis, H);
  REQUIRE(h.ids.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const double ring = 0.8 * R[k] + 1.5 * kDx;
    CHECK(h.max_grad_p[k] == Approx(2500).epsilon(1e-4));
    CHECK(h.max_shear[k] == Approx(3 + 50 * gx[k] + 20 * gy[k] + ring * std::hypot(50.0, 20.0)).epsilon(1e-4));
    CHECK(h.x_over_H[k] == Approx((gx[k] - axis) / H));
  }
  CHECK(h.peak_force_id == 22);
  CHECK(h.peak_force_x_over_H == Approx(0).margin(1e-12));
  CHECK(h.peak_shear_id == 33);
  CHECK(h.prominent == prom);
}

TEST_CASE("hot-spot correlations of perfectly correlated grain loads are 1", "[validation]") {
  // Reference: with p = C x^2 (|grad p| = 2 C x, exact for central differences, linear so
  // exact under bilinear sampling), tau = 3 + 50 x and F = 7 (x + rho) N/m, all three are
  // affine in the ring's outermost x = x_g + rho: Pearson r = 1 pairwise (tolerance 1e-6);
  // |grad p| ring maximum = 2 C (x_g + rho) within 1e-4.
  const int n = 140;
  const double C = 1e5;
  std::vector<double> gx{0.005, 0.009, 0.0135, 0.018, 0.024}, gy{0.01, 0.011, 0.0095, 0.0105, 0.01},
      R{1.5e-3, 1.1e-3, 1.7e-3, 1.3e-3, 1.5e-3}, force;
  std::vector<std::size_t> ids{0, 1, 2, 3, 4};
  for (std::size_t k = 0; k < gx.size(); ++k) force.push_back(7 * (gx[k] + 0.8 * R[k] + 1.5 * kDx));
  auto p = make_field(n, n, [&](double x, double) { return C * x * x; });
  auto t = make_field(n, n, [](double x, double) { return 3 + 50 * x; });
  SurfaceGrains sg{ids, gx, gy, R, force, 0.8, {}};
  const auto h = analyse_grain_hot_spots(CellField{p, n, n, kDx}, CellField{t, n, n, kDx}, sg, 0.014, 0.07);
  for (std::size_t k = 0; k < gx.size(); ++k)
    CHECK(h.max_grad_p[k] == Approx(2 * C * (gx[k] + 0.8 * R[k] + 1.5 * kDx)).epsilon(1e-4));
  CHECK(h.corr_gradp_shear == Approx(1).epsilon(1e-6));
  CHECK(h.corr_gradp_force == Approx(1).epsilon(1e-6));
  CHECK(h.corr_shear_force == Approx(1).epsilon(1e-6));
  CHECK(h.peak_gradp_id == 4);
  // Velocity-gradient path: u = (G y, 0) gives tau = mu G on every ring (tolerance 1e-4).
  const double G = 30, mu = 847 * 5e-5;
  auto ux = make_field(n, n, [&](double, double y) { return G * y; });
  auto uy = make_field(n, n, [](double, double) { return 0.0; });
  const auto hv = analyse_grain_hot_spots(CellField{p, n, n, kDx}, CellField{ux, n, n, kDx},
                                          CellField{uy, n, n, kDx}, mu, sg, 0.014, 0.07);
  for (double t : hv.max_shear) CHECK(t == Approx(mu * G).epsilon(1e-4));
  CHECK(h.peak_shear_id == 4);
  CHECK(h.peak_force_id == 4);
}
