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
