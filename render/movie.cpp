#include "render/movie.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace je::render {

namespace {
// Single-quoted for /bin/sh: ' becomes '\''.
std::string sh_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int fail(int rc, const std::string& msg, std::string* out) {
  if (out) *out = msg;
  std::cerr << "jeterosion movie: " << msg << "\n";
  return rc;
}
}  // namespace

std::string frame_filename(const std::string& field, int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%05d.png", index);
  return field + buf;
}

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::filesystem::path p = std::filesystem::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && !std::filesystem::is_directory(p)) return p.string();
  }
  return "";
}

int make_movie(const std::string& frames_dir, const std::string& field, const std::string& out_mp4,
               int fps, std::string* message) {
  try {
    const std::string ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty())
      return fail(2, "ffmpeg not found; install it with `apt-get install ffmpeg` and run "
                     "`jeterosion movie RUNDIR`", message);
    if (fps <= 0 || fps > 240) return fail(2, "fps must be in 1..240", message);
    namespace fs = std::filesystem;
    // ffmpeg's image2 demuxer starts at the lowest index in 0..4; find it ourselves so a
    // run whose first frame is numbered later still works.
    int first = -1;
    for (int k = 0; k <= 1000 && first < 0; ++k)
      if (fs::exists(fs::path(frames_dir) / frame_filename(field, k))) first = k;
    if (first < 0)
      return fail(3, "no frames " + (fs::path(frames_dir) / (field + "_NNNNN.png")).string() +
                         " found (was output.frames enabled for field '" + field + "'?)", message);
    const std::string pattern = (fs::path(frames_dir) / (field + "_%05d.png")).string();
    const std::string cmd = sh_quote(ffmpeg) + " -y -loglevel error -framerate " + std::to_string(fps) +
                            " -start_number " + std::to_string(first) + " -i " + sh_quote(pattern) +
                            " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p " +
                            "-movflags +faststart " + sh_quote(out_mp4) + " </dev/null";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) return fail(4, "ffmpeg failed (status " + std::to_string(rc) + "): " + cmd, message);
    if (message) *message = "wrote " + out_mp4;
    return 0;
  } catch (const std::exception& e) {
    return fail(5, std::string("movie failed: ") + e.what(), message);
  }
}

}  // namespace je::render
