#pragma once
// [SECTION] StepPlan: the ordered stages of one step, built once from the scene's effects.
// A stage whose effects are not all declared is not in the plan: it allocates nothing and
// costs nothing (not even a branch per step). Stages inside a sub-cycle block run n times
// per LBM step (DEM sub-cycling, Feng et al. 2007).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scene/effects.hpp"

namespace je::sim {

struct Stage {
  std::string name;                  // "lbm.stream_collide"
  std::vector<scene::Effect> needs;  // all must be declared
  std::function<void()> run;
  int repeat_block = 0;              // stages with the same nonzero block run n_sub times
  double seconds = 0;
  std::uint64_t calls = 0;
};

class StepPlan {
 public:
  void add(Stage s) { stages_.push_back(std::move(s)); }
  void set_subcycles(int n) { subcycles_ = n; }
  int subcycles() const { return subcycles_; }

  // Runs every stage once (sub-cycle blocks n times), timing each.
  void run_step() {
    for (std::size_t i = 0; i < stages_.size();) {
      if (stages_[i].repeat_block == 0) {
        time_stage(stages_[i]);
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < stages_.size() && stages_[j].repeat_block == stages_[i].repeat_block) ++j;
      for (int k = 0; k < subcycles_; ++k)
        for (std::size_t s = i; s < j; ++s) time_stage(stages_[s]);
      i = j;
    }
  }

  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (auto& s : stages_) v.push_back(s.name);
    return v;
  }
  const std::vector<Stage>& stages() const { return stages_; }
  std::vector<Stage>& stages() { return stages_; }
  double total_seconds() const {
    double t = 0;
    for (auto& s : stages_) t += s.seconds;
    return t;
  }

 private:
  static void time_stage(Stage& s) {
    auto t0 = std::chrono::steady_clock::now();
    s.run();
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++s.calls;
  }
  std::vector<Stage> stages_;
  int subcycles_ = 1;
};

}  // namespace je::sim
