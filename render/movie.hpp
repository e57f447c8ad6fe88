#pragma once
// Movies: frames/<field>_<index>.png (5-digit zero-padded index) -> H.264 MP4 via ffmpeg.
// ffmpeg is optional: without it make_movie explains how to get one and returns non-zero;
// it never throws (a missing movie must not fail a finished run).
#include <string>

namespace je::render {

// "speed", 7 -> "speed_00007.png": the frame naming make_movie expects.
std::string frame_filename(const std::string& field, int index);
// The first executable named `name` in $PATH, or "" when none.
std::string find_on_path(const std::string& name);

// Assembles frames_dir/<field>_%05d.png into out_mp4 (libx264, yuv420p, dimensions padded
// to even, `fps` frames per second). Returns 0 on success; otherwise non-zero, with the
// reason written to *message when given (and to stderr).
int make_movie(const std::string& frames_dir, const std::string& field, const std::string& out_mp4,
               int fps, std::string* message = nullptr);

}  // namespace je::render
