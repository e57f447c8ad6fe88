#pragma once
// PNG files through libpng. Writing uses zlib level 1 and PNG_FILTER_NONE by default:
// 4x faster than libpng's default (level 6, adaptive filters) for ~2x the size of a
// rendered frame (docs/rendering.md: 17 ms vs 72 ms at 1024x768).
#include <string>

#include "render/image.hpp"

namespace je::render {

// Writes path + ".tmp" and renames it, so a crash never leaves a half-written frame.
// Throws std::runtime_error naming the file on any failure.
void write_png(const std::string& path, const Image& img, int level = 1);

// Reads any PNG (palette, grey, 16-bit, alpha are converted) to 8-bit RGB, row 0 = top.
// Throws std::runtime_error naming the file when it cannot be read.
Image read_png(const std::string& path);

}  // namespace je::render
