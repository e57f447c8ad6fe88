#include "render/png.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sim/io/files.hpp"  // the checked atomic writer (no simulation state)

namespace je::render {

namespace {

[[noreturn]] void png_fail(png_structp png, png_const_charp msg) {
  auto* err = static_cast<std::string*>(png_get_error_ptr(png));
  if (err) *err = msg;
  png_longjmp(png, 1);
}

void png_warn(png_structp, png_const_charp) {}

// The encoded bytes go to memory, then to the disk through the one checked atomic writer
// (sim/io/files.hpp). No exception may cross libpng's C frames: a failed append is recorded.
struct MemoryOut {
  std::string bytes;
  bool failed = false;
};
void png_write_mem(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<MemoryOut*>(png_get_io_ptr(png));
  if (out->failed) return;
  try {
    out->bytes.append(reinterpret_cast<const char*>(data), n);
  } catch (...) {
    out->failed = true;
  }
}
void png_flush_mem(png_structp) {}

// Everything that touches setjmp lives here, with no C++ objects needing destructors
// on the stack between setjmp and the libpng calls (longjmp skips destructors).
bool encode(MemoryOut* out, const Image& img, int level, std::string* err,
            png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, png_fail, png_warn);
  if (!png) { *err = "png_create_write_struct failed"; return false; }
  png_infop info = png_create_info_struct(png);
  if (!info) { png_destroy_write_struct(&png, nullptr); *err = "out of memory"; return false; }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, png_write_mem, png_flush_mem);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, img.w, img.h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::string& path, const Image& img, int level) {
  if (img.w <= 0 || img.h <= 0 ||
      img.rgb.size() != static_cast<std::size_t>(img.w) * img.h * 3)
    throw std::runtime_error("write_png " + path + ": image size does not match its buffer");
  std::vector<png_bytep> rows(img.h);
  for (int y = 0; y < img.h; ++y)
    rows[y] = const_cast<png_bytep>(img.rgb.data() + static_cast<std::size_t>(y) * img.w * 3);
  MemoryOut out;
  out.bytes.reserve(static_cast<std::size_t>(img.w) * img.h + 1024);
  std::string err;
  const bool ok = encode(&out, img, level < 0 ? 0 : (level > 9 ? 9 : level), &err, rows.data());
  if (!ok || out.failed)
    throw std::runtime_error("write_png " + path + ": " + (out.failed ? std::string("out of memory") : err));
  try {
    io::write_file_atomic(path, out.bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("write_png " + path + ": " + e.what());
  }
}

Image read_png(const std::string& path) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str()))
    throw std::runtime_error("read_png " + path + ": " + pi.message);
  pi.format = PNG_FORMAT_RGB;
  Image img(static_cast<int>(pi.width), static_cast<int>(pi.height));
  if (!png_image_finish_read(&pi, nullptr, img.rgb.data(), 0, nullptr)) {
    std::string msg = pi.message;
    png_image_free(&pi);
    throw std::runtime_error("read_png " + path + ": " + msg);
  }
  return img;
}

}  // namespace je::render
