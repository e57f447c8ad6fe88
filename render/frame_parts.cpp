// Frame pieces: marks of a view, first-mover labels, colour bars (render/frame_parts.hpp), and
// what a frame's grains and field show: grain colour scales, units, themes, field selection.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/frame_parts.hpp"
#include "render/ticks.hpp"
#include "sim/view.hpp"  // je::InputError (render/ includes no other sim header)

namespace je::render {
namespace detail {

void text_vertical(ImDrawList* dl, ImFont* f, ImVec2 c, ImU32 colour, const char* s, float screen_w) {
  const ImVec2 sz = text_size(f, s);
  const ImVec2 tmp(screen_w / 2, c.y);
  const int v0 = dl->VtxBuffer.Size;
  dl->AddText(f, f->FontSize, ImVec2(tmp.x - sz.x / 2, tmp.y - sz.y / 2), colour, s);
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - tmp.x, dy = p.y - tmp.y;
    p = ImVec2(c.x + dy, c.y - dx);
  }
}

Marks marks_of(const FrameView& v) {
  Marks m;
  for (const DiskDraw& d : v.disks) {
    m.grains |= d.kind == DiskKind::Grain;
    m.prominent |= d.prominent;
    m.movers |= d.first_mover && d.kind == DiskKind::Grain;
    m.any_surface |= d.surface;
  }
  m.nozzles = !v.nozzles.empty();
  return m;
}

// The first movers in onset order (rank; unknown ranks last, by id).
std::vector<const DiskDraw*> first_movers(const FrameView& v) {
  std::vector<const DiskDraw*> out;
  for (const DiskDraw& d : v.disks)
    if (d.kind == DiskKind::Grain && d.first_mover) out.push_back(&d);
  std::stable_sort(out.begin(), out.end(), [](const DiskDraw* a, const DiskDraw* b) {
    const int ra = a->first_mover_rank > 0 ? a->first_mover_rank : 1 << 30;
    const int rb = b->first_mover_rank > 0 ? b->first_mover_rank : 1 << 30;
    return ra != rb ? ra < rb : a->id < b->id;
  });
  return out;
}

std::string mover_label(const DiskDraw& d) {
  char b[96];
  if (d.first_mover_rank > 0)
    std::snprintf(b, sizeof b, "%d: grain %u, %.3f s", d.first_mover_rank, d.id, d.first_mover_time);
  else
    std::snprintf(b, sizeof b, "grain %u", d.id);
  return b;
}

// Finite min and max of a field (for the colour bar's clipping triangles).
bool field_extent(const FieldView& f, float* lo, float* hi) {
  const std::size_t n = std::min(f.data.size(), static_cast<std::size_t>(f.nx) * f.ny);
  float a = INFINITY, b = -INFINITY;
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(f.data[k])) { a = std::min(a, f.data[k]); b = std::max(b, f.data[k]); }
  *lo = a;
  *hi = b;
  return a <= b;
}

