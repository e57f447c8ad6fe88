// Analysis: series at output cadence, the surface, onset and the end-of-run results, written as
// tables + JSON (the flow analyses: analysis_flow.cpp).
#include "sim/simulation/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/dem/disks.hpp"
#include "sim/dem/surface.hpp"
#include "sim/probe/first_motion.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::sim {

namespace {
// Mean diameter (m) of disks of radii r (0 for none).
double mean_diameter(const std::vector<double>& r) {
  double d = 0;
  for (double ri : r) d += 2 * ri;
  return r.empty() ? 0.0 : d / double(r.size());
}
}  // namespace

using scene::Effect;

Analysis::Analysis(const scene::SceneSpec& s, const units::Preflight& p, const DiskSet& fixed,
                   const std::vector<double>& settled_x, const std::vector<double>& settled_y,
                   const std::vector<double>& grain_r)
    : s_(s), p_(p), fx_(fixed.x), fy_(fixed.y), fr_(fixed.r), sx_(settled_x), sy_(settled_y), sr_(grain_r) {
  auto want = [&](const char* n) {
    return std::find(s.output.series.begin(), s.output.series.end(), n) != s.output.series.end();
  };
  if (s.has(Effect::Fluid) && (want("inlet") || want("mass")))
    series_.emplace("inlet", io::CsvTable({"t_s", "inlet_peak_velocity_m_per_s", "inflow_kg_per_m_s",
                                            "outflow_kg_per_m_s", "fluid_mass_lattice"}));
  if (s.has(Effect::Grains) && (want("energy") || want("grains")))
    series_.emplace("energy", io::CsvTable({"t_s", "kinetic_energy_J_per_m", "max_overlap_over_radius"}));
  if (s.has(Effect::Grains) && want("trajectories")) {
    series_.emplace("trajectories", io::CsvTable({"t_s", "id", "x_m", "y_m", "vx_m_per_s", "vy_m_per_s",
                                                  "omega_rad_per_s"}));
    track_ = s.output.track;
    if (track_.empty() && sr_.size() <= 20)
      for (std::uint32_t i = 0; i < sr_.size(); ++i) track_.push_back(i);
  }
  if (s.has(Effect::Obstacles) && want("grains"))
    series_.emplace("fixed_forces", io::CsvTable({"t_s", "total_fx_N_per_m", "total_fy_N_per_m"}));

  const double H = s.analysis.jet_height > 0 ? s.analysis.jet_height : s.ly;
  const double axis = s.inlets.empty() ? s.lx / 2 : s.inlets[0].center;
  // surface of the (fixed) bed and its prominent grains, once
  if (!fx_.empty()) {
    io::Json dummy;
    surface(fx_, fy_, fr_, prominent_fixed_, dummy, "fixed");
    surface_fixed_ = surface_ids_;
  }
  if (s.has(Effect::Grains) && !sx_.empty()) {
    io::Json dummy;
    surface(sx_, sy_, sr_, prominent_grains_, dummy, "grains");
    surface_grains_ = surface_ids_;
    // Candidates for first motion: the grains exposed to the fluid (surface grains), unless
    // onset.candidates = "all". Erosion starts at the surface; a deep grain shifting by 0.1 D is
    // compaction or creep of the regularised contacts, not erosion.
    // Grains within onset.edge_margin (default one mean diameter) of the left or right side
    // are left out too: there the bed is cut by the domain (a side wall the soil of the test
    // does not have, or an open side whose outflow runs through the edge pores), and such
    // grains were measured to move first for reasons of the truncation (x/H ~ +-1.3 in the
    // reduced scenes).
    cand_.clear();
    std::vector<std::size_t> pool;
    if (s.onset.candidates == "all")
      for (std::size_t i = 0; i < sx_.size(); ++i) pool.push_back(i);
    else
      pool = surface_ids_;
    edge_margin_ = s.onset.edge_margin >= 0 ? s.onset.edge_margin : mean_diameter(sr_);
    const bool px = s.sides[0] == scene::SideKind::Periodic;
    for (auto i : pool)
      if (px || (sx_[i] >= edge_margin_ && sx_[i] <= s.lx - edge_margin_)) cand_.push_back(i);
    std::vector<double> cx, cy, d;
    for (auto i : cand_) {
      cx.push_back(sx_[i]);
      cy.push_back(sy_[i]);
      d.push_back(2 * sr_[i]);
    }
    cx_.resize(cand_.size());
    cy_.resize(cand_.size());
    onset_ = std::make_unique<probe::FirstMotionDetector>(cx, cy, d, s.onset.threshold, axis, H,
                                                          std::size_t(s.onset.record));
    onset_check_every_ = 1e-3;  // s between displacement checks (persistence: 3 checks)
  }
}

