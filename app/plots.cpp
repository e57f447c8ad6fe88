#include "app/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/plot.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::app {

namespace {
using render::Figure;
using render::Plot;
using render::PlotSeries;

PlotSeries line(std::string name, std::vector<double> x, std::vector<double> y, std::uint32_t rgb,
                PlotSeries::Style st = PlotSeries::Line, PlotSeries::Marker m = PlotSeries::Circle) {
  PlotSeries s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  s.rgb = rgb;
  s.style = st;
  s.marker = m;
  return s;
}

// keep finite pairs only (log axes and NaN gaps)
PlotSeries finite(PlotSeries s, bool positive = false) {
  PlotSeries o = s;
  o.x.clear();
  o.y.clear();
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!positive || (s.x[i] > 0 && s.y[i] > 0))) {
      o.x.push_back(s.x[i]);
      o.y.push_back(s.y[i]);
    }
  return o;
}
}  // namespace

std::vector<std::pair<std::string, render::Figure>> run_figures(sim::Simulation& sim, double frame_seconds) {
  std::vector<std::pair<std::string, render::Figure>> figs;
  auto tables = sim.result_tables();
  const auto& spec = sim.spec();
  // ---- per-stage time breakdown (any run): horizontal bars, the stage names legible ----
  {
    Plot p;
    p.title = "Wall time per stage: " + spec.name;
    p.xlabel = "wall time (s)";
    p.horizontal = true;
    PlotSeries bars;
    bars.style = PlotSeries::Bars;
    bars.rgb = 0x4c72b0;
    int k = 0;
    for (auto& st : sim.plan().stages()) {
      p.categories.push_back(st.name);
      bars.x.push_back(k++);
      bars.y.push_back(st.seconds);
    }
    p.categories.push_back("output.frames");
    bars.x.push_back(k);
    bars.y.push_back(frame_seconds);
    p.series.push_back(bars);
    p.legend = false;
    Figure f;
    f.panels.push_back(p);
    f.w = 1000;
    f.h = std::max(300, 110 + 30 * int(p.categories.size()));
    figs.emplace_back("time_breakdown.png", f);
  }
  // ---- free jet: Figs. 3, 4, 5 ----
  if (tables.count("centreline") && tables.count("profiles")) {
    auto& c = tables.at("centreline");
    Plot p;
    p.title = "Free jet centreline velocity (paper Fig. 3)";
    p.xlabel = "distance from the nozzle h (m)";
    p.ylabel = "centreline velocity u_m (m/s)";
    p.logx = p.logy = true;
    p.series.push_back(finite(line("simulation", c.column("h_m"), c.column("u_m_m_per_s"), 0x000000), true));
    p.series.push_back(finite(line("2D uniform, eq. (3)", c.column("h_m"), c.column("u_eq3_m_per_s"), 0x2ca02c,
                                   PlotSeries::Markers, PlotSeries::Triangle), true));
    p.series.push_back(finite(line("2D Poiseuille, eq. (2)", c.column("h_m"), c.column("u_eq2_m_per_s"), 0x1f77b4,
                                   PlotSeries::Markers, PlotSeries::Square), true));
    p.series.push_back(finite(line("3D round, eq. (4)", c.column("h_m"), c.column("u_eq4_m_per_s"), 0xd62728,
                                   PlotSeries::Markers, PlotSeries::Circle), true));
    // The far-field laws diverge near h = -lambda (the virtual origin): the axis ends at twice
    // the largest simulated u_m so the near field does not squash the comparison.
    double umax = 0;
    for (double u : p.series[0].y) umax = std::max(umax, u);
    if (umax > 0) p.ymax = 2 * umax;
    // thin the marker series for legibility
    for (std::size_t k = 1; k < p.series.size(); ++k) {
      auto& s = p.series[k];
      PlotSeries t = s;
      t.x.clear();
      t.y.clear();
      for (std::size_t i = 0; i < s.x.size(); i += std::max<std::size_t>(1, s.x.size() / 25)) {
        t.x.push_back(s.x[i]);
        t.y.push_back(s.y[i]);
      }
      s = t;
    }
    Figure f;
    f.panels.push_back(p);
    figs.emplace_back("free_jet_centreline.png", f);

    auto& pr = tables.at("profiles");
    Plot q;
    q.title = "Free jet velocity profiles at several heights (paper Fig. 4)";
    q.xlabel = "distance from the jet axis x - x_axis (m)";
    q.ylabel = "velocity magnitude (m/s)";
    const std::uint32_t colours[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2};
    int k = 0;
    for (auto& col : pr.columns())
      if (col != "x_minus_axis_m") {
        std::string label = col.substr(7);  // "h_0.01_m_m_per_s"
        label = "h = " + label.substr(0, label.find("_m_m_per_s")) + " m";
        q.series.push_back(line(label, pr.column("x_minus_axis_m"), pr.column(col), colours[k++ % 7]));
      }
    Figure g;
    g.panels.push_back(q);
    figs.emplace_back("free_jet_profiles.png", g);
  }
  if (tables.count("collapse")) {
    auto& c = tables.at("collapse");
    Plot p;
    p.title = "Normalised profiles collapse onto sech\u00b2 (paper Fig. 5)";
    p.xlabel = "y / b_u (-)";
    p.ylabel = "u / u_m (-)";
    // Every height's profile is one point per cell across it (61,000 points at the free_jet.toml
    // resolution). Drawn as markers that many cost ~280 MB of ImGui vertex buffers for a cloud no
    // eye resolves; the plot shows every k-th point (at most kMaxMarkers), the CSV keeps them all.
    constexpr std::size_t kMaxMarkers = 3000;
    const auto& ce = c.column("y_over_b_half");
    const auto& cu = c.column("u_over_u_m");
    const std::size_t stride = std::max<std::size_t>(1, (ce.size() + kMaxMarkers - 1) / kMaxMarkers);
    std::vector<double> se, su;
    for (std::size_t i = 0; i < ce.size(); i += stride) {
      se.push_back(ce[i]);
      su.push_back(cu[i]);
    }
    const std::string label = stride == 1 ? std::string("simulation (all heights)")
                                          : "simulation (all heights, 1 in " + std::to_string(stride) + " of " +
                                                std::to_string(ce.size()) + " points)";
    p.series.push_back(line(label, se, su, 0x1f77b4, PlotSeries::Markers, PlotSeries::Circle));
    std::vector<double> ex, ey;
    for (double e = -3; e <= 3.0001; e += 0.05) {
      ex.push_back(e);
      double ch = std::cosh(0.8814 * e);
      ey.push_back(1 / (ch * ch));
    }
    p.series.push_back(line("Bickley sech\u00b2(0.8814 y/b_u)", ex, ey, 0xd62728));
    Figure f;
    f.panels.push_back(p);
    figs.emplace_back("free_jet_collapse.png", f);
  }
  // ---- jet on a fixed bed: Figs. 7, 8, 9 ----
  if (tables.count("impinging_centreline")) {
    auto& c = tables.at("impinging_centreline");
    Plot p;
    p.title = "Impinging jet centreline velocity (paper Fig. 7)";
    p.xlabel = "h / H (-)";
    p.ylabel = "centreline velocity (m/s)";
    p.series.push_back(finite(line("simulation", c.column("h_over_H"), c.column("u_m_per_s"), 0x000000)));
    p.series.push_back(finite(line("Beltaos & Rajaratnam, eq. (6)", c.column("h_over_H"), c.column("u_eq6_m_per_s"),
                                   0x000000, PlotSeries::Markers, PlotSeries::Cross)));
    Figure f;
    f.panels.push_back(p);
    figs.emplace_back("impinging_centreline.png", f);
  }
  if (tables.count("surface_profiles")) {
    auto& sp = tables.at("surface_profiles");
    auto xs = sp.column("x_over_H");
    auto panel = [&](const char* title, const char* ylabel, const char* col, std::uint32_t rgb, PlotSeries::Style st) {
      Plot p;
      p.title = title;
      p.xlabel = "x / H (-)";
      p.ylabel = ylabel;
      p.series.push_back(finite(line(ylabel, xs, sp.column(col), rgb, st, PlotSeries::Circle)));
      p.vlines = {-1, 1};
      p.xmin = -2;
      p.xmax = 2;
      p.legend = false;
      return p;
    };
    Plot top = panel("Fluid velocity just above the granular surface (paper Fig. 8)", "speed (m/s)", "speed_m_per_s",
                     0x000000, PlotSeries::Line);
    Plot mid = panel("Pressure (relative to the mean)", "pressure (Pa)", "pressure_Pa", 0xd62728, PlotSeries::Dashed);
    Plot she = panel("Shear stress", "shear stress (Pa)", "shear_stress_Pa", 0x1f77b4, PlotSeries::Line);
    Plot bottom;
    bottom.title = "Surface elevation; prominent grains in (-H, H) circled";
    bottom.xlabel = "x / H (-)";
    bottom.ylabel = "surface elevation (m)";
    bottom.xmin = -2;
    bottom.xmax = 2;
    if (tables.count("surface_elevation_fixed")) {
      auto& se = tables.at("surface_elevation_fixed");
      bottom.series.push_back(finite(line("surface", se.column("x_over_H"), se.column("surface_elevation_m"), 0x555555)));
    }
    if (tables.count("surface_grains_fixed")) {
      auto& sg = tables.at("surface_grains_fixed");
      auto gx = sg.column("x_m"), top_m = sg.column("top_m"), prom = sg.column("prominent");
      const double H = spec.analysis.jet_height > 0 ? spec.analysis.jet_height : spec.ly;
      const double axis = spec.inlets.empty() ? spec.lx / 2 : spec.inlets[0].center;
      for (std::size_t i = 0; i < gx.size(); ++i)
        if (prom[i] > 0.5) bottom.circles.push_back({(gx[i] - axis) / H, top_m[i]});
    }
    bottom.vlines = {-1, 1};
    Figure f;
    f.panels = {top, mid, she, bottom};
    f.h = 1400;
    figs.emplace_back("surface_profiles.png", f);
  }
  if (tables.count("grain_hot_spots")) {
    // one quantity per panel (three units): pressure gradient, shear stress, hydraulic force
    auto& g = tables.at("grain_hot_spots");
    auto panel = [&](std::string title, std::string ylabel, const char* col, std::uint32_t rgb, PlotSeries::Marker m) {
      Plot p;
      p.title = std::move(title);
      p.xlabel = "x / H (-)";
      p.ylabel = ylabel;
      p.series.push_back(finite(line(ylabel, g.column("x_over_H"), g.column(col), rgb, PlotSeries::Markers, m)));
      p.xmin = -2;
      p.xmax = 2;
      p.vlines = {-1, 1};
      p.legend = false;
      return p;
    };
    Figure f;
    f.panels = {panel("Largest pressure gradient around each surface grain (paper Fig. 9)", "pressure gradient (Pa/m)",
                      "max_pressure_gradient_Pa_per_m", 0xd62728, PlotSeries::Square),
                panel("Largest shear stress around each surface grain", "shear stress (Pa)", "max_shear_stress_Pa",
                      0x000000, PlotSeries::Cross),
                panel("Hydraulic force on each surface grain (momentum exchange)", "force (N/m)",
                      "hydraulic_force_N_per_m", 0x1f77b4, PlotSeries::Diamond)};
    f.h = 1200;
    figs.emplace_back("grain_hot_spots.png", f);
  }
  // ---- grains: energy and overlap ----
  auto series = sim.series();
  if (series.count("energy")) {
    auto& e = series.at("energy");
    Plot p;
    p.title = "Kinetic energy of the grains";
    p.xlabel = "time t (s)";
    p.ylabel = "kinetic energy (J/m)";
    // markers: the samples are the output cadence (output.every), the line only joins them
    p.series.push_back(finite(line("kinetic energy of all grains", e.column("t_s"), e.column("kinetic_energy_J_per_m"),
                                   0x1f77b4, PlotSeries::LineMarkers, PlotSeries::Circle)));
    double t_onset = NAN, id = NAN;
    for (auto& [k, v] : sim.scalars()) {
      if (k == "onset.time_s") t_onset = v;
      if (k == "onset.grain_id") id = v;
    }
    if (std::isfinite(t_onset) && !p.series[0].y.empty()) {
      double lo = INFINITY, hi = -INFINITY;
      for (double y : p.series[0].y) { lo = std::min(lo, y); hi = std::max(hi, y); }
      char b[128];
      std::snprintf(b, sizeof b, "onset: grain %.0f moved first, t = %.3f s", id, t_onset);
      PlotSeries m = line(b, {t_onset, t_onset}, {lo, hi}, 0xd62728, PlotSeries::Dashed);
      p.series.push_back(m);
    }
    Figure f;
    f.panels.push_back(p);
    figs.emplace_back("grain_energy.png", f);
  }
  return figs;
}

void write_run_plots(const std::string& out, sim::Simulation& sim, double frame_seconds) {
  for (auto& [name, fig] : run_figures(sim, frame_seconds)) render::save_figure(fig, out + "/plots/" + name);
}

}  // namespace je::app
