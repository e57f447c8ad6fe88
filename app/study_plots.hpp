#pragma once
// [SECTION] Study aggregation and figures: results.csv -> summary.csv + plots/*.png.
// Groups are the study's group_by keys (seeds are what is averaged over, as in the paper's
// Figs. 10 and 11: 3 random assemblies per grain size and viscosity). Statistics are the mean
// and the sample standard deviation (n - 1), over cases with status ok and a finite value.
// Cost: linear in the number of cases; a figure takes a few ms (PNG encoding).
#include <limits>
#include <string>
#include <vector>

#include "app/sweep.hpp"
#include "render/plot.hpp"
#include "sim/units/preflight.hpp"

namespace je::app {

struct MeanSd {
  int n = 0;
  double mean = 0, sd = 0;  // NaN when n == 0 (mean) or n < 2 (sd)
};
MeanSd mean_sd(const std::vector<double>& v);  // non-finite entries are skipped

struct GroupStats {
  std::vector<std::string> values;  // one label per Study::group_by key
  int cases = 0, ok = 0;            // finished cases in the group, of which status ok
  MeanSd metric, x_over_h;          // study metric and onset.x_over_H
  // Resolution of the group's cases: cells per mean grain diameter (domain.dx and the mean
  // diameter of each case's scene as it ran); NaN when unknown (a row that is no case of the
  // study, an unreadable scene) or when the group's cases differ.
  double cells_per_mean_diameter = std::numeric_limits<double>::quiet_NaN();
  // The measured resolution error of the study metric at that resolution (the ladder of
  // resolution_ladder(metric); Unmeasured where the metric has none).
  units::QuotedResolutionError resolution;
};

// The accuracy ladder whose error a study metric quotes: the critical inlet velocity ladder for
// onset.inlet_velocity_m_per_s, the onset-time ladder for onset.time_s, x_over_H and x_m (x/H: the
// onset ladder found the same first mover at every level, so x/H has no error of its own and the
// onset time's stands for the onset; summary.csv says so, the figures draw no bar of it for x/H);
// false for a metric no ladder measured.
bool resolution_ladder(const std::string& metric, units::Ladder* ladder);

// Groups in order of first appearance in `results` (rows are in case order). The resolution of
// each group comes from its cases' scenes (results column case_id matched to expand_cases(s);
// the base scene with the study's [set] and the case's grid values, read with the scene parser).
std::vector<GroupStats> aggregate(const Study& s, const CsvTable& results);

// Unit of a scene or result key for column headers ("m/s", "m^2/s", "-"); "" if unknown.
std::string unit_of(const std::string& key);

// summary.csv: group keys (with units), cases, ok, n/mean/sd of the metric and of x/H, the cells
// per mean diameter and the resolution error quoted for the metric (%, what it is, its source).
void write_summary_csv(const std::string& path, const Study& s, const std::vector<GroupStats>& g);

// plots/critical_velocity.png (metric vs grain size per viscosity, +-1 sd error bars and, where
// the metric has a ladder, a light outer bar of +- its resolution error x the mean; paper
// Fig. 11) and plots/onset_locations.png (x/H of each case's first mover vs grain size, with
// approximate shear-maximum references and a note per size of its cells per diameter and
// onset-time resolution error; paper Fig. 10). Never throws: returns the figures
// written and appends a warning for each figure that could not be drawn (e.g. no GL context).
// The two figures (file name, figure; a figure with no panels when there is nothing to plot),
// exposed so tests can check titles, labels and layout without PNGs.
std::vector<std::pair<std::string, render::Figure>> study_figures(const Study& s, const CsvTable& results,
                                                                  const std::vector<GroupStats>& groups);
int write_study_plots(const std::string& plot_dir, const Study& s, const CsvTable& results,
                      const std::vector<GroupStats>& groups, std::vector<std::string>* warnings);

}  // namespace je::app