Analysis::~Analysis() = default;

void Analysis::sample(const SeriesSample& m) {
  if (auto it = series_.find("inlet"); it != series_.end())
    it->second.row({m.t, m.inlet_velocity, m.inflow, m.outflow, m.mass});
  if (auto it = series_.find("energy"); it != series_.end())
    it->second.row({m.t, m.kinetic_energy, m.max_overlap});
  if (auto it = series_.find("trajectories"); it != series_.end() && m.disks)
    for (auto id : track_)
      if (id < m.disks->size())
        it->second.row({m.t, double(id), m.disks->x[id], m.disks->y[id], m.disks->vx[id], m.disks->vy[id],
                        m.disks->omega[id]});
  if (auto it = series_.find("fixed_forces"); it != series_.end() && m.fixed_fx) {
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < m.fixed_fx->size(); ++i) {
      sx += (*m.fixed_fx)[i];
      sy += (*m.fixed_fy)[i];
    }
    it->second.row({m.t, sx, sy});
  }
}

bool Analysis::update_onset(double t, const double* x, const double* y, double inlet_velocity) {
  if (!onset_ || t - last_onset_check_ < onset_check_every_) return false;
  last_onset_check_ = t;
  std::size_t before = onset_->movers().size();
  for (std::size_t k = 0; k < cand_.size(); ++k) {
    cx_[k] = x[cand_[k]];
    cy_[k] = y[cand_[k]];
  }
  onset_->update(t, cx_.data(), cy_.data(), inlet_velocity);
  const bool first = before == 0 && !onset_->movers().empty();
  if (first) record_leading_candidates(t);
  return first;
}

