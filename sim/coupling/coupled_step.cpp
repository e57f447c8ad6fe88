#include "sim/coupling/coupled_step.hpp"

#include <cmath>
#include <string>

#include "sim/core/core.hpp"

namespace je::coupling {

int subcycles(double dt_lbm, double dt_critical, int cap) {
  if (!(dt_lbm > 0) || !(dt_critical > 0))
    throw DomainError("coupling", "time_step", "sub-cycling needs positive LBM and DEM time steps");
  const int n = int(std::floor(dt_lbm / dt_critical)) + 1;
  if (cap <= 0 || n <= cap) return n;
  if (dt_lbm / cap < dt_critical) return cap;
  throw DomainError("coupling", "max_subcycles",
                   "the DEM needs " + std::to_string(n) + " sub-steps per LBM step (dt_LB = " +
                       std::to_string(dt_lbm) + " s, critical DEM step " +
                       std::to_string(dt_critical) + " s) but the cap is " +
                       std::to_string(cap) + "; raise the cap, raise lattice_speed or soften k_n");
}

}  // namespace je::coupling
