// How the viscosity reaches a fixed bed under the reduced critical-velocity jet
// (assets/scenes/critical_velocity_fixed.toml; docs/paper_comparison.md, "Why the viscosity
// trend"): at one inlet velocity a higher viscosity slows the laminar jet on its way down, and
// the load on the top surface grains follows the stagnation pressure it brings.
// Reference: Bickley's laminar plane jet, u_m = 0.4543 (K^2 / (nu x))^(1/3) (docs/references.md):
// at the same momentum flux and distance, u_m(5e-5) / u_m(4e-5) = (4/5)^(1/3) = 0.928.
// Tolerance 2.5 %: the sample lies 4.3 nozzle widths below the nozzle, not in the far field where
// the similarity solution holds (measured 0.918-0.937 over inlet velocities 0.36-0.48 m/s).
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/io/json.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {
struct Load {
  double u_half = 0, top3 = 0, p_peak = 0;
};

Load fixed_bed(const char* nu) {
  auto spec = scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/critical_velocity_fixed.toml",
                                {std::string("fluid.viscosity=") + nu});
  sim::Simulation s(spec);
  while (!s.finished()) s.step();
  s.check_health();
  const io::Json r = s.results();
  Load l;
  l.top3 = r["fixed_bed"]["top3_grain_force_N_per_m"].get<double>();
  l.p_peak = r["fixed_bed"]["peak_pressure_Pa"].get<double>();
  const auto tables = s.result_tables();
  const io::CsvTable& c = tables.at("impinging_centreline");
  const auto h = c.column("h_over_H"), u = c.column("u_m_per_s");
  double best = 1e9;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (std::abs(h[i] - 0.5) < best) {
      best = std::abs(h[i] - 0.5);
      l.u_half = u[i];
    }
  return l;
}
}  // namespace

TEST_CASE("fixed bed under the reduced jet: a higher viscosity lowers the load through the laminar jet's decay",
          "[validation][slow]") {
  const Load lo = fixed_bed("4e-5"), hi = fixed_bed("5e-5");
  INFO("u(H/2) " << lo.u_half << " -> " << hi.u_half << " m/s; top-3 load " << lo.top3 << " -> " << hi.top3
                 << " N/m; peak pressure " << lo.p_peak << " -> " << hi.p_peak << " Pa");
  REQUIRE(lo.u_half > 0.1);
  // the jet: Bickley's nu^(-1/3) at the same distance from the nozzle
  CHECK(hi.u_half / lo.u_half == Approx(std::cbrt(4.0 / 5.0)).epsilon(0.025));
  // the load falls with it, by more than the centreline velocity (0.81 measured at 0.40 m/s) ...
  CHECK(hi.top3 / lo.top3 < 0.9);
  // ... and follows the stagnation pressure: load per peak pressure the same within 5 %
  CHECK((hi.top3 / hi.p_peak) / (lo.top3 / lo.p_peak) == Approx(1.0).epsilon(0.05));
}
