// StaticFill (sim/coupling/static_fill.hpp): the compiled fill for bodies at rest must give the
// same ghost values and the same momentum exchange as the general per-body fill
// (wall_fill.hpp), and asking for forces must not change the lattice.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sim/coupling/geometry.hpp"
#include "sim/coupling/static_fill.hpp"
#include "sim/coupling/wall_fill.hpp"
#include "sim/lbm/lattice.hpp"

using namespace je;
using namespace je::coupling;

namespace {

template <class T>
void random_populations(lbm::Lattice<T>& lat, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.9, 1.1);
  const std::size_t n = std::size_t(lat.nx() + 2) * std::size_t(lat.ny() + 2);
  for (int q = 0; q < lbm::kQ; ++q)
    for (std::size_t c = 0; c < n; ++c) lat.src(q)[c] = T(lbm::kW[q] * u(rng));
}

template <class T>
void compare(WallScheme scheme, double tol) {
  // 14 disks of radius 2.6-4.4 cells, some touching (narrow gaps: the Bouzidi fallback) and
  // one cut by the domain edge, on a 90 x 60 lattice.
  lbm::Lattice<T> a(90, 60), b(90, 60);
  BodyMotion m;
  m.resize(14);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 90.0), uy(3.0, 40.0), ur(2.6, 4.4);
  for (int i = 0; i < 14; ++i) {
    m.x[i] = ux(rng);
    m.y[i] = uy(rng);
    m.r[i] = ur(rng);
  }
  m.x[1] = m.x[0] + m.r[0] + m.r[1] + 0.3;  // a narrow gap
  m.y[1] = m.y[0];
  const LinkSet la = build_fixed_disks(grid_of(a), a.flags(), m);
  const LinkSet lb = build_fixed_disks(grid_of(b), b.flags(), m);
  REQUIRE(la.size() > 500);
  random_populations(a, 3);
  random_populations(b, 3);
  const StaticFill<T> sf(lb, m, scheme);
  REQUIRE(sf.size() == lb.size());

  BodyForces fa, fb;
  pick_wall_fill<T>(scheme)(a, la, m, fa);
  // forces first (read-only), then the fill
  const std::size_t n = std::size_t(92) * 62;
  std::vector<T> before(n * lbm::kQ);
  for (int q = 0; q < lbm::kQ; ++q) std::memcpy(&before[q * n], b.src(q), n * sizeof(T));
  sf.forces(b, fb);
  bool unchanged = true;
  for (int q = 0; q < lbm::kQ; ++q) unchanged = unchanged && std::memcmp(&before[q * n], b.src(q), n * sizeof(T)) == 0;
  CHECK(unchanged);
  sf.fill(b);

  double max_ghost = 0;
  for (int q = 0; q < lbm::kQ; ++q)
    for (std::size_t c = 0; c < n; ++c)
      max_ghost = std::max(max_ghost, std::abs(double(a.src(q)[c]) - double(b.src(q)[c])));
  double max_f = 0, scale = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    max_f = std::max({max_f, std::abs(fa.fx[i] - fb.fx[i]), std::abs(fa.fy[i] - fb.fy[i]),
                      std::abs(fa.tz[i] - fb.tz[i]) / 5.0});
    scale = std::max({scale, std::abs(fa.fx[i]), std::abs(fa.fy[i])});
  }
  INFO("max ghost difference " << max_ghost << ", max force difference " << max_f << " (forces up to " << scale << ")");
  CHECK(scale > 1e-3);  // random populations: the forces are not trivially zero
  CHECK(max_ghost <= tol);
  CHECK(max_f <= 1e3 * tol * scale + 1e-13);
}

}  // namespace

TEST_CASE("static fill equals the general fill for bodies at rest (Bouzidi, simple, double, float)",
          "[unit]") {
  // Reference: the per-body fill of wall_fill.hpp with u_w = 0 (same formulas). Tolerance: a few
  // rounding steps of T (1/(2q) is precomputed instead of divided; sums in another order).
  compare<double>(WallScheme::Bouzidi, 1e-15);
  compare<double>(WallScheme::Simple, 0.0);
  compare<float>(WallScheme::Bouzidi, 2e-7);
  compare<float>(WallScheme::Simple, 0.0);
}
