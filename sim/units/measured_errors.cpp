// The errors a "merely inaccurate" resolution warning quotes (split out of preflight.cpp, whose
// warnings call measured_error_text).
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "sim/units/preflight.hpp"

namespace je::units {

// ---------------------------------------------------------------------------------------
// Errors measured per resolution (issue 11 item 7): what a "merely inaccurate" resolution
// warning quotes. Source: the ladders of docs/tradeoff.md ("Measured ladders"), run on
// 2026-12-16 with `jeterosion tradeoff` (1 thread per case, the current velocity inlet), each
// error against that ladder's finest finished level:
//   onset:    erosion_onset.toml --set onset.stop_at_onset=true, levels 4.19, 6.45, 8.7, 12.9, 17.4
//             cells per mean diameter: error of the onset time against 17.4 cells (12.9 cells is
//             dx = 0.23 mm, the paper's cell size; same first mover, grain 258, at every level)
//   critical: critical_velocity.toml with the quick study's ramp (0.30 m/s + 0.05 m/s^2), viscosity
//             5e-5 m^2/s, 6.57, 9.2 and 13.04 cells (seed 1; the 13.04-cell level and seed 2 from
//             scripts/sensitivity.sh, docs/paper_comparison.md): the larger error over the seeds of
//             the critical inlet velocity against 13.04 cells. Seed 1's bed creeps before it
//             fails and moves 12.9 % lower at 13.04 cells; seed 2's is within 1.0 %.
//   fixed:    jet_fixed_bed_ci.toml --cells-per-d 4.35,6.5,9.2,13,18.4: the largest error of peak
//             wall shear, pressure peak and mean load of the 3 most loaded grains, against 18.4
// All three use 3 mm beds of polydispersity 1.5 and hydraulic radius factor 0.8, so a level of
// c cells per mean diameter has 0.64 c cells across the smallest hydraulic diameter. NaN: that
// ladder has no level there.
// ---------------------------------------------------------------------------------------
namespace {
std::string fmt(double v, int prec) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kOnsetFinest = 17.4, kCriticalFinest = 13.04, kFixedFinest = 18.4;
}  // namespace

const std::vector<MeasuredResolutionError>& measured_resolution_errors() {
  static const std::vector<MeasuredResolutionError> rows = {
      // cells/D, onset time %, critical velocity %, fixed bed %
      {4.19, 8.5, kNaN, kNaN},   // onset 0.3164 s against 0.2915 s
      {4.36, kNaN, kNaN, 21.0},  // grain load 0.1009 against 0.0833 N/m (shear 11 %, pressure 9.7 %)
      {6.45, 2.4, kNaN, kNaN},   // onset 0.2986 s
      {6.51, kNaN, kNaN, 6.5},   // wall shear 8.25 against 7.75 Pa (load 5.8 %, pressure 0.9 %)
      {6.57, kNaN, 12.9, kNaN},  // u_c 0.4413 against 0.3908 m/s (seed 1; seed 2 0.4246 against 0.4291)
      {8.7, 0.3, kNaN, kNaN},    // onset 0.2924 s
      {9.2, kNaN, kNaN, 1.5},    // wall shear 7.86 Pa (load 0.5 %, pressure 0.6 %)
      {9.2, kNaN, 12.7, kNaN},   // u_c 0.4403 against 0.3908 m/s (seed 1)
      {12.9, 0.33, kNaN, kNaN},  // onset 0.2925 s
      {13.0, kNaN, kNaN, 1.4},   // wall shear 7.64 Pa (pressure 0.6 %, load 0.5 %)
  };
  return rows;
}

namespace {
// The ladder's column in measured_resolution_errors() and its reference (finest) level.
struct LadderColumn {
  double MeasuredResolutionError::*pct;
  double finest;
};
LadderColumn column(Ladder l) {
  switch (l) {
    case Ladder::OnsetTime: return {&MeasuredResolutionError::onset_time_pct, kOnsetFinest};
    case Ladder::CriticalVelocity: return {&MeasuredResolutionError::critical_velocity_pct, kCriticalFinest};
    case Ladder::FixedBed: break;
  }
  return {&MeasuredResolutionError::fixed_bed_pct, kFixedFinest};
}
// Levels are labelled to 3 significant figures (8.7 cells is 8.696 at dx = 0.23 mm for 2 mm
// grains): within this factor a resolution counts as at the level.
constexpr double kLevelTolerance = 1.005;
}  // namespace

QuotedResolutionError quoted_resolution_error(Ladder ladder, double cells) {
  const LadderColumn c = column(ladder);
  QuotedResolutionError q;
  q.finest = c.finest;
  // the nearest level at or below `cells` with a value of this ladder, and its coarsest level
  const MeasuredResolutionError *at = nullptr, *coarsest = nullptr;
  for (auto& r : measured_resolution_errors()) {
    if (!std::isfinite(r.*c.pct)) continue;
    if (!coarsest || r.cells_per_mean_diameter < coarsest->cells_per_mean_diameter) coarsest = &r;
    if (r.cells_per_mean_diameter <= cells * kLevelTolerance &&
        (!at || r.cells_per_mean_diameter > at->cells_per_mean_diameter))
      at = &r;
  }
  const MeasuredResolutionError* used = at ? at : coarsest;
  if (used) {
    q.level = used->cells_per_mean_diameter;
    q.level_pct = used->*c.pct;
  }
  if (!at) return q;  // Unmeasured (also for a NaN resolution)
  q.pct = q.level_pct;
  q.kind = cells * kLevelTolerance >= c.finest ? QuotedResolutionError::Bound : QuotedResolutionError::Measured;
  return q;
}

std::string quoted_error_text(const QuotedResolutionError& q) {
  switch (q.kind) {
    case QuotedResolutionError::Measured: return fmt(q.pct, 3) + " %";
    case QuotedResolutionError::Bound: return "<= " + fmt(q.pct, 3) + " %";
    case QuotedResolutionError::Unmeasured: break;
  }
  return "unmeasured (coarser than any measured level)";
}

std::string measured_error_text(double cells, bool moving_grains) {
  auto one = [&](Ladder l, const char* what) {
    const QuotedResolutionError q = quoted_resolution_error(l, cells);
    if (!std::isfinite(q.level)) return std::string();  // this ladder has no level at all
    const std::string against = " (against " + fmt(q.finest, 3) + ")";
    switch (q.kind) {
      case QuotedResolutionError::Measured:
        return std::string(what) + " " + fmt(q.pct, 2) + " % at " + fmt(q.level, 3) + " cells" + against;
      case QuotedResolutionError::Bound:  // at or above the reference level: the next coarser level bounds it
        return std::string(what) + " <= " + fmt(q.pct, 2) + " % (its error at " + fmt(q.level, 3) +
               " cells; this resolution is at or above the ladder's finest level, " + fmt(q.finest, 3) + ")";
      case QuotedResolutionError::Unmeasured: break;
    }
    // below the coarsest level: that level's error as a lower bound
    return std::string(what) + " " + fmt(q.level_pct, 2) + " % or more at " + fmt(q.level, 3) + " cells" + against;
  };
  std::string parts;
  auto join = [&](std::string x) {
    if (x.empty()) return;
    parts += (parts.empty() ? "" : "; ") + x;
  };
  if (moving_grains) {
    join(one(Ladder::OnsetTime, "onset time"));
    join(one(Ladder::CriticalVelocity, "critical inlet velocity"));
  }
  join(one(Ladder::FixedBed, "wall shear, pressure and grain loads of a fixed bed"));
  if (parts.empty()) return "no error has been measured at this resolution";
  return "at " + fmt(cells, 3) + " cells per mean grain diameter the accuracy ladders (docs/tradeoff.md, " +
         "3 mm beds, 2026-12-16) measured errors against their finest level of: " + parts;
}

}  // namespace je::units
