// The paper bed's grain fill and bulk kernel measured side by side (bench_fill.hpp).
#include "app/bench_fill.hpp"

#include <omp.h>

#include <algorithm>
#include <string>

#include "sim/coupling/coupled_step.hpp"
#include "sim/dem/bed_io.hpp"
#include "sim/lbm/boundary.hpp"
#include "sim/lbm/fields.hpp"

namespace je::app {

FillSplit measure_fill_split(double seconds) {
  // The paper scene's lattice and bed (erosion_onset_paper.toml: dx = 2.3e-4 m, 1144 x 661).
  constexpr double kDx = 2.3e-4, kHydraulic = 0.8;
  const int nx = 1144, ny = 661;
  const dem::Bed bed = dem::read_bed(std::string(JE_SOURCE_DIR) + "/assets/beds/bed_paper.bed");
  const std::size_t n = bed.disks.size();
  coupling::BodyMotion m;
  m.resize(n);
  for (std::size_t b = 0; b < n; ++b) {  // small, varied wall velocities (values do not matter)
    m.x[b] = bed.disks.x[b] / kDx;
    m.y[b] = bed.disks.y[b] / kDx;
    m.r[b] = kHydraulic * bed.disks.r[b] / kDx;
    m.ux[b] = 1e-4 * double(b % 7);
    m.uy[b] = -1e-4;
    m.omega[b] = 1e-5 * double(b % 3);
  }
  lbm::Lattice<double> lat(nx, ny);
  lbm::DomainBoundary<double> domain;
  domain.build(nx, ny, lbm::SideSpec{}, {}, lat.flags());
  lbm::init_equilibrium(lat, 1.0, 0.01, 0.002);
  lbm::CollisionParams p;
  p.model = lbm::Collision::Mrt;
  p.tau = 0.55;
  const auto kernel = lbm::pick_stream_collide<double>(p);
  const auto rows = lbm::pick_stream_collide_rows<double>(p);
  coupling::MovingGrains<double> grains(coupling::grid_of(lat), coupling::MovingGrainsOptions{});
  grains.initialise(lat, m);
  coupling::CoupledStepper<double> st(coupling::WallScheme::Bouzidi);
  coupling::BodyForces f;
  f.resize(n);
  domain.apply(lat, {});
  // src is never swapped in, so every call reads the same populations (the fill writes only
  // ghost slots, the kernel only dst): repeatable work.
  double best[4] = {1e300, 1e300, 1e300, 1e300};
  const double t_end = omp_get_wtime() + std::max(seconds, 0.5);
  int blocks = 0;
  while (blocks < 3 || omp_get_wtime() < t_end) {
    for (int v = 0; v < 4; ++v) {
      const double t0 = omp_get_wtime();
      if (v == 0) kernel(lat, p);
      if (v == 1) st.links(lat, grains, m, f);
      if (v == 2) {
        st.links(lat, grains, m, f);
        kernel(lat, p);
      }
      if (v == 3) st.links_and_stream(lat, grains, m, f, rows, p);
      best[v] = std::min(best[v], omp_get_wtime() - t0);
    }
    ++blocks;
  }
  FillSplit s;
  s.kernel_ms = best[0] * 1e3;
  s.fill_ms = best[1] * 1e3;
  s.plain_ms = best[2] * 1e3;
  s.fused_ms = best[3] * 1e3;
  s.links = grains.n_links();
  s.grains = n;
  s.nx = nx;
  s.ny = ny;
  return s;
}

}  // namespace je::app
