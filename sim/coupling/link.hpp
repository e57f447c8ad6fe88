#pragma once
// [SECTION] Link: one fluid->solid lattice link of a body boundary, and LinkSet, the sparse
// per-body list of them. The bulk kernel never sees bodies: a link fills one ghost slot before
// the fused pull kernel (Lattice<T> contract), so the kernel is identical for 0 or 5,000 disks
// and the cost of a body scales with its perimeter.
//
// Ghost slot of link (x_f, q): src_{opp q}(x_f + c_q), read by the kernel at x_f along -c_q.
// Each slot belongs to exactly one (x_f, q), so links can be filled in any order or in
// parallel without conflicts.
// Cost: 20 B per link (with padding); a disk of hydraulic radius r cells has about 2 pi r * 3
// links (e.g. 100 links, 2 KB, at r = 5).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/coupling/grid.hpp"

namespace je::coupling {

struct Link {
  std::uint32_t cell;  // fluid cell index (Lattice idx, with halo)
  std::uint8_t q;      // direction from the fluid cell into the solid
  float delta;         // q in (0,1]: fraction of the link from x_f to the wall point
  std::uint32_t body;  // owner body, index into the BodyMotion of this set
  bool second_fluid;   // x_f - c_q is a fluid cell (Bouzidi q < 1/2 branch may use it)
};

// A moving grain's link compiled for the per-step fill (MovingGrains builds them when a grain
// is (re)linked; fill_grains() in wall_fill.hpp reads them): the Bouzidi branch and its second
// source are decided once, so the per-step fill has no branch on the geometry and no index
// arithmetic (the general Link needs a division for the lever arm and two data-dependent
// branches per link).
//   kind 0: simple bounce-back (Bouzidi q < 1/2 without a fluid second node): g = f*_q(x_f)
//   kind 1: Bouzidi q >= 1/2, second source f*_qbar(x_f)
//   kind 2: Bouzidi q <  1/2, second source f*_q(x_f - c_q)
// Cost: 20 B per link, as Link.
struct GrainLink {
  std::uint32_t cell;   // fluid cell x_f (Lattice idx, with halo)
  std::uint32_t cell2;  // cell of the second source (x_f - c_q for kind 2, else x_f)
  std::uint16_t x, y;   // x_f column and row (without halo), for the lever arm
  float delta;          // q in (0,1], as Link::delta
  std::uint8_t q;       // direction from x_f into the solid
  std::uint8_t q2;      // population of the second source (q for kinds 0 and 2, opp q for 1)
  std::uint8_t kind;    // 0, 1, 2 (above)
  bool second_fluid;    // x_f - c_q is fluid (as Link; kept for links() and the tests)
};

// Links grouped by body: links of body b are links[body_begin[b], body_begin[b+1]).
struct LinkSet {
  Grid grid;
  std::vector<Link> links;
  std::vector<std::uint32_t> body_begin{0};
  // Reference pressure removed from each body's momentum exchange (wall_fill.hpp): false, the
  // lattice reference rho0 = 1 (static sets: walls, obstacles; keeps the momentum balance of a
  // closed box exact); true, the body's own mean wall density (moving grains: a grain partly
  // dry, against a wall or another grain, feels no force from a uniform pressure level).
  bool local_reference = false;

  std::size_t n_bodies() const { return body_begin.size() - 1; }
  std::size_t size() const { return links.size(); }
  std::size_t count(std::size_t body) const { return body_begin[body + 1] - body_begin[body]; }
  std::size_t bytes_allocated() const {
    return links.capacity() * sizeof(Link) + body_begin.capacity() * sizeof(std::uint32_t);
  }
};

}  // namespace je::coupling
