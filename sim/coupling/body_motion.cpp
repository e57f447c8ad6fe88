#include "sim/coupling/body_motion.hpp"

#include <algorithm>

#include "sim/core/core.hpp"

namespace je::coupling {

void BodyMotion::resize(std::size_t n) {
  for (auto* v : {&x, &y, &ux, &uy, &omega, &r}) v->assign(n, 0.0);
}

void BodyMotion::assign(const DiskView& d, const LatticeScale& s, double hydraulic_factor) {
  resize(d.n);
  for (std::size_t i = 0; i < d.n; ++i) {
    x[i] = s.to_lattice_length(d.x[i]);
    y[i] = s.to_lattice_length(d.y[i]);
    r[i] = s.to_lattice_length(d.r[i] * hydraulic_factor);
    if (d.vx) {
      ux[i] = s.to_lattice_velocity(d.vx[i]);
      uy[i] = s.to_lattice_velocity(d.vy[i]);
    }
    if (d.omega) omega[i] = s.to_lattice_angular_velocity(d.omega[i]);
  }
}

std::size_t BodyMotion::bytes_allocated() const {
  std::size_t b = 0;
  for (auto* v : {&x, &y, &ux, &uy, &omega, &r}) b += v->capacity() * sizeof(double);
  return b;
}

void BodyForces::resize(std::size_t n) {
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  tz.assign(n, 0.0);
}

void BodyForces::zero() {
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  std::fill(tz.begin(), tz.end(), 0.0);
}

void BodyForces::write_si(DiskLoads loads, const LatticeScale& s) const {
  ensure(loads.n == size(), "BodyForces::write_si: DiskLoads size differs from body count");
  for (std::size_t i = 0; i < size(); ++i) {
    loads.fx[i] = s.force_si(fx[i]);
    loads.fy[i] = s.force_si(fy[i]);
    loads.tz[i] = s.torque_si(tz[i]);
  }
}

std::size_t BodyForces::bytes_allocated() const {
  return (fx.capacity() + fy.capacity() + tz.capacity()) * sizeof(double);
}

}  // namespace je::coupling
