#pragma once
// LatticeScale: the one conversion between SI (scene files, outputs) and lattice units
// (dx = dt = 1, rho0 = 1) used inside the LBM kernels and the coupling.
// 2D convention: every quantity is per unit depth (1 m out of plane).
//   time: dt = dx / lattice_speed; velocity u_lu = u dt/dx; viscosity nu_lu = nu dt/dx^2
//   force per unit depth F = F_lu rho0 dx^3/dt^2 (N/m); torque T = T_lu rho0 dx^4/dt^2 (N)
//   pressure p - p0 = rho0 (dx/dt)^2 (rho_lu - 1)/3 (Pa); stress likewise rho0 (dx/dt)^2
namespace je {

struct LatticeScale {
  double dx = 1;    // m
  double dt = 1;    // s
  double rho0 = 1;  // kg/m^3

  double to_lattice_length(double l) const { return l / dx; }
  double to_lattice_velocity(double u) const { return u * dt / dx; }
  double to_lattice_viscosity(double nu) const { return nu * dt / (dx * dx); }
  double to_lattice_angular_velocity(double w) const { return w * dt; }
  double to_lattice_acceleration(double a) const { return a * dt * dt / dx; }
  double velocity_si(double u_lu) const { return u_lu * dx / dt; }
  double length_si(double l_lu) const { return l_lu * dx; }
  double force_si(double f_lu) const { return f_lu * rho0 * dx * dx * dx / (dt * dt); }
  double torque_si(double t_lu) const { return t_lu * rho0 * dx * dx * dx * dx / (dt * dt); }
  double stress_si(double s_lu) const { return s_lu * rho0 * dx * dx / (dt * dt); }
  double pressure_si(double rho_lu) const { return stress_si((rho_lu - 1.0) / 3.0); }
  double time_si(double steps) const { return steps * dt; }
};

}  // namespace je
