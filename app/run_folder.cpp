// `jeterosion run`: the run folder (marker, --force rules) and the memory the machine has.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/run_parts.hpp"
#include "sim/io/files.hpp"

namespace fs = std::filesystem;

namespace je::app::run_parts {

// ---------------------------------------------------------------------------------------
// [SECTION] Output folder: an existing non-empty folder is refused unless --force, so two
// runs never mix silently. --force replaces only a folder this program wrote: one that holds
// the run marker (kRunMarker), written first thing into every run folder. A plain file, a
// folder without the marker, or a path below a plain file is refused (exit 2) and left alone.
// ---------------------------------------------------------------------------------------

// Everything that can refuse the folder, checked before anything is built or written.
void validate_out(const std::string& dir, bool force) {
  std::error_code ec;
  const fs::path p(dir);
  const auto st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw InputError(dir, "--out", "'" + dir + "' exists and is not a folder (a plain file or other); it is left "
                                     "alone, --force or not: choose another --out");
    if (fs::is_empty(p, ec)) return;
    if (!force)
      throw InputError(dir, "--out", "output folder '" + dir + "' exists and is not empty; pass --force to replace it "
                                     "(only a jeterosion run folder) or choose another with --out");
    if (!fs::is_regular_file(p / kRunMarker, ec))
      throw InputError(dir, "--out", "output folder '" + dir + "' is not a jeterosion run folder (it has no " +
                                         std::string(kRunMarker) + " marker), so --force does not replace it; "
                                         "remove it yourself or choose another --out");
    if (::access(dir.c_str(), W_OK) != 0)
      throw InputError(dir, "--out", "output folder '" + dir + "' is not writable");
    return;
  }
  // a new folder: the nearest existing ancestor must be a writable folder
  fs::path a = p.has_parent_path() ? p.parent_path() : fs::path(".");
  while (!a.empty() && !fs::exists(a, ec)) a = a.parent_path();
  if (a.empty()) a = ".";
  if (!fs::is_directory(a, ec))
    throw InputError(dir, "--out", "cannot create output folder '" + dir + "': '" + a.string() +
                                       "' is a plain file, not a folder; choose another --out");
  if (::access(a.c_str(), W_OK) != 0)
    throw InputError(dir, "--out", "cannot create output folder '" + dir + "': no write permission in '" +
                                       a.string() + "'; choose another --out");
}

void prepare_out(const std::string& dir, bool force, const std::string& scene) {
  validate_out(dir, force);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    fs::remove_all(dir, ec);  // validate_out found the run marker
    if (ec) throw InputError(dir, "--out", "cannot clear '" + dir + "': " + ec.message());
  }
  for (const char* sub : {"", "series", "frames", "plots", "snapshots"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw InputError(dir, "--out", "cannot create '" + (fs::path(dir) / sub).string() + "': " + ec.message());
  }
  io::write_file_atomic((fs::path(dir) / kRunMarker).string(),
                        std::string("jeterosion run folder (") + JE_VERSION + "); scene " + scene +
                            "\nThis marker lets `jeterosion run --force` replace this folder.\n");
}

// Memory the machine can give this process now: the smaller of MemAvailable (/proc/meminfo) and
// the room left under a cgroup v2 limit (containers). 0 when neither can be read.
double available_memory_bytes() {
  double avail = 0;
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kb = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) avail = double(kb) * 1024;
    }
    std::fclose(f);
  }
  auto read_num = [](const char* path) -> double {
    std::FILE* f = std::fopen(path, "r");
    if (!f) return -1;
    char b[64] = {};
    double v = -1;
    if (std::fgets(b, sizeof b, f) && b[0] >= '0' && b[0] <= '9') v = std::atof(b);
    std::fclose(f);
    return v;
  };
  const double max = read_num("/sys/fs/cgroup/memory.max"), cur = read_num("/sys/fs/cgroup/memory.current");
  if (max > 0 && cur >= 0) avail = avail > 0 ? std::min(avail, max - cur) : max - cur;
  return avail;
}

}  // namespace je::app::run_parts
