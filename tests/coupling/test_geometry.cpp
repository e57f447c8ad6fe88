// Link geometry from the exact circle / plane intersection (Bouzidi et al. 2001 q values).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sim/core/core.hpp"
#include "sim/coupling/coupled_step.hpp"
#include "sim/coupling/geometry.hpp"
#include "sim/lbm/collision.hpp"

using namespace je;
using namespace je::coupling;

TEST_CASE("circle link fraction: known configurations", "[unit]") {
  // East link from (2.5, 5.5), disk centre (5, 5.5), r = 1.7: wall at x = 3.3 -> q = 0.8.
  CHECK(circle_link_fraction(2.5, 5.5, 1, 5.0, 5.5, 1.7) == Approx(0.8).margin(1e-14));
  // Diagonal (1,1) from the origin towards a disk at (2, 2) of radius sqrt(2): entry at t = 1.
  CHECK(circle_link_fraction(0.0, 0.0, 5, 2.0, 2.0, std::sqrt(2.0)) == Approx(1.0).margin(1e-12));
  // Diagonal entry: disk at (1.5, 1.5), r = 1: |(t-1.5)*sqrt2| = 1 -> t = 1.5 - 1/sqrt2.
  CHECK(circle_link_fraction(0.0, 0.0, 5, 1.5, 1.5, 1.0) ==
        Approx(1.5 - 1 / std::sqrt(2.0)).margin(1e-14));
  // Misses, and links starting inside, give -1.
  CHECK(circle_link_fraction(0.0, 0.0, 2, 5.0, 0.0, 1.0) < 0);
  CHECK(circle_link_fraction(5.0, 0.0, 1, 5.0, 0.0, 1.0) < 0);
}

TEST_CASE("flat wall links: counts and q for a wall at y = 1.3", "[unit]") {
  lbm::Lattice<double> lat(8, 6);
  const Grid g = grid_of(lat, true, false);
  const Shape wall = half_plane_shape(g, 0.0, 1.3, 0.0, 1.0);
  const LinkSet ls = build_static_links(g, lat.flags(), std::span<const Shape>(&wall, 1));
  // Row 0 (centre 0.5) and row 1 (1.5)? Row 1 is fluid; row 0 solid; each row-1 cell has links
  // q = 4, 7, 8 (periodic x wraps the diagonals), all with q = 0.2.
  REQUIRE(ls.size() == 3u * 8u);
  for (const Link& l : ls.links) {
    CHECK(g.cell_y(l.cell) == 1);
    CHECK(l.delta == Approx(0.2f));
    CHECK((l.q == 4 || l.q == 7 || l.q == 8));
    CHECK(l.second_fluid);
  }
}

TEST_CASE("disk links: every link crosses the circle where delta says", "[unit]") {
  lbm::Lattice<double> lat(40, 40);
  const Grid g = grid_of(lat);
  BodyMotion m;
  m.resize(1);
  m.x[0] = 20.3;
  m.y[0] = 19.7;
  m.r[0] = 6.4;
  const LinkSet ls = build_fixed_disks(g, lat.flags(), m);
  // Independent count: pairs (fluid centre outside, neighbour centre inside).
  std::size_t expected = 0, solid = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      auto in = [&](int i, int j) {
        return std::hypot(i + 0.5 - m.x[0], j + 0.5 - m.y[0]) < m.r[0];
      };
      if (in(x, y)) { ++solid; continue; }
      for (int q = 1; q < 9; ++q) expected += in(x + lbm::kCx[q], y + lbm::kCy[q]);
    }
  CHECK(ls.size() == expected);
  std::size_t flagged = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) flagged += lat.flags()[lat.idx(x, y)] == lbm::kSolid;
  CHECK(flagged == solid);
  for (const Link& l : ls.links) {
    const double xb = g.cell_x(l.cell) + 0.5 + l.delta * lbm::kCx[l.q];
    const double yb = g.cell_y(l.cell) + 0.5 + l.delta * lbm::kCy[l.q];
    CHECK(std::hypot(xb - m.x[0], yb - m.y[0]) == Approx(m.r[0]).margin(1e-5));  // float delta
    CHECK(l.delta > 0.0f);
    CHECK(l.delta <= 1.0f);
  }
}

TEST_CASE("a disk cut by a closed domain edge is reported, links stay inside", "[unit]") {
  lbm::Lattice<double> lat(20, 20);
  const Grid g = grid_of(lat);
  BodyMotion m;
  m.resize(1);
  m.x[0] = 1.0;
  m.y[0] = 10.0;
  m.r[0] = 4.0;
  std::vector<std::string> warnings;
  const LinkSet ls = build_fixed_disks(g, lat.flags(), m, &warnings);
  CHECK(warnings.size() == 1);
  for (const Link& l : ls.links) {
    int x = g.cell_x(l.cell) + lbm::kCx[l.q], y = g.cell_y(l.cell) + lbm::kCy[l.q];
    CHECK(g.wrap(x, y));
  }
}

TEST_CASE("coupling compiled in: the bulk kernel is the same function", "[unit]") {
  // The bulk kernel is chosen from the collision parameters only; bodies are link lists.
  lbm::CollisionParams p;
  p.tau = 0.8;
  const auto before = lbm::pick_stream_collide<double>(p);
  lbm::Lattice<double> lat(32, 32);
  BodyMotion m;
  m.resize(1);
  m.x[0] = m.y[0] = 16;
  m.r[0] = 5;
  const LinkSet ls = build_fixed_disks(grid_of(lat), lat.flags(), m);
  CoupledStepper<double> stepper(WallScheme::Bouzidi);
  CHECK(ls.size() > 0);
  CHECK(lbm::pick_stream_collide<double>(p) == before);
  CHECK(stepper.wall_fill() == &fill_bouzidi<double>);
  CHECK(CoupledStepper<double>(WallScheme::Simple).wall_fill() == &fill_simple<double>);
}

TEST_CASE("sub-cycling count (Feng, Han & Owen 2007)", "[unit]") {
  CHECK(subcycles(1e-5, 4e-6) == 3);  // floor(2.5) + 1
  CHECK(subcycles(1e-5, 2e-5) == 1);
  CHECK_THROWS_AS(subcycles(1e-5, 1e-6, 2), InputError);
}