// ---------------------------------------------------------------------------------------
// [SECTION] Onset margin: which grain moves first can be a near-tie between neighbouring
// prominent grains (the answer then flips with the resolution). At the check that records the
// first mover, every candidate's progress towards the threshold, displacement / (threshold D),
// is taken; the leading ones are kept. A runner-up at 0.9 means a near-tie, at 0.1 a clear
// first mover. Cost: O(candidates) once per run.
// ---------------------------------------------------------------------------------------
void Analysis::record_leading_candidates(double t) {
  leading_.clear();
  leading_time_ = t;
  std::vector<std::pair<double, std::size_t>> p;
  for (std::size_t k = 0; k < cand_.size(); ++k) p.emplace_back(progress_of(k), k);
  const std::size_t keep = std::min<std::size_t>(kLeadingCandidates, p.size());
  std::partial_sort(p.begin(), p.begin() + keep, p.end(), [](auto& a, auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (std::size_t r = 0; r < keep; ++r) leading_.push_back(p[r]);
}

double Analysis::progress_of(std::size_t k) const {
  const std::size_t i = cand_[k];
  return std::hypot(cx_[k] - sx_[i], cy_[k] - sy_[i]) / (s_.onset.threshold * 2 * sr_[i]);
}

Analysis::Leader Analysis::onset_leader() const {
  Leader best;
  if (!onset_ || last_onset_check_ < 0) return best;
  for (std::size_t k = 0; k < cand_.size(); ++k)
    if (const double p = progress_of(k); p > best.progress) best = {p, cand_[k]};  // first of equals wins
  return best;
}

std::vector<std::size_t> Analysis::mover_ids() const {
  std::vector<std::size_t> v;
  if (onset_)
    for (auto& m : onset_->movers()) v.push_back(cand_[m.id]);
  return v;
}

std::vector<double> Analysis::mover_times() const {
  std::vector<double> v;
  if (onset_)
    for (auto& m : onset_->movers()) v.push_back(m.t);
  return v;
}

SurfaceResult find_surface(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                           double x_end, double mean_diameter, double prominence_fraction, double axis_x,
                           double half_range) {
  DiskView v;
  v.n = x.size();
  v.x = x.data();
  v.y = y.data();
  v.r = r.data();
  dem::SurfaceSpec sp;
  sp.x_begin = 0;
  sp.x_end = x_end;
  sp.mean_diameter = mean_diameter;
  sp.prominence_fraction = prominence_fraction;
  sp.axis_x = axis_x;
  sp.half_range = half_range;
  SurfaceResult out;
  if (v.n == 0) return out;
  auto s = dem::detect_surface(v, sp);
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.xs.size(); ++i) {
    double e = std::isfinite(s.elevation[i]) ? s.elevation[i] : std::nan("");
    out.profile_x.push_back(s.xs[i]);
    out.profile_y.push_back(e);
    if (std::isfinite(e)) { sum += e; ++n; }
  }
  out.mean_elevation = n ? sum / n : 0;
  for (auto& g : s.grains) {
    out.surface_ids.push_back(g.id);
    out.prominence.push_back(g.prominence);
  }
  for (auto& g : s.prominent) out.prominent.push_back(g.id);
  return out;
}

// Surface grains, elevation profile and prominent grains (dem/surface.hpp), written as tables.
void Analysis::surface(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                       std::vector<std::size_t>& prominent, io::Json& out, const char* what) {
  const double H = s_.analysis.jet_height > 0 ? s_.analysis.jet_height : s_.ly;
  const double axis = s_.inlets.empty() ? s_.lx / 2 : s_.inlets[0].center;
  auto surf = find_surface(x, y, r, s_.lx, mean_diameter(r), s_.analysis.prominence, axis, H);
  prominent = surf.prominent;
  surface_ids_ = surf.surface_ids;
  surface_x_ = surf.profile_x;
  surface_top_ = surf.profile_y;
  io::CsvTable prof({"x_m", "x_over_H", "surface_elevation_m"});
  for (std::size_t i = 0; i < surf.profile_x.size(); ++i)
    prof.row({surf.profile_x[i], (surf.profile_x[i] - axis) / H, surf.profile_y[i]});
  tables_.insert_or_assign(std::string("surface_elevation_") + what, prof);
  io::CsvTable g({"id", "x_m", "y_m", "radius_m", "top_m", "prominence_m", "prominent"});
  for (std::size_t k = 0; k < surf.surface_ids.size(); ++k) {
    auto id = surf.surface_ids[k];
    bool pr = std::find(prominent.begin(), prominent.end(), id) != prominent.end();
    g.row({double(id), x[id], y[id], r[id], y[id] + r[id], surf.prominence[k], pr ? 1.0 : 0.0});
  }
  tables_.insert_or_assign(std::string("surface_grains_") + what, g);
  out["surface_grains"] = surf.surface_ids.size();
  out["prominent_ids"] = prominent;
  std::vector<double> px;
  px.reserve(prominent.size());
  for (auto id : prominent) px.push_back((x[id] - axis) / H);
  out["prominent_x_over_H"] = px;
  out["mean_surface_m"] = surf.mean_elevation;
}

io::Json Analysis::results(const FluidFields* f, const std::vector<double>* ffx, const std::vector<double>* ffy,
                           const dem::Disks* disks, double t) {
  io::Json r = io::Json::object();
  scalars_.clear();
  if (f && s_.analysis.kind == "free_jet") free_jet(*f, r["free_jet"]);
  if (!fx_.empty()) {
    io::Json& b = r["fixed_bed"];
    surface(fx_, fy_, fr_, prominent_fixed_, b, "fixed");
    if (f && s_.analysis.kind == "impinging_jet") impinging(*f, ffx, ffy, b);
    if (ffx) {
      double sx = 0, sy = 0;
      for (std::size_t i = 0; i < ffx->size(); ++i) {
        sx += (*ffx)[i];
        sy += (*ffy)[i];
      }
      b["total_hydraulic_force_N_per_m"] = std::vector<double>{sx, sy};
    }
  }
  if (!s_.obstacles.empty() && ffx && !s_.inlets.empty()) obstacle_coefficients(*ffx, *ffy, t, r["obstacles"]);
  if (onset_) {
    io::Json& o = r["onset"];
    o["threshold_fraction_of_diameter"] = s_.onset.threshold;
    o["candidates"] = s_.onset.candidates;
    o["candidate_count"] = cand_.size();
    scalars_.push_back({"onset.candidate_count", double(cand_.size())});
    o["edge_margin_m"] = edge_margin_;
    o["reference_settled"] = s_.grains.settle_time > 0 ? "positions after grains.settle_time of buoyant settling"
                                                       : "initial positions (settled bed file)";
    const auto& mv = onset_->movers();
    o["moved"] = !mv.empty();
    scalars_.push_back({"onset.moved", mv.empty() ? 0.0 : 1.0});
    io::Json list = io::Json::array();
    for (auto& m : mv) {
      io::Json e = io::Json::object();
      e["id"] = cand_[m.id];
      e["time_s"] = m.t;
      e["x_m"] = m.settled_x;
      e["y_m"] = m.settled_y;
      e["x_over_H"] = m.x_over_H;
      e["inlet_velocity_m_per_s"] = m.inlet_velocity;
      e["displacement_m"] = m.displacement;
      list.push_back(e);
    }
    o["first_movers"] = list;
    // the margin among the leading candidates at the first mover's detection (see above)
    const double H = s_.analysis.jet_height > 0 ? s_.analysis.jet_height : s_.ly;
    const double axis = s_.inlets.empty() ? s_.lx / 2 : s_.inlets[0].center;
    io::Json lead = io::Json::array();
    for (auto& [prog, k] : leading_) {
      io::Json e = io::Json::object();
      e["id"] = cand_[k];
      e["x_over_H"] = (sx_[cand_[k]] - axis) / H;
      e["progress_to_threshold"] = prog;
      lead.push_back(e);
    }
    o["leading_candidates"] = lead;
    o["leading_candidates_time_s"] = leading_time_;
    o["leading_candidates_note"] = "displacement / (threshold x own diameter) of the candidates at the check that "
                                   "detected the first mover (persistence included); >= 1: over the threshold";
    if (leading_.size() >= 2) {
      o["runner_up_progress"] = leading_[1].first;
      scalars_.push_back({"onset.runner_up_progress", leading_[1].first});
      scalars_.push_back({"onset.runner_up_id", double(cand_[leading_[1].second])});
    }
    if (mv.size() >= 2) {
      o["time_margin_s"] = mv[1].t - mv[0].t;
      scalars_.push_back({"onset.time_margin_s", mv[1].t - mv[0].t});
    }
    if (!mv.empty()) {
      scalars_.push_back({"onset.grain_id", double(cand_[mv[0].id])});
      scalars_.push_back({"onset.time_s", mv[0].t});
      scalars_.push_back({"onset.x_m", mv[0].settled_x});
      scalars_.push_back({"onset.x_over_H", mv[0].x_over_H});
      scalars_.push_back({"onset.inlet_velocity_m_per_s", mv[0].inlet_velocity});
    }
    io::Json& sj = o["surface"];
    std::vector<std::size_t> dummy;
    surface(sx_, sy_, sr_, dummy, sj, "grains");
  }
  if (disks) {
    double vmax = 0;
    for (std::size_t i = 0; i < disks->size(); ++i) vmax = std::max(vmax, std::hypot(disks->vx[i], disks->vy[i]));
    r["grains"]["count"] = disks->size();
    r["grains"]["max_speed_m_per_s"] = vmax;
    scalars_.push_back({"grains.max_speed_m_per_s", vmax});
    // Grains carried out through an open side (grains.contain_at_outlets = false) keep moving
    // outside the lattice with no fluid force; they are counted here, not lost silently.
    io::Json gone = io::Json::array();
    std::size_t n_gone = 0;
    for (std::size_t i = 0; i < disks->size(); ++i)
      if (disks->x[i] < 0 || disks->x[i] > s_.lx || disks->y[i] < 0 || disks->y[i] > s_.ly) {
        gone.push_back(i);
        ++n_gone;
      }
    r["grains"]["left_domain_count"] = n_gone;
    r["grains"]["left_domain_ids"] = gone;
    scalars_.push_back({"grains.left_domain_count", double(n_gone)});
  }
  r["time_s"] = t;
  return r;
}

}  // namespace je::sim
