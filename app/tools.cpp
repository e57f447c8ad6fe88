// Subcommands bed, render, movie.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "render/colour_range.hpp"

#include "app/commands.hpp"
#include "app/run.hpp"
#include "app/run_parts.hpp"
#include "render/frame_renderer.hpp"
#include "render/movie.hpp"
#include "render/png.hpp"
#include "sim/dem/bed.hpp"
#include "sim/dem/bed_io.hpp"
#include "sim/simulation/analysis.hpp"
#include "sim/simulation/simulation.hpp"
#include "sim/io/files.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/scene/parse.hpp"

namespace fs = std::filesystem;

namespace je::app {

// `jeterosion bed SCENE --out FILE`: deposition of a random polydisperse bed (dem/bed.hpp),
// then its surface, elevation profile and prominent grains next to the bed file.
int bed_main(const BedOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  auto spec = scene::load_scene(o.scene, o.overrides);
  const auto& g = spec.grains;
  if (g.mean_diameter <= 0 || g.bed_height <= 0)
    throw InputError(o.scene, "grains.mean_diameter", "`bed` needs a generated bed: grains.mean_diameter, "
                                                      "grains.polydispersity and grains.bed_height");
  if (fs::exists(o.out) && !o.force)
    throw InputError(o.out, "--out", "bed file '" + o.out + "' exists; pass --force to overwrite it");
  {
    // the folder must be there before the (possibly long) deposition starts
    std::error_code ec;
    const fs::path dir = fs::path(o.out).has_parent_path() ? fs::path(o.out).parent_path() : fs::path(".");
    if (fs::is_directory(o.out, ec))
      throw InputError(o.out, "--out", "'" + o.out + "' is a folder; give the bed file's name, e.g. " + o.out + "/bed.txt");
    if (!fs::is_directory(dir, ec))
      throw InputError(o.out, "--out", "cannot write the bed file: '" + dir.string() + "' is not an existing folder");
  }
  const dem::BedSpec b = sim::bed_spec_of(spec);
  std::fprintf(stderr, "building bed: width %.4g m, height %.4g m, D_mean %.4g m, polydispersity %.3g, seed %llu\n",
               b.width, b.height, b.mean_diameter, b.polydispersity, (unsigned long long)b.seed);
  auto bed = dem::build_bed(b, run_parts::bed_progress_printer());
  dem::write_bed(o.out, bed);
  std::fprintf(stderr, "bed: %zu grains, surface at %.4g m, settled in %.3g s simulated (%zu DEM steps), "
               "final max speed %.3g m/s -> %s\n", bed.disks.size(), bed.surface_height, bed.settle_time, bed.steps,
               bed.final_max_speed, o.out.c_str());
  // surface next to the bed file: <out>.surface.csv, <out>.elevation.csv
  const double axis = spec.inlets.empty() ? spec.lx / 2 : spec.inlets[0].center;
  const double half = spec.analysis.jet_height > 0 ? spec.analysis.jet_height : spec.lx;
  auto s = sim::find_surface(bed.disks.x, bed.disks.y, bed.disks.r, spec.lx, g.mean_diameter,
                             spec.analysis.prominence, axis, half);
  io::CsvTable el({"x_m", "surface_elevation_m"});
  for (std::size_t i = 0; i < s.profile_x.size(); ++i) el.row({s.profile_x[i], s.profile_y[i]});
  el.save(o.out + ".elevation.csv");
  io::CsvTable sg({"id", "x_m", "y_m", "radius_m", "prominence_m", "prominent"});
  for (std::size_t k = 0; k < s.surface_ids.size(); ++k) {
    auto id = s.surface_ids[k];
    bool pr = std::find(s.prominent.begin(), s.prominent.end(), id) != s.prominent.end();
    sg.row({double(id), bed.disks.x[id], bed.disks.y[id], bed.disks.r[id], s.prominence[k], pr ? 1.0 : 0.0});
  }
  sg.save(o.out + ".surface.csv");
  std::fprintf(stderr, "surface: %zu grains, %zu prominent within %.3g m of x = %.3g m -> %s.surface.csv, "
               "%s.elevation.csv\n", s.surface_ids.size(), s.prominent.size(), half, axis,
               o.out.c_str(), o.out.c_str());
  return kOk;
}

// `jeterosion render RUNDIR`: frames from snapshots, no simulation.
int render_main(const RenderOptions& o) {
  fs::path snapdir = fs::path(o.rundir) / "snapshots";
  if (!fs::is_directory(snapdir))
    throw InputError(o.rundir, "rundir", "no snapshots/ folder in '" + o.rundir + "' (run with output.snapshots = true)");
  std::vector<std::string> files;
  for (auto& e : fs::directory_iterator(snapdir))
    if (e.path().extension() == ".jesnap" && e.path().filename().string().rfind("snap_", 0) == 0)
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  // A run without cadence snapshots (output.snapshots = false) or one stopped by an instability
  // still has the last state that passed the guards: render that one.
  bool last_good_only = false;
  if (files.empty() && fs::is_regular_file(snapdir / "last_good.jesnap")) {
    files.push_back((snapdir / "last_good.jesnap").string());
    last_good_only = true;
  }
  if (files.empty())
    throw InputError(snapdir.string(), "snapshots", "no snap_*.jesnap or last_good.jesnap files to render "
                                                    "(run with output.snapshots = true)");
  std::vector<std::string> fields = o.fields;
  if (fields.empty()) fields = {"speed"};
  std::string out = o.out.empty() ? (fs::path(o.rundir) / "frames").string() : o.out;
  fs::create_directories(out);
  // One colour range per field for the whole sequence (no flicker): from the last snapshot,
  // where the flow is developed, widened by the first.
  std::map<std::string, render::ColourRange> range;
  {
    auto last = io::Snapshot::read(files.back());
    auto first = io::Snapshot::read(files.front());
    for (auto& f : fields) {
      auto a = render::fix_range(render::select_field(last.view(), f), f);
      auto b = render::fix_range(render::select_field(first.view(), f), f);
      range[f] = render::merge(a, b);
    }
  }
  std::unique_ptr<render::FrameRenderer> r;
  int n = 0;
  for (std::size_t i = 0; i < files.size(); i += std::max(1, o.every)) {
    auto snap = io::Snapshot::read(files[i]);
    auto v = snap.view();
    if (!r) r = std::make_unique<render::FrameRenderer>(1024, 768);
    std::string stem = fs::path(files[i]).stem().string();  // snap_00012
    int index = last_good_only ? 0 : std::atoi(stem.c_str() + 5);
    for (auto& f : fields) {
      render::FrameStyle st;
      st.field = f;
      st.lo = range[f].lo;
      st.hi = range[f].hi;
      const std::string name = last_good_only ? "last_good_" + f + ".png" : render::frame_filename(f, index);
      render::write_png(out + "/" + name, r->render(v, st), 1);
      ++n;
    }
  }
  std::fprintf(stderr, "render: %d frames from %zu snapshots -> %s\n", n, files.size(), out.c_str());
  return kOk;
}

int movie_main(const MovieOptions& o) {
  // --out: the MP4 to write (default RUNDIR/<field>.mp4); its folder must exist
  const std::string mp4 = o.out.empty() ? o.rundir + "/" + o.field + ".mp4" : o.out;
  const auto parent = std::filesystem::path(mp4).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    print_input_error(InputError(mp4, "--out", "folder '" + parent.string() + "' does not exist; create it or choose another --out"));
    return kBadInput;
  }
  std::string msg;
  int rc = render::make_movie(o.rundir + "/frames", o.field, mp4, o.fps, &msg);
  if (rc == 0) std::printf("%s\n", msg.c_str());
  return rc == 0 ? kOk : kBadInput;  // make_movie has written its reason to stderr
}

}  // namespace je::app
