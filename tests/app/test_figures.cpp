// The app's figures, laid out for real: a short run of the shipped fixed-bed CI scene gives the
// run figures (time breakdown, impinging centreline, surface profiles, grain hot spots) and a
// synthetic study table gives the study figures. Each figure: no text box overlaps another
// or enters an axes box (the legend excepted from the latter), labels in words with units.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "app/plots.hpp"
#include "app/study_plots.hpp"
#include "render/plot.hpp"
#include "sim/scene/parse.hpp"
#include "sim/simulation/simulation.hpp"

using namespace je;

namespace {
bool overlap(const render::PixelRect& a, const render::PixelRect& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}
int violations(const std::string& name, const render::Figure& f) {
  const auto boxes = render::figure_text(f);
  const auto geo = render::figure_layout(f);
  int bad = 0;
  for (auto& t : boxes) {
    if (t.box.x < 0 || t.box.y < 0 || t.box.x + t.box.w > f.w || t.box.y + t.box.h > f.h) {
      UNSCOPED_INFO(name << ": outside the figure: '" << t.text << "'");
      ++bad;
    }
    if (t.kind != render::TextBox::Legend)
      for (auto& g : geo)
        if (overlap(t.box, g.area)) {
          UNSCOPED_INFO(name << ": '" << t.text << "' enters an axes box");
          ++bad;
        }
  }
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      if (overlap(boxes[a].box, boxes[b].box)) {
        UNSCOPED_INFO(name << ": '" << boxes[a].text << "' overlaps '" << boxes[b].text << "'");
        ++bad;
      }
  return bad;
}
}  // namespace

TEST_CASE("run figures of a short fixed-bed run: no overlapping text, one unit per axis", "[integration]") {
  auto spec = scene::load_scene(std::string(JE_SOURCE_DIR) + "/assets/scenes/jet_fixed_bed_ci.toml",
                                {"scene.duration=0.004", "output.frames=[]"});
  sim::Simulation sim(spec);
  while (!sim.finished()) sim.step();
  sim.sample_series();
  sim.results();
  const auto figs = app::run_figures(sim, 0.5);
  std::set<std::string> names;
  for (auto& [name, f] : figs) {
    names.insert(name);
    CHECK(violations(name, f) == 0);
    for (auto& p : f.panels) {
      // a label carries one unit: "(a), (b)" or "a, b (u)" double-unit labels are gone
      const auto open = std::count(p.ylabel.begin(), p.ylabel.end(), '(');
      CHECK(open <= 1);
    }
  }
  CHECK(names.count("time_breakdown.png"));
  CHECK(names.count("grain_hot_spots.png"));
  for (auto& [name, f] : figs)
    if (name == "time_breakdown.png") {
      CHECK(f.panels[0].horizontal);
      CHECK(f.panels[0].categories.back() == "output.frames");
    } else if (name == "grain_hot_spots.png") {
      CHECK(f.panels.size() == 3);  // pressure gradient, shear stress, force: one unit each
    }
}

TEST_CASE("study figures: titles and labels from the metric in words, dodged groups, no overlaps", "[unit]") {
  app::Study s;
  s.metric = "onset.inlet_velocity_m_per_s";
  s.group_by = {"grains.mean_diameter", "fluid.viscosity"};
  app::CsvTable t({"id", "status", "grains.mean_diameter", "fluid.viscosity", "scene.seed",
                   "onset.inlet_velocity_m_per_s", "onset.x_over_H"});
  int id = 0;
  for (const char* d : {"0.002", "0.003", "0.004"})
    for (const char* nu : {"4e-05", "0.0001"})
      for (int seed = 1; seed <= 3; ++seed)
        t.text_row({std::to_string(id++), "ok", d, nu, std::to_string(seed),
                    std::to_string(0.6 + 0.01 * seed + std::atof(d) * 10), std::to_string(0.05 * seed - 0.1)});
  const auto groups = app::aggregate(s, t);
  const auto figs = app::study_figures(s, t, groups);
  REQUIRE(figs.size() == 2);
  for (auto& [name, f] : figs) {
    INFO(name);
    REQUIRE(!f.panels.empty());
    CHECK(violations(name, f) == 0);
    const auto& p = f.panels[0];
    for (const std::string* text : {&p.title, &p.xlabel, &p.ylabel}) {
      CHECK(text->find("_m_per_s") == std::string::npos);  // no raw keys
      CHECK(text->find("onset.") == std::string::npos);
    }
    for (auto& ser : p.series) CHECK(ser.name.find("nu =") == std::string::npos);
  }
  const auto& cv = figs[0].second.panels[0];
  CHECK(cv.ylabel == "inlet velocity at onset (m/s)");
  CHECK(cv.xlabel == "mean grain diameter D (mm)");
  CHECK(cv.title.find("Inlet velocity at onset") == 0);
  CHECK(cv.dodge_px > 0);
  REQUIRE(cv.series.size() == 2);
  CHECK(cv.series[0].name == "kinematic viscosity 4e-5 m\u00b2/s");
  // the scatter of first-mover positions dodges groups sharing a grain size (vertically)
  const auto& ol = figs[1].second.panels[0];
  CHECK(ol.dodge_markers);
  CHECK(ol.dodge_vertical);
  CHECK(ol.dodge_px > 0);
  // another metric gets its own title, not the paper's Fig. 11 one
  s.metric = "onset.time_s";
  const auto other = app::study_figures(s, t, app::aggregate(s, t));
  CHECK(other[0].second.panels[0].title.find("Onset time") == 0);
  CHECK(other[0].second.panels[0].title.find("Fig. 11") == std::string::npos);
}

