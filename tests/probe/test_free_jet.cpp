// Free-jet probe and analysis against the Bickley plane jet (docs/references.md §5) and the
// paper's eqs. (2)-(5) (Cuellar et al., Section 3.1).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sim/core/core.hpp"
#include "sim/probe/free_jet.hpp"

using namespace je::probe;

namespace {

// The paper's jet (Table 1): b = 5 mm, nu = 5e-5 m^2/s, dx = 0.23 mm; Poiseuille exit of
// peak 0.6 m/s -> U_mean = 0.4 m/s, K = (6/5) U_mean^2 b = 9.6e-4 m^3/s^2. Virtual origin
// lambda = 4 mm above the nozzle (~17 cells). 435 x 435 cells = 0.1 m square.
constexpr double kB = 5e-3, kNu = 5e-5, kDx = 2.3e-4, kUPeak = 0.6, kUMean = 0.4;
constexpr double kK = 1.2 * kUMean * kUMean * kB, kLambda = 4e-3;
constexpr int kN = 435;
const JetGeometry kGeom{0.05 + 0.3 * kDx, kN * kDx, kB};  // axis off the cell centres

// uy field (jet pointing down) from a profile law u(offset, x_virtual).
template <class Profile>
std::vector<float> make_jet(Profile prof) {
  std::vector<float> v(std::size_t(kN) * kN);
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const double xc = (i + 0.5) * kDx, yc = (j + 0.5) * kDx;
      const double xv = kGeom.y_nozzle - yc + kLambda;
      v[std::size_t(j) * kN + i] = float(-prof(xc - kGeom.axis_x, xv));
    }
  return v;
}

double bickley(double off, double xv) {
  const double um = bickley_centreline(kK, kNu, xv);
  const double xi = std::cbrt(kK / (48 * kNu * kNu * xv * xv)) * off;
  const double c = std::cosh(xi);
  return um / (c * c);
}

std::vector<double> heights() {
  std::vector<double> h;  // 10, 12.5, ..., 80 mm (29 heights; 25 in the fit range)
  for (int k = 0; k <= 28; ++k) h.push_back(0.01 + 0.0025 * k);
  return h;
}

}  // namespace

TEST_CASE("paper eqs. (2)-(5) and the Bickley laws match hand values", "[unit]") {
  // Reference: hand evaluation at U_j = 0.4 m/s, b = 5 mm, nu = 5e-5 (Re_j = 40),
  // x = h + lambda = 0.054 m, x/b = 10.8:
  //  eq.(2) 0.4*0.3*200^(1/3)/10.8^(1/3) = 0.317480; eq.(3) 0.4*0.454*40^(1/3)/10.8^(1/3)
  //  = 0.280971; eq.(4) 0.4*(3/32)*40/10.8 = 0.138889; eq.(5) 3.2*0.054*40^(-2/3)/10.8^(1/3)
  //  = 6.68389e-3 m. Bickley with K = (6/5)U_j^2 b equals eq. (2) (docs/references.md §5) and
  //  b_1/2 = 3.203 (nu^2 x^2/K)^(1/3) = 6.2957e-3 m. Tolerance 1e-5 relative (the 3.203
  //  constant is rounded, so 2e-4 there).
  const double Re = 40, x = 0.054;
  CHECK(u_m_eq2_poiseuille(0.4, Re, x, kB) == Approx(0.317480210).epsilon(1e-6));
  CHECK(u_m_eq3_uniform(0.4, Re, x, kB) == Approx(0.280970844).epsilon(1e-6));
  CHECK(u_m_eq4_round(0.4, Re, x, kB) == Approx(0.138888889).epsilon(1e-6));
  CHECK(half_width_eq5(Re, x, kB) == Approx(6.683888e-3).epsilon(1e-5));
  CHECK(bickley_centreline(kK, kNu, x) == Approx(u_m_eq2_poiseuille(0.4, Re, x, kB)).epsilon(1e-4));
  CHECK(bickley_half_width(kK, kNu, x) == Approx(6.295676e-3).epsilon(2e-4));
  CHECK(std::isnan(u_m_eq3_uniform(0.4, Re, -1e-3, kB)));
}

