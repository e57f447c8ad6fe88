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
struct MovieOptions {
  std::string rundir;
  std::string field = "speed";
  int fps = 20;     // frames per second of the MP4
  std::string out;  // the MP4 to write; empty: RUNDIR/<field>.mp4
};
int movie_main(const MovieOptions& o);

// `jeterosion tradeoff [SCENE]` (app/tradeoff.cpp; bookkeeping in app/tradeoff_ladder.hpp).
struct TradeoffOptions {
  std::string scene;                   // empty: assets/scenes/cylinder_benchmark.toml
  std::vector<std::string> vary;       // KEY=V1,V2,... (repeatable)
  std::vector<std::string> overrides;  // --set for every variant
  std::vector<double> cells;           // --cells-per-d: resolution levels (cells per reference length)
  int levels = 0;                      // --levels (default 4, --quick 3)
  int jobs = 1, threads = 0;           // cases at a time; threads per case (default cores / jobs)
  std::string json, out, exe;          // exe: binary running the cases (default this one)
  bool quick = false, force = false;
};
int tradeoff_main(const TradeoffOptions& o);

}  // namespace je::app