TEST_CASE("study figures carry the resolution error per point: outer bars, bounds dashed, unmeasured open, notes (issue 15)", "[unit]") {
  // 1, 2 and 3 mm grains at dx = 0.23 mm on the shipped reduced onset scene (4.35, 8.70 and
  // 13.04 cells per mean diameter), two viscosities, two seeds; results made up, nothing run
  const std::string text =
      "[study]\nname = \"r\"\nbase = \"../scenes/erosion_onset.toml\"\nmetric = \"onset.inlet_velocity_m_per_s\"\n"
      "group_by = [\"grains.mean_diameter\", \"fluid.viscosity\"]\n\n[grid]\n"
      "\"grains.mean_diameter\" = [1e-3, 2e-3, 3e-3]\n\"fluid.viscosity\" = [4e-5, 5e-5]\n\"scene.seed\" = [1, 2]\n\n"
      "[set]\n\"domain.dx\" = 2.3e-4\n";
  const app::Study s = app::parse_study_text(text, "r.toml", std::string(JE_SOURCE_DIR) + "/assets/studies", true);
  app::CsvTable t({"case_id", "grains.mean_diameter", "fluid.viscosity", "scene.seed", "status",
                   "onset.inlet_velocity_m_per_s", "onset.x_over_H"});
  for (auto& c : app::expand_cases(s)) {
    const double d = std::stod(c.values[0]), seed = std::stod(c.values[2]);
    t.text_row({c.id, c.values[0], c.values[1], c.values[2], "ok", std::to_string(0.3 + 40 * d + 0.01 * seed),
                std::to_string(0.1 * seed - 0.15)});
  }
  const auto groups = app::aggregate(s, t);
  const auto figs = app::study_figures(s, t, groups);
  REQUIRE(figs.size() == 2);
  for (auto& [name, f] : figs) {
    INFO(name);
    CHECK(violations(name, f) == 0);  // the notes too: inside the figure, overlapping nothing
    REQUIRE(f.panels[0].notes.size() == 2);
  }
  const auto& cv = figs[0].second.panels[0];
  REQUIRE(cv.series.size() == 2);
  for (auto& ser : cv.series) {
    REQUIRE(ser.yerr_outer.size() == 3);  // x order: 1, 2, 3 mm
    REQUIRE(ser.hollow.size() == 3);
    REQUIRE(ser.outer_dashed.size() == 3);
    // 1 mm: coarser than the critical ladder's coarsest level: open marker, no outer bar
    CHECK(ser.hollow[0]);
    CHECK(std::isnan(ser.yerr_outer[0]));
    // 2 mm: measured; the outer bar is +- error % x mean
    const auto q2 = units::quoted_resolution_error(units::Ladder::CriticalVelocity, 2e-3 / 2.3e-4);
    CHECK_FALSE(ser.hollow[1]);
    CHECK_FALSE(ser.outer_dashed[1]);
    CHECK(ser.yerr_outer[1] == Approx(q2.pct / 100 * ser.y[1]));
    CHECK(ser.yerr_outer[1] > ser.yerr[1]);  // wider than the seed scatter here: both visible
    // 3 mm: at the ladder's finest level: an upper bound, dashed
    CHECK(ser.outer_dashed[2]);
    CHECK(ser.yerr_outer[2] > 0);
  }
  CHECK(cv.notes[0].find("1 sd over seeds") != std::string::npos);
  CHECK(cv.notes[0].find("dashed: only an upper bound") != std::string::npos);
  CHECK(cv.notes[0].find("open marker: unmeasured") != std::string::npos);
  CHECK(cv.notes[1].find("D\u00a0=\u00a03\u00a0mm: 13 cells/D, <= ") != std::string::npos);  // no-break spaces
  const auto& ol = figs[1].second.panels[0];
  CHECK(ol.notes[0].find("D\u00a0=\u00a01\u00a0mm: 4.35 cells/D, onset time error ") != std::string::npos);
  CHECK(ol.notes[1].find("x/H has no measured resolution error") != std::string::npos);
  // x/H as the metric: no bar of the onset time's error around a mean x/H, the notes stay
  app::Study xs = s;
  xs.metric = "onset.x_over_H";
  const auto xfigs = app::study_figures(xs, t, app::aggregate(xs, t));
  CHECK(xfigs[0].second.panels[0].series[0].yerr_outer.empty());
  CHECK(xfigs[0].second.panels[0].notes.empty());
  CHECK(xfigs[1].second.panels[0].notes.size() == 2);
  // without known resolutions (a table of no study's cases) the figures stay as before
  app::Study bare = s;
  bare.base_scene = "";
  const auto plain = app::study_figures(bare, t, app::aggregate(bare, t));
  CHECK(plain[0].second.panels[0].notes.empty());
  CHECK(plain[0].second.panels[0].series[0].yerr_outer.empty());
  CHECK(plain[1].second.panels[0].notes.empty());
  // and both draw (OSMesa): set JE_KEEP_FIGURES=DIR to keep the PNGs for a look
  const char* keep = std::getenv("JE_KEEP_FIGURES");
  for (auto& [name, f] : figs) {
    CHECK(render::render_figure(f).w == f.w);
    if (keep) render::save_figure(f, std::string(keep) + "/" + name);
  }
}
