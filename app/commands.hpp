#pragma once
// [SECTION] The smaller subcommands: bench, bed, render, movie, tradeoff.
#include <string>
#include <vector>

namespace je::app {

struct BenchOptions {
  std::vector<int> sizes;  // LBM boxes (default 1000, 2000)
  double seconds = 1.5;
  std::string json;
  bool quick = false;
  std::string only = "all";
};
int bench_main(const BenchOptions& o);

struct BedOptions {
  std::string scene, out;
  std::vector<std::string> overrides;
  int threads = 0;
  bool force = false;
};
int bed_main(const BedOptions& o);

struct RenderOptions {
  std::string rundir, out;
  std::vector<std::string> fields;
  int every = 1;
};
int render_main(const RenderOptions& o);
int movie_main(const std::string& rundir, const std::string& field);

struct TradeoffOptions {
  std::string json, out;
  bool quick = false;
};
int tradeoff_main(const TradeoffOptions& o);

}  // namespace je::app
