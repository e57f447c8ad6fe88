#pragma once
// [SECTION] `jeterosion tradeoff`: the bookkeeping of an accuracy ladder (pure functions, tested
// in tests/app/test_tradeoff.cpp; the command that runs the cases is app/tradeoff.cpp).
//
// A ladder is a list of variants of one scene. The resolution levels are the same physical scene
// at several cell sizes, counted in cells per the scene's reference length (mean grain diameter
// for grain scenes, mean obstacle diameter for obstacle scenes, nozzle width for jets); each
// `--vary KEY=V1,V2` value is one more variant at the scene's own (coarsest) level. Every
// variant's results are compared with the finest resolution level ("reference"), and, where the
// three finest levels converge monotonically, with the Richardson extrapolation of the three at
// their observed order (Richardson 1911; Roache 1998, "Verification and Validation in
// Computational Science and Engineering", for the observed order with a non-constant ratio).
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace je::scene {
struct SceneSpec;
}

namespace je::app::tradeoff {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What a level's resolution is counted against.
struct ReferenceLength {
  std::string what;   // "mean grain diameter", "mean obstacle diameter", "nozzle width", "domain height"
  double length = 0;  // m
};
// grains (file, list or generated) > obstacles (list or bed) > first inlet's width > domain height.
// grain_r / obstacle_r: radii of the loaded disks (empty: taken from the spec, a generated bed's
// mean_diameter or the explicit lists).
ReferenceLength reference_length(const scene::SceneSpec& s, const std::vector<double>& grain_r,
                                 const std::vector<double>& obstacle_r);

// Cell size for `cells` cells per reference length, snapped so that the domain is a whole number
// of cells in both directions when its aspect ratio is a ratio of integers a:b with a, b <= 2000
// (dx = lx / (a k), the k nearest the target) and that size lies within 2 % of the target;
// otherwise the target itself (the run then snaps the domain to whole cells, moving its sides by
// less than dx/2, and warns).
double snapped_dx(double lx, double ly, double target_dx);

// Default resolution ladder: `levels` levels from the scene's own cells-per-length `base`,
// refined by sqrt(2) per level (quick: 3 levels).
std::vector<double> default_ladder(double base, int levels);

// How a metric's error is measured.
enum class ErrorKind {
  Relative,     // |v - ref| / |ref| (in %)
  Absolute,     // |v - ref| in the metric's own dimensionless unit (x/H, lambda/b, c_L), x 100 = %
  Categorical,  // agreement (same id) with the reference; no error
  Info,         // reported, no error (the onset margin)
};

struct MetricDef {
  std::string key;     // results.tsv key, e.g. "onset.time_s"
  std::string column;  // CSV column with unit, e.g. "onset_time_s"
  std::string label;   // for the terminal and plots
  ErrorKind kind = ErrorKind::Relative;
};
// The metrics recorded for a scene, from the keys its runs produce.
std::vector<MetricDef> metrics_for(const std::vector<std::string>& result_keys);
// All metrics the tradeoff knows (onset, fixed bed, free jet, obstacles).
const std::vector<MetricDef>& all_metrics();

// Error of v against ref (in %: relative, or absolute x 100); NaN if either is NaN, or the
// relative reference is 0.
double error_pct(ErrorKind k, double v, double ref);

// Observed order and extrapolation from three levels (h = 1 / cells per length, h1 < h2 < h3, i.e.
// finest first). Converging monotonically: (f2 - f1) and (f3 - f2) of the same sign and
// |f2 - f1| < |f3 - f2| (differences shrinking as h shrinks); then p solves
// (f3 - f2)/(f2 - f1) = (h3^p - h2^p)/(h2^p - h1^p) (bisection on p in [0.05, 12]), and
// f_ext = f1 + (f1 - f2) / ((h2/h1)^p - 1).
struct Richardson {
  bool ok = false;
  double order = kNaN, extrapolated = kNaN;
  std::string note;  // why not, when !ok
};
Richardson richardson(const double h[3], const double f[3]);

// One case of the ladder.
struct Variant {
  std::string id;                      // folder name under cases/
  std::string knob = "resolution";     // "resolution" or the --vary key
  std::string value;                   // knob value label
  double cells_per_length = 0, dx = 0;
  std::vector<std::string> overrides;  // --set passed to the run
  // measured
  int exit_code = -1;
  std::string status = "not run";
  double wall_s = kNaN, steps = kNaN, memory_bytes = kNaN, peak_rss_bytes = kNaN, predicted_wall_s = kNaN;
  double cpu_s = kNaN;  // the child's user + system CPU time (whole process, rusage): load-independent up to caches
  std::map<std::string, double> values;  // metric key -> value (NaN: absent)
  double metric(const std::string& key) const {
    auto it = values.find(key);
    return it == values.end() ? kNaN : it->second;
  }
};

// Errors of every variant against the reference variant (finest level), and the Richardson
// columns for the resolution levels.
struct Analysis {
  std::size_t reference = 0;  // index of the finest resolution level
  std::map<std::string, Richardson> rich;                    // per metric key
  std::vector<std::map<std::string, double>> err, err_rich;  // per variant, per metric (%)
  std::vector<std::map<std::string, int>> agrees;            // categorical: 1 same as reference, 0 not
};
Analysis analyse(const std::vector<Variant>& v, const std::vector<MetricDef>& m);

// Recommendation: per metric and tolerance (%), the cheapest (least wall time) finished variant
// whose error against the reference is <= tolerance (categorical metrics: that agrees). The
// reference itself qualifies (error 0), so there is always an answer when it finished.
struct Recommendation {
  std::string metric;
  double tolerance_pct = 0;
  int variant = -1;  // index, -1: none
  double error_pct = kNaN, wall_s = kNaN;
};
std::vector<Recommendation> recommend(const std::vector<Variant>& v, const std::vector<MetricDef>& m,
                                      const Analysis& a, const std::vector<double>& tolerances_pct = {1, 5, 10});

// Splits "KEY=V1,V2,..." (values may be quoted; commas inside [] or quotes do not split).
// Throws je::InputError naming the option on a malformed argument.
struct Vary {
  std::string key;
  std::vector<std::string> values;
};
Vary parse_vary(const std::string& arg);

// CSV-safe folder name for a variant id.
std::string sanitise(const std::string& s);

}  // namespace je::app::tradeoff