TEST_CASE("profile half-width interpolates the u_m/2 crossing on both sides", "[unit]") {
  // Reference: triangle u = 1 - |x|/4 on x = -3..3 crosses 1/2 at |x| = 2 exactly on both
  // sides (linear interpolation is exact); a profile cut on one side uses the other.
  std::vector<double> o{-3, -2.5, -1, 0, 1, 1.5, 3}, u;
  for (double v : o) u.push_back(1 - std::abs(v) / 4);
  CHECK(profile_half_width(o, u, 1.0) == Approx(2.0).epsilon(1e-12));
  u[0] = u[1] = std::nan("");
  CHECK(profile_half_width(o, u, 1.0) == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("free-jet analysis recovers a synthetic Bickley jet", "[validation]") {
  // Reference: Bickley 1937 plane jet (docs/references.md §5) with K = 9.6e-4 m^3/s^2,
  // nu = 5e-5 m^2/s, lambda = 4 mm, sampled on the paper's lattice (dx = 0.23 mm).
  // Tolerances: exponent -1/3 within 1 %; lambda (both estimates) within 3 cells;
  // K (profiles and decay slope) within 1 %; nu from the slope within 2 %;
  // eq. (2) deviation < 1 % (it IS Bickley for a Poiseuille exit of mean U_j = 2/3 u_peak);
  // eq. (3) relative deviation = 0.5130/0.454 - 1 = 13.0 % +- 1 %; collapse RMS < 5e-3.
  const auto v = make_jet(bickley);
  const CellField f{v, kN, kN, kDx};
  const auto h = heights();
  const FreeJetSamples s = sample_free_jet(f, JetVelocity::MinusUy, kGeom, h, 0.048);
  REQUIRE(s.u_m.size() == h.size());
  const FreeJetAnalysis a = analyse_free_jet(s, kUPeak, kB, kNu, 0.02, 0.0801);
  CHECK(a.U_j == Approx(kUMean));
  CHECK(a.Re_j == Approx(40));
  CHECK(a.exponent == Approx(-1.0 / 3.0).epsilon(0.01));
  CHECK(std::abs(a.lambda - kLambda) < 3 * kDx);
  CHECK(a.exponent_free == Approx(-1.0 / 3.0).epsilon(0.01));
  CHECK(std::abs(a.lambda_free - kLambda) < 3 * kDx);
  CHECK(std::abs(a.lambda_half_width - kLambda) < 3 * kDx);
  CHECK(a.K_mean == Approx(kK).epsilon(0.01));
  CHECK(a.K_exit_poiseuille == Approx(kK).epsilon(1e-12));
  CHECK(a.K_from_decay == Approx(kK).epsilon(0.01));
  CHECK(a.nu_from_decay == Approx(kNu).epsilon(0.02));
  CHECK(a.rms_rel_bickley < 0.01);
  CHECK(a.rms_rel_eq2 < 0.01);
  CHECK(a.rms_rel_eq3 == Approx(0.51299 / 0.454 - 1).margin(0.01));
  CHECK(a.rms_rel_eq4 > 0.3);  // the 3D law decays as 1/x: far off
  CHECK(a.collapse_rms < 5e-3);
  CHECK(a.collapse_eta.size() == a.collapse_u.size());
  CHECK(a.collapse_u.size() > 100);
  INFO("exponent " << a.exponent << " lambda " << a.lambda << " lambda_b " << a.lambda_half_width
                   << " K " << a.K_mean << " collapse " << a.collapse_rms);
  CHECK(a.n_fit == 25);
}

TEST_CASE("free-jet collapse residual flags a non-Bickley profile", "[validation]") {
  // Reference: a Gaussian of constant width sigma = 4 mm (not self-similar in the Bickley
  // sense, wrong shape) with the Bickley u_m(h). Normalised by its own b_1/2 it differs from
  // sech^2(0.8814 eta) by up to 0.05 (eta ~ 2): RMS over |eta| <= 2.5 must exceed 0.02,
  // i.e. at least 4x the Bickley pass threshold, so the residual can fail. Its half-width
  // does not grow, so the half-width estimate of lambda is far off (> 10 cells).
  const double sigma = 4e-3;
  const auto v = make_jet([&](double off, double xv) {
    return bickley_centreline(kK, kNu, xv) * std::exp(-off * off / (2 * sigma * sigma));
  });
  const CellField f{v, kN, kN, kDx};
  const FreeJetSamples s = sample_free_jet(f, JetVelocity::MinusUy, kGeom, heights(), 0.048);
  const FreeJetAnalysis a = analyse_free_jet(s, kUPeak, kB, kNu, 0.02, 0.0801);
  INFO("collapse " << a.collapse_rms);
  CHECK(a.collapse_rms > 0.02);
  CHECK(a.exponent == Approx(-1.0 / 3.0).epsilon(0.01));  // the centreline is still Bickley
  CHECK(!(std::abs(a.lambda_half_width - kLambda) < 10 * kDx));
}

TEST_CASE("free power-law fit tells a x^-1/2 decay from the Bickley -1/3", "[validation]") {
  // Reference: a sech^2 jet whose centreline decays as u_m = 0.3 (x/0.05)^(-1/2) (a
  // round-jet-like law, not Bickley), same lambda: the free fit must return n = -1/2 within
  // 1 % and lambda within 3 cells, i.e. it does not force -1/3.
  const auto v = make_jet([](double off, double xv) {
    const double um = 0.3 / std::sqrt(xv / 0.05);
    const double c = std::cosh(0.8814 * off / 5e-3);
    return um / (c * c);
  });
  const CellField f{v, kN, kN, kDx};
  const FreeJetSamples s = sample_free_jet(f, JetVelocity::MinusUy, kGeom, heights(), 0.048);
  const FreeJetAnalysis a = analyse_free_jet(s, kUPeak, kB, kNu, 0.02, 0.0801);
  INFO("n_free " << a.exponent_free << " lambda_free " << a.lambda_free);
  CHECK(a.exponent_free == Approx(-0.5).epsilon(0.01));
  CHECK(std::abs(a.lambda_free - kLambda) < 3 * kDx);
}

TEST_CASE("free-jet analysis rejects bad arguments", "[unit]") {
  FreeJetSamples s;
  CHECK_THROWS_AS(analyse_free_jet(s, 0.6, kB, kNu, 0.02, 0.08), je::InputError);
  CHECK_THROWS_AS(analyse_free_jet(s, 0.6, kB, -1, 0.02, 0.08), je::InputError);
  CHECK_THROWS_AS(analyse_free_jet(s, 0.6, kB, kNu, 0.08, 0.02), je::InputError);
}
