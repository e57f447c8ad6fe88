#pragma once
// [SECTION] Summary plots of one run (paper Figs. 3-5, 7-9 and the per-stage time breakdown),
// drawn from the run's result tables with render/plot.hpp. Study plots (Figs. 10-11) are in sweep.
#include <string>
#include <utility>
#include <vector>

#include "render/plot.hpp"

namespace je::sim {
class Simulation;
}

namespace je::app {
// The figures of a finished run (after Simulation::results()), each with its file name under
// plots/. Exposed so tests can check their layout (render::figure_text) without PNGs.
std::vector<std::pair<std::string, render::Figure>> run_figures(je::sim::Simulation& sim, double frame_seconds);
void write_run_plots(const std::string& out_dir, je::sim::Simulation& sim, double frame_seconds);
}
