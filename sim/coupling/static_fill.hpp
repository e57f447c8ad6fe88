#pragma once
// [SECTION] StaticFill: the wall fill of a set of bodies AT REST (fixed obstacles, fixed beds),
// compiled once into flat per-direction streams; the momentum exchange on request only.
//
// Same physics as wall_fill.hpp with u_w = 0 (Bouzidi, Firdaouss & Lallemand 2001; simple
// half-way bounce-back), but decided once (decide once, run many):
//   * the links are regrouped by direction q and by branch, each group sorted by cell, so a
//     group reads two fixed population arrays at increasing addresses and writes one:
//       K2 (Bouzidi, q < 1/2, x_f - c_q fluid): g = a f*_q(x_f) + b f*_q(x_f - c_q),  a = 2q, b = 1 - 2q
//       K1 (Bouzidi, q >= 1/2):                 g = a f*_q(x_f) + b f*_qbar(x_f),     a = 1/(2q), b = (2q-1)/(2q)
//       K0 (simple, or no second fluid node):   g = f*_q(x_f)
//     into the ghost slot f_qbar(x_f + c_q). Per link: one 4-byte index and two coefficients of
//     T, 2 loads and 1 store of T, no division, no branch, no wall-velocity term.
//   * the momentum exchange (Wen et al. 2014, wall_fill.hpp; with u_w = 0 it is Ladd's sum
//     c_q (f*_q + g) less the reference share 2 w_q rho0 c_q) is not computed in the step:
//     nothing reads the force on a fixed disk between outputs. forces() evaluates it on request
//     from the current post-collision populations, with the same coefficients as fill(), WITHOUT
//     writing (so asking for forces changes no bit of the run). Between steps it equals the force
//     that the next step's fill exchanges.
// Measured (jeterosion bench --only coupled, paper fixed bed 2494 disks): see README, Benchmarks.
// Determinism: fill() writes disjoint ghost slots and reads only fluid populations (never a
// ghost slot), so its result is independent of thread count and order; forces() is one serial
// pass in a fixed order.
// Cost: (4 + 2 sizeof(T)) B per link; forces() ~ a fill plus the body scatter, at output cadence.
#include <cstdint>
#include <vector>

#include "sim/coupling/body_motion.hpp"
#include "sim/coupling/link.hpp"
#include "sim/coupling/wall_fill.hpp"
#include "sim/lbm/lattice.hpp"

namespace je::coupling {

template <class T>
class StaticFill {
 public:
  StaticFill() = default;
  // `motion` must be at rest (fixed bodies); positions give the torque arms.
  StaticFill(const LinkSet& links, const BodyMotion& motion, WallScheme scheme);

  void fill(lbm::Lattice<T>& lat) const;
  // Momentum exchange per body (lattice units), overwriting out (resized to the body count).
  void forces(const lbm::Lattice<T>& lat, BodyForces& out) const;

  std::size_t size() const { return cell_.size(); }
  std::size_t bytes_allocated() const;

 private:
  struct Group {
    std::uint8_t q, kind;  // kind 0: K0, 1: K1, 2: K2
    std::uint32_t begin, end;
  };
  std::vector<Group> groups_;
  std::vector<std::uint32_t> cell_;
  std::vector<T> a_, b_;
  // for forces(): owner body and torque arm of the wall point, in the same order as cell_
  std::vector<std::uint32_t> body_;
  std::vector<double> rx_, ry_;
  std::size_t n_bodies_ = 0;
  long off_[lbm::kQ] = {};
  int nx_ = 0, ny_ = 0;
};

}  // namespace je::coupling
