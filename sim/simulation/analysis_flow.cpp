// Analysis of the flow at the end of a run: the free jet (paper Section 3.1, Figs. 3-5), the
// jet on a bed (Section 3.2, Figs. 7-9) and the drag and lift of obstacles; tables + JSON.
#include <algorithm>
#include <cmath>
#include <functional>

#include "sim/probe/free_jet.hpp"
#include "sim/probe/impinging_jet.hpp"
#include "sim/simulation/analysis.hpp"
#include "sim/simulation/simulation.hpp"

namespace je::sim {

// ---------------------------------------------------------------------------------------
void Analysis::free_jet(const FluidFields& f, io::Json& out) {
  const auto& in = s_.inlets[0];
  probe::CellField speed{f.speed, f.nx, f.ny, f.dx};
  probe::JetGeometry geo{in.center, s_.ly, in.width};
  const double hmax = s_.ly - 2 * f.dx;
  std::vector<double> hs;
  for (double h = f.dx; h < hmax; h += f.dx) hs.push_back(h);
  auto smp = probe::sample_free_jet(speed, probe::JetVelocity::Speed, geo, hs, std::min(in.center, s_.lx - in.center) - f.dx);
  double h0 = s_.analysis.fit_from > 0 ? s_.analysis.fit_from : 4 * in.width;
  double h1 = s_.analysis.fit_to > 0 ? s_.analysis.fit_to : 0.75 * s_.ly;
  auto a = probe::analyse_free_jet(smp, in.velocity, in.width, s_.fluid.viscosity, h0, h1);
  out["reference"] = "Bickley 1937 plane jet; paper eqs. (2)-(5); docs/references.md section 5";
  out["fit_range_m"] = std::vector<double>{h0, h1};
  out["exponent"] = a.exponent;
  out["exponent_se"] = a.exponent_se;
  out["exponent_theory"] = -1.0 / 3.0;
  out["lambda_m"] = a.lambda;
  out["lambda_over_b"] = a.lambda / in.width;
  out["lambda_halfwidth_m"] = a.lambda_half_width;
  out["Re_j"] = a.Re_j;
  out["U_j_mean_m_per_s"] = a.U_j;
  out["K_mean_m3_per_s2"] = a.K_mean;
  out["K_exit_poiseuille_m3_per_s2"] = a.K_exit_poiseuille;
  out["nu_from_decay_m2_per_s"] = a.nu_from_decay;
  out["rms_rel_dev_eq2_poiseuille"] = a.rms_rel_eq2;
  out["rms_rel_dev_eq3_uniform"] = a.rms_rel_eq3;
  out["rms_rel_dev_eq4_round"] = a.rms_rel_eq4;
  out["rms_rel_dev_eq5_halfwidth"] = a.rms_rel_eq5;
  out["collapse_rms"] = a.collapse_rms;
  scalars_.push_back({"free_jet.exponent", a.exponent});
  scalars_.push_back({"free_jet.lambda_m", a.lambda});
  scalars_.push_back({"free_jet.lambda_over_b", a.lambda / in.width});
  scalars_.push_back({"free_jet.collapse_rms", a.collapse_rms});
  io::CsvTable c({"h_m", "u_m_m_per_s", "u_eq2_m_per_s", "u_eq3_m_per_s", "u_eq4_m_per_s", "u_bickley_m_per_s",
                  "half_width_m", "half_width_eq5_m"});
  for (std::size_t i = 0; i < a.h.size(); ++i)
    c.row({a.h[i], a.u_m[i], a.u_eq2[i], a.u_eq3[i], a.u_eq4[i], a.u_bickley[i], a.half_width[i], a.half_width_eq5[i]});
  tables_.insert_or_assign("centreline", c);
  // profiles at several heights
  std::vector<double> heights = s_.analysis.profile_heights;
  if (heights.empty())
    for (double frac : {0.1, 0.2, 0.3, 0.45, 0.6, 0.75}) heights.push_back(frac * s_.ly);
  auto ps = probe::sample_free_jet(speed, probe::JetVelocity::Speed, geo, heights,
                                   std::min(in.center, s_.lx - in.center) - f.dx);
  std::vector<std::string> cols = {"x_minus_axis_m"};
  for (double h : ps.h) {
    char b[64];
    std::snprintf(b, sizeof b, "u_at_h_%.4g_m_m_per_s", h);
    cols.push_back(b);
  }
  io::CsvTable pr(cols);
  for (std::size_t p = 0; p < ps.offsets.size(); ++p) {
    std::vector<double> row = {ps.offsets[p]};
    for (std::size_t k = 0; k < ps.h.size(); ++k) row.push_back(ps.profiles[k][p]);
    pr.row(row);
  }
  tables_.insert_or_assign("profiles", pr);
  io::CsvTable hw({"h_m", "half_width_m"});
  for (std::size_t i = 0; i < smp.h.size(); ++i) hw.row({smp.h[i], smp.half_width[i]});
  tables_.insert_or_assign("halfwidth", hw);
  io::CsvTable col({"y_over_b_half", "u_over_u_m"});
  for (std::size_t i = 0; i < a.collapse_eta.size(); ++i) col.row({a.collapse_eta[i], a.collapse_u[i]});
  tables_.insert_or_assign("collapse", col);
}

void Analysis::impinging(const FluidFields& f, const std::vector<double>* ffx, const std::vector<double>* ffy,
                         io::Json& out) {
  const auto& in = s_.inlets[0];
  const double H = s_.analysis.jet_height > 0 ? s_.analysis.jet_height : s_.ly;
  const double axis = in.center;
  probe::CellField speed{f.speed, f.nx, f.ny, f.dx}, pressure{f.pressure, f.nx, f.ny, f.dx},
      shear{f.shear, f.nx, f.ny, f.dx};
  probe::JetGeometry geo{axis, s_.ly, in.width};
  const double Uj = 2.0 / 3.0 * in.peak_at(1e30 > 0 ? s_.duration : 0);
  auto cl = probe::sample_impinging_centreline(speed, probe::JetVelocity::Speed, geo, H, Uj, 200);
  io::CsvTable c({"h_m", "h_over_H", "u_m_per_s", "u_eq6_m_per_s"});
  for (std::size_t i = 0; i < cl.h.size(); ++i) c.row({cl.h[i], cl.h_over_H[i], cl.u[i], cl.u_eq6[i]});
  tables_.insert_or_assign("impinging_centreline", c);
  out["reference"] = "paper Section 3.2, Figs. 7-9; eq. (6) Beltaos & Rajaratnam near-wall law";
  out["H_m"] = H;
  out["eq6_rms_dev_over_Uj"] = cl.rms_dev_eq6;
  if (surface_x_.empty()) return;
  // Reference pressure: the mean over the fluid (the far field; a closed box drifts as a whole).
  double psum = 0;
  std::size_t pn = 0;
  for (float v : f.pressure)
    if (std::isfinite(v)) { psum += v; ++pn; }
  const double p_ref = pn ? psum / double(pn) : 0.0;
  // The line runs a quarter of a mean diameter above the grain tops (at least 2 cells above the
  // lattice wall, which sits 0.2 R lower because of the hydraulic radius): "right above the surface".
  double dmean = 0;
  for (double r : fr_) dmean += 2 * r;
  dmean /= std::max<std::size_t>(1, fr_.size());
  const double clearance = std::max(2 * f.dx, 0.25 * dmean);
  auto sp = probe::sample_surface_profiles(speed, pressure, shear, surface_x_, surface_top_, clearance, axis, H, p_ref);
  out["pressure_reference_Pa"] = p_ref;
  out["profile_clearance_m"] = clearance;
  io::CsvTable prof({"x_m", "x_over_H", "y_m", "speed_m_per_s", "pressure_Pa", "shear_stress_Pa"});
  for (std::size_t i = 0; i < sp.x.size(); ++i)
    prof.row({sp.x[i], sp.x_over_H[i], sp.y[i], sp.speed[i], sp.pressure[i], sp.shear[i]});
  tables_.insert_or_assign("surface_profiles", prof);
  // per surface grain: hydraulic force, max pressure gradient, max shear (paper Fig. 9)
  std::vector<double> force(fx_.size(), 0.0);
  if (ffx)
    for (std::size_t i = 0; i < force.size(); ++i) force[i] = std::hypot((*ffx)[i], (*ffy)[i]);
  std::vector<double> gx, gy, gr, gf;
  for (auto id : surface_ids_) {
    gx.push_back(fx_[id]);
    gy.push_back(fy_[id]);
    gr.push_back(fr_[id]);
    gf.push_back(force[id]);
  }
  probe::SurfaceGrains sg;
  sg.ids = surface_ids_;
  sg.x = gx;
  sg.y = gy;
  sg.r = gr;
  sg.force = gf;
  sg.hydraulic_factor = s_.grains.hydraulic_radius_factor;
  sg.prominent = prominent_fixed_;
  auto hs = probe::analyse_grain_hot_spots(pressure, shear, sg, axis, H);
  io::CsvTable g({"id", "x_over_H", "max_pressure_gradient_Pa_per_m", "max_shear_stress_Pa", "hydraulic_force_N_per_m",
                  "prominent"});
  for (std::size_t k = 0; k < hs.ids.size(); ++k) {
    bool pr = std::find(prominent_fixed_.begin(), prominent_fixed_.end(), hs.ids[k]) != prominent_fixed_.end();
    g.row({double(hs.ids[k]), hs.x_over_H[k], hs.max_grad_p[k], hs.max_shear[k], hs.force[k], pr ? 1.0 : 0.0});
  }
  tables_.insert_or_assign("grain_hot_spots", g);
  out["corr_pressure_gradient_shear"] = hs.corr_gradp_shear;
  out["corr_pressure_gradient_force"] = hs.corr_gradp_force;
  out["corr_shear_force"] = hs.corr_shear_force;
  out["peak_pressure_gradient"] = io::Json::object();
  out["peak_pressure_gradient"]["id"] = hs.peak_gradp_id;
  out["peak_pressure_gradient"]["x_over_H"] = hs.peak_gradp_x_over_H;
  out["peak_shear"]["id"] = hs.peak_shear_id;
  out["peak_shear"]["x_over_H"] = hs.peak_shear_x_over_H;
  out["peak_force"]["id"] = hs.peak_force_id;
  out["peak_force"]["x_over_H"] = hs.peak_force_x_over_H;
  scalars_.push_back({"bed.corr_shear_force", hs.corr_shear_force});
  scalars_.push_back({"bed.peak_shear_x_over_H", hs.peak_shear_x_over_H});
  // peaks of the surface profiles and the most loaded surface grains (for `jeterosion tradeoff`)
  {
    double smax = 0, sx = 0, pmax = -HUGE_VAL, px = 0;
    for (std::size_t i = 0; i < sp.x.size(); ++i) {
      if (std::isfinite(sp.shear[i]) && std::abs(sp.shear[i]) > smax) { smax = std::abs(sp.shear[i]); sx = sp.x_over_H[i]; }
      if (std::isfinite(sp.pressure[i]) && sp.pressure[i] > pmax) { pmax = sp.pressure[i]; px = sp.x_over_H[i]; }
    }
    std::vector<double> fs = hs.force;
    std::sort(fs.begin(), fs.end(), std::greater<>());
    double top = 0;
    const std::size_t n3 = std::min<std::size_t>(3, fs.size());
    for (std::size_t k = 0; k < n3; ++k) top += fs[k] / double(n3);
    out["peak_wall_shear_Pa"] = smax;
    out["peak_wall_shear_x_over_H"] = sx;
    out["peak_pressure_Pa"] = std::isfinite(pmax) ? pmax : 0.0;
    out["peak_pressure_x_over_H"] = px;
    out["top3_grain_force_N_per_m"] = top;
    scalars_.push_back({"bed.peak_wall_shear_Pa", smax});
    scalars_.push_back({"bed.peak_wall_shear_x_over_H", sx});
    scalars_.push_back({"bed.peak_pressure_Pa", std::isfinite(pmax) ? pmax : 0.0});
    scalars_.push_back({"bed.peak_pressure_x_over_H", px});
    scalars_.push_back({"bed.top3_grain_force_N_per_m", top});
  }
}

// ---------------------------------------------------------------------------------------
// [SECTION] Obstacles ([[obstacle]] disks): drag and lift coefficients per unit depth,
// c_D = 2 F_drag / (rho U^2 D), c_L = 2 F_lift / (rho U^2 D), with U the mean inlet velocity
// (2/3 of the peak for a Poiseuille inlet, as Schaefer & Turek 1996 define it for their 2D-1
// cylinder benchmark) and D the mean obstacle diameter. Drag is along the first inlet's inflow
// direction, lift 90 degrees counter-clockwise from it. Cost: O(obstacles).
// ---------------------------------------------------------------------------------------
void Analysis::obstacle_coefficients(const std::vector<double>& ffx, const std::vector<double>& ffy, double t,
                                     io::Json& out) {
  const auto& in = s_.inlets[0];
  double ex = 0, ey = 0;  // inflow direction
  switch (in.side) {
    case scene::Side::Left: ex = 1; break;
    case scene::Side::Right: ex = -1; break;
    case scene::Side::Bottom: ey = 1; break;
    case scene::Side::Top: ey = -1; break;
  }
  const double U = (in.profile == scene::Profile::Poiseuille ? 2.0 / 3.0 : 1.0) * in.peak_at(t);
  double D = 0, fx = 0, fy = 0;
  for (std::size_t i = 0; i < fr_.size(); ++i) {
    D += 2 * fr_[i] / double(fr_.size());
    fx += ffx[i];
    fy += ffy[i];
  }
  const double q = 0.5 * s_.fluid.density * U * U * D;
  const double drag = fx * ex + fy * ey, lift = -fx * ey + fy * ex;
  out["reference_velocity_m_per_s"] = U;
  out["diameter_m"] = D;
  out["drag_N_per_m"] = drag;
  out["lift_N_per_m"] = lift;
  out["drag_coefficient"] = q > 0 ? drag / q : 0.0;
  out["lift_coefficient"] = q > 0 ? lift / q : 0.0;
  scalars_.push_back({"obstacles.drag_coefficient", q > 0 ? drag / q : 0.0});
  scalars_.push_back({"obstacles.lift_coefficient", q > 0 ? lift / q : 0.0});
}

}  // namespace je::sim
