#pragma once
// [SECTION] Summary plots of one run (paper Figs. 3-5, 7-9 and the per-stage time breakdown),
// drawn from the run's result tables with render/plot.hpp. Study plots (Figs. 10-11) are in sweep.
#include <string>

namespace je::sim {
class Simulation;
}

namespace je::app {
void write_run_plots(const std::string& out_dir, je::sim::Simulation& sim, double frame_seconds);
}
