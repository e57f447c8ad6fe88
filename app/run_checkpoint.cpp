// `jeterosion run`: checkpoints and --restart (the run folder's side; the state is
// Simulation::write_checkpoint, sim/simulation/checkpoint.cpp).
// RUNDIR/checkpoints/latest.jeck is rewritten (atomically) at every output after the guard has
// passed; last_good.jeck is the copy taken with snapshots/last_good.jesnap. Disk use is two
// checkpoints per run folder, whatever the run's length.
#include <cstdio>
#include <filesystem>
#include <regex>

#include "app/run_parts.hpp"
#include "sim/io/checkpoint.hpp"

namespace fs = std::filesystem;

namespace je::app::run_parts {

std::string LoopState::save(io::VtkSeries* vtk) const {
  io::Archive a = io::Archive::writer();
  bool has_vtk = vtk != nullptr;
  a.out(frame_index, last_frame_steps, next_out, have_last_good, last_good_time, onset_announced, has_vtk);
  if (vtk) a(*vtk);
  return a.bytes();
}

void LoopState::load(const std::string& bytes, const std::string& path, std::optional<io::VtkSeries>& vtk,
                     const std::string& vtk_dir) {
  io::Archive a = io::Archive::reader(bytes);
  bool has_vtk = false;
  try {
    a(frame_index, last_frame_steps, next_out, have_last_good, last_good_time, onset_announced, has_vtk);
    if (has_vtk) {
      vtk.emplace(vtk_dir);
      a(*vtk);
    }
  } catch (const std::runtime_error& e) {
    throw InputError(path, "--restart", std::string("the checkpoint's output counters cannot be read: ") + e.what());
  }
}

std::string restart_folder(const std::string& checkpoint) {
  const fs::path dir = fs::path(checkpoint).parent_path().parent_path();
  std::error_code ec;
  if (fs::path(checkpoint).parent_path().filename() != "checkpoints" || !fs::is_regular_file(dir / kRunMarker, ec))
    return {};
  return dir.empty() ? "." : dir.string();
}

void drop_outputs_from(const std::string& out, int index) {
  // frames/<field>_NNNNN.png, snapshots/snap_NNNNN.jesnap, vtk/*_NNNNN.vt? of the part of the run
  // after the checkpoint (the restarted run writes them again), and the named end frames
  static const std::regex numbered(R"(^.*_(\d{5})\.(png|jesnap|vti|vtp)$)");
  for (const char* sub : {"frames", "snapshots", "vtk"}) {
    std::error_code ec;
    for (auto& e : fs::directory_iterator(fs::path(out) / sub, ec)) {
      const std::string name = e.path().filename().string();
      std::smatch m;
      const bool later = std::regex_match(name, m, numbered) && std::stoi(m[1].str()) >= index;
      if (later || name.rfind("final_", 0) == 0) fs::remove(e.path(), ec);
    }
  }
}

void Checkpoints::write(sim::Simulation& sim, const std::string& out, const LoopState& st, io::VtkSeries* vtk,
                        bool last_good) {
  if (!enabled) return;
  const std::string dir = out + "/checkpoints";
  std::error_code ec;
  fs::create_directories(dir, ec);
  sim::Simulation::CheckpointCost c;
  try {
    c = sim.write_checkpoint(dir + "/latest.jeck", st.save(vtk));
  } catch (const std::exception& e) {  // disk full, say: the run goes on without checkpoints
    std::fprintf(stderr, "warning: checkpoint not written (%s); no more checkpoints in this run\n", e.what());
    enabled = false;
    return;
  }
  bytes = c.bytes;
  seconds += c.seconds;
  ++writes;
  if (last_good) {
    const double t0 = now_s();
    fs::copy_file(dir + "/latest.jeck", dir + "/last_good.jeck", fs::copy_options::overwrite_existing, ec);
    seconds += now_s() - t0;
  }
}

void print_checkpoint_estimate(const scene::SceneSpec& s, const units::Preflight& p, double grains) {
  // populations (one copy of 9 per cell with halo, the run's precision) + flags + about 2.5 kB
  // per grain (state, contact history, cover cells and links, series: 2.3 kB measured on a 58-grain
  // bed, 2.4 kB on erosion_onset's)
  const double cells = s.has(scene::Effect::Fluid) ? double(p.nx + 2) * double(p.ny + 2) : 0;
  const double real = s.fluid.precision == scene::Precision::Float ? 4 : 8;
  const double bytes = cells * (9 * real + 1) + grains * 2500;
  const double every = s.output.every > 0 ? s.output.every : s.duration;
  const double writes = std::floor(s.duration / every + 1e-9);
  std::printf("checkpoints: about %s each (populations %s, grains %s), written at every output (%.0f writes), "
              "only latest.jeck and last_good.jeck kept (disk: 2 x the size); a write costs one copy of the state and "
              "one file write (erosion_onset, 3.4 MB: 0.18 s per write, 0.6 %% of the run, on a loaded 2-core "
              "machine); `run --no-checkpoints` writes none\n",
              units::format_bytes(bytes).c_str(), units::format_bytes(cells * (9 * real + 1)).c_str(),
              units::format_bytes(grains * 2500).c_str(), writes);
}

}  // namespace je::app::run_parts