// A vertical colour bar with ticks, a two-line title above it and a triangle at each end
// whose values fall outside [lo, hi] in this frame (the colour of that end: "clipped").
void colour_bar(ImDrawList* dl, ImFont* font, const PixelRect& b, const Colormap& map, ColourRange r,
                bool clip_lo, bool clip_hi, const std::string& title1, const std::string& title2, ImU32 ink) {
  for (int k = 0; k < 256; ++k) {
    const float ya = b.y + b.h * (255 - k) / 256.0f, yb = b.y + b.h * (256 - k) / 256.0f;
    dl->AddRectFilled(ImVec2(b.x, ya), ImVec2(b.x + b.w, yb), col(map.lut[k]));
  }
  dl->AddRect(ImVec2(b.x - 1, b.y - 1), ImVec2(b.x + b.w + 1, b.y + b.h + 1), ink);
  const float a = FrameRenderer::kClipArrow;
  if (clip_hi) {
    dl->AddTriangleFilled(ImVec2(b.x - 1, b.y - 2), ImVec2(b.x + b.w + 1, b.y - 2), ImVec2(b.x + b.w / 2, b.y - 2 - a),
                          col(map.lut[255]));
    dl->AddTriangle(ImVec2(b.x - 1, b.y - 2), ImVec2(b.x + b.w + 1, b.y - 2), ImVec2(b.x + b.w / 2, b.y - 2 - a), ink);
  }
  if (clip_lo) {
    const float y = b.y + b.h + 2;
    dl->AddTriangleFilled(ImVec2(b.x - 1, y), ImVec2(b.x + b.w + 1, y), ImVec2(b.x + b.w / 2, y + a), col(map.lut[0]));
    dl->AddTriangle(ImVec2(b.x - 1, y), ImVec2(b.x + b.w + 1, y), ImVec2(b.x + b.w / 2, y + a), ink);
  }
  const std::vector<double> ticks = nice_ticks(r.lo, r.hi, std::max(2, static_cast<int>(b.h / 40)));
  const std::vector<std::string> labels = format_ticks(ticks);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const double t = ticks[k];
    const float y = b.y + b.h * static_cast<float>(1.0 - (t - r.lo) / (r.hi - r.lo));
    dl->AddLine(ImVec2(b.x + b.w, y), ImVec2(b.x + b.w + 4, y), ink, 1.0f);
    const std::string& lab = labels[k];
    text(dl, font, ImVec2(b.x + b.w + 6, std::round(y - font->FontSize / 2)), ink, lab.c_str());
  }
  const float ty = b.y - a - 4 - 2 * font->FontSize - 2;
  text(dl, font, ImVec2(b.x - 2, ty), ink, title1.c_str());
  text(dl, font, ImVec2(b.x - 2, ty + font->FontSize + 1), ink, title2.c_str());
}

}  // namespace detail

ColourRange grain_scale(const FrameView& v, const std::string& mode) {
  double dsum = 0, vmax = 0;
  int n = 0;
  for (const DiskDraw& d : v.disks)
    if (d.kind == DiskKind::Grain || mode == "hydraulic_force") {
      dsum += 2.0 * d.r;
      ++n;
      vmax = std::max<double>(vmax, grain_value(d, mode));
    }
  const double D = n ? dsum / n : 0;
  const double U = v.reference_velocity;
  double hi = 0;
  if (mode == "displacement") hi = D;
  else if (mode == "speed") hi = U > 0 ? 0.1 * U : std::sqrt(9.81 * D);
  else if (mode == "hydraulic_force") hi = (U > 0 && v.fluid_density > 0) ? 0.1 * v.fluid_density * U * U * D : 0;
  if (!(hi > 0)) hi = vmax;  // no scale in the view: this frame's largest value
  if (!(hi > 0)) hi = 1;
  return {0.0f, static_cast<float>(hi)};
}

float grain_value(const DiskDraw& d, const std::string& mode) {
  if (mode == "displacement") return d.displacement;
  if (mode == "speed") return d.speed;
  if (mode == "hydraulic_force") return std::hypot(d.hfx, d.hfy);
  return 0;
}

std::string grain_unit(const std::string& mode) {
  if (mode == "displacement") return "m";
  if (mode == "speed") return "m/s";
  if (mode == "hydraulic_force") return "N/m";
  return "";
}

const Theme& theme_for(const std::string& name) {
  static const Theme dark{FrameRenderer::kBackground, {235, 235, 235}, {200, 200, 200}, {48, 52, 60}};
  static const Theme light{FrameRenderer::kPaper, {20, 20, 20}, {60, 60, 60}, {235, 235, 235}};
  if (name == "dark") return dark;
  if (name == "light") return light;
  throw InputError("render", "output.theme", "unknown theme '" + name + "' (expected dark or light)");
}

const FieldView& select_field(const FrameView& v, const std::string& name) {
  if (name == "speed" || name == kHotSpotsFrame) return v.speed;
  if (name == "pressure") return v.pressure;
  if (name == "vorticity") return v.vorticity;
  if (name == "shear") return v.shear;
  if (name == "ux") return v.ux;
  if (name == "uy") return v.uy;
  throw InputError("render", "output.frames",
                   "unknown field '" + name + "' (expected " + field_names_joined() + ", or hot_spots)");
}

}  // namespace je::render
