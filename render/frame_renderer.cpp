#include "render/frame_renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/colormap.hpp"
#include "render/context.hpp"
#include "render/disk_layer.hpp"
#include "render/field_layer.hpp"
#include "render/gl_program.hpp"
#include "render/ticks.hpp"

namespace je::render {

namespace {

ImU32 col(Rgb c, int a = 255) { return IM_COL32(c.r, c.g, c.b, a); }

void set4(float* d, Rgb c, float a = 1) {
  d[0] = c.r / 255.0f; d[1] = c.g / 255.0f; d[2] = c.b / 255.0f; d[3] = a;
}

Rgb lerp(Rgb a, Rgb b, float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  auto m = [t](int x, int y) { return static_cast<std::uint8_t>(std::lround(x + (y - x) * t)); };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

// Text in a given font at its native size (crisp; no scaling of the atlas).
void text(ImDrawList* dl, ImFont* f, ImVec2 p, ImU32 c, const char* s) {
  dl->AddText(f, f->FontSize, p, c, s);
}

ImVec2 text_size(ImFont* f, const char* s) {
  return f->CalcTextSizeA(f->FontSize, 1e9f, 0.0f, s);
}

}  // namespace

const FieldView& select_field(const FrameView& v, const std::string& name) {
  if (name == "speed") return v.speed;
  if (name == "pressure") return v.pressure;
  if (name == "vorticity") return v.vorticity;
  if (name == "ux") return v.ux;
  if (name == "uy") return v.uy;
  throw InputError("render", "output.field",
                   "unknown field '" + name + "' (expected speed, pressure, vorticity, ux or uy)");
}

FrameRenderer::FrameRenderer(int w, int h) : w_(w), h_(h) {
  if (w < 64 || h < 64 || w > 16384 || h > 16384)
    throw InputError("render", "output.size", "frame size must be between 64 and 16384 pixels");
  Context& ctx = Context::instance();
  ctx.begin_frame(w_, h_, kBackground);  // context current for GL object creation
  field_ = std::make_unique<FieldLayer>();
  disks_ = std::make_unique<DiskLayer>();
  ctx.end_frame();
}

FrameRenderer::~FrameRenderer() = default;

FrameLayout FrameRenderer::layout(const FrameView& v, const FrameStyle& s) const {
  if (!(v.lx > 0) || !(v.ly > 0))
    throw InputError("render", "domain", "frame has no domain size (lx, ly must be > 0)");
  const float title_h = 36, label_h = 28, bar_area = 130;
  const float left = s.axes ? 64.0f : 10.0f, bottom_axis = s.axes ? 40.0f : 6.0f;
  const float x0 = left, x1 = static_cast<float>(w_) - bar_area;
  const float y0 = title_h + 6, y1 = static_cast<float>(h_) - label_h - bottom_axis;
  FrameLayout L;
  const double scale = std::max(1e-9, std::min((x1 - x0) / v.lx, (y1 - y0) / v.ly));
  const float fw = std::max(1.0f, std::round(static_cast<float>(v.lx * scale)));
  L.px_per_m = fw / v.lx;
  const float fh = std::max(1.0f, std::round(static_cast<float>(v.ly * L.px_per_m)));
  L.field = {std::round(x0 + (x1 - x0 - fw) / 2), std::round(y0 + (y1 - y0 - fh) / 2), fw, fh};
  L.title = {0, std::max(0.0f, L.field.y - title_h - 2), static_cast<float>(w_), title_h};
  // the label sits under the domain (and its axis), not at the far bottom of a letterbox
  L.label = {0, std::min(static_cast<float>(h_) - label_h, L.field.y + fh + bottom_axis + 2),
             static_cast<float>(w_), label_h};
  const float bar_h = std::min(y1 - y0, std::max(fh, 160.0f));
  L.colour_bar = {L.field.x + fw + 24, std::round(L.field.y + (fh - bar_h) / 2), 20, bar_h};
  return L;
}

Image FrameRenderer::render(const FrameView& v, const FrameStyle& s) {
  const FieldView& f = select_field(v, s.field);
  const FrameLayout L = layout(v, s);
  const Colormap& map = colormap_for(s.field);
  ColourRange range{s.lo, s.hi};
  if (!range.valid()) range = fix_range(f, s.field);
  if (!range.valid()) range = is_diverging(s.field) ? ColourRange{-1, 1} : ColourRange{0, 1};

  Context& ctx = Context::instance();
  ctx.begin_frame(w_, h_, kBackground);
  const PixelRect& fr = L.field;

  // ---- GL layers: field, then disks (scissored to the domain) ----
  glEnable(GL_SCISSOR_TEST);
  glScissor(static_cast<GLint>(fr.x), static_cast<GLint>(h_ - fr.y - fr.h),
            static_cast<GLsizei>(fr.w), static_cast<GLsizei>(fr.h));
  if (f.empty()) {
    glClearColor(48 / 255.0f, 52 / 255.0f, 60 / 255.0f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
  } else {
    field_->draw(f, map, range.lo, range.hi, fr, w_, h_, kSolid);
  }

  float grain_ref = s.grain_speed_ref_mps;
  if (!(grain_ref > 0))
    for (const DiskDraw& d : v.disks)
      if (d.kind == DiskKind::Grain) grain_ref = std::max(grain_ref, d.speed);
  std::vector<DiskInstance> inst;
  inst.reserve(v.disks.size() + 8);
  std::vector<const DiskDraw*> first_movers;
  for (const DiskDraw& d : v.disks) {
    DiskInstance k;
    k.cx = L.to_px_x(d.x);
    k.cy = L.to_px_y(d.y);
    k.radius = static_cast<float>(d.r * L.px_per_m);
    if (d.kind == DiskKind::Obstacle) {
      k.ring = std::clamp(k.radius * 0.15f, 1.0f, 2.0f);
      set4(k.fill, kObstacleFill);
      set4(k.line, kObstacleLine);
      inst.push_back(k);
      continue;
    }
    if (!s.draw_grains) continue;
    k.ring = std::clamp(k.radius * 0.2f, 1.0f, 1.5f);
    set4(k.fill, lerp(kGrainRest, kGrainFast, grain_ref > 0 ? d.speed / grain_ref : 0.0f));
    set4(k.line, kGrainLine);
    inst.push_back(k);
  }
  if (s.draw_grains) {  // markers after all grains, so neighbours never hide them
    for (const DiskDraw& d : v.disks) {
      if (d.kind != DiskKind::Grain) continue;
      const float cx = L.to_px_x(d.x), cy = L.to_px_y(d.y), r = static_cast<float>(d.r * L.px_per_m);
      if (d.prominent) {
        DiskInstance k{cx, cy, r + kProminentGap, kProminentWidth};
        set4(k.line, kProminent);
        inst.push_back(k);
      }
      if (d.first_mover) {
        DiskInstance k{cx, cy, r + kFirstMoverGap, kFirstMoverWidth};
        set4(k.line, kFirstMover);
        inst.push_back(k);
        first_movers.push_back(&d);
      }
    }
  }
  disks_->draw(inst, w_, h_);
  glDisable(GL_SCISSOR_TEST);

  // ---- ImGui overlay: vectors, nozzles, text, colour bar, axes ----
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  ImFont* font = ctx.font();
  ImFont* tfont = ctx.title_font();
  dl->PushClipRect(ImVec2(fr.x, fr.y), ImVec2(fr.x + fr.w, fr.y + fr.h), false);
  if (s.arrows && !v.ux.empty() && !v.uy.empty() && v.ux.nx == v.uy.nx && v.ux.ny == v.uy.ny) {
    const int nx = v.ux.nx, ny = v.ux.ny;
    const float sp = static_cast<float>(std::max(6, s.arrow_spacing_px));
    const double cell_x = v.lx / nx, cell_y = v.ly / ny;
    struct Arrow { float x, y, ux, uy, speed; };
    std::vector<Arrow> arrows;
    float umax = 0;
    for (float py = fr.y + sp / 2; py < fr.y + fr.h; py += sp)
      for (float px = fr.x + sp / 2; px < fr.x + fr.w; px += sp) {
        const double xm = (px - fr.x) / L.px_per_m, ym = (fr.y + fr.h - py) / L.px_per_m;
        const int i = std::clamp(static_cast<int>(xm / cell_x), 0, nx - 1);
        const int j = std::clamp(static_cast<int>(ym / cell_y), 0, ny - 1);
        const std::size_t k = static_cast<std::size_t>(j) * nx + i;
        if (k >= v.ux.data.size() || k >= v.uy.data.size()) continue;
        const float a = v.ux.data[k], b = v.uy.data[k];
        if (!std::isfinite(a) || !std::isfinite(b)) continue;
        const float sp_mps = std::sqrt(a * a + b * b);
        umax = std::max(umax, sp_mps);
        arrows.push_back({px, py, a, b, sp_mps});
      }
    float ref = s.arrow_ref_mps;
    if (!(ref > 0)) ref = (s.field == "speed" && s.hi > s.lo) ? s.hi : umax;
    if (ref > 0) {
      const ImU32 ac = IM_COL32(255, 255, 255, 220);
      for (const Arrow& a : arrows) {
        const float len = std::min(1.5f * sp, 0.9f * sp * a.speed / ref);
        if (len < 2.0f) continue;
        const float dxn = a.ux / a.speed, dyn = -a.uy / a.speed;  // screen y is down
        const ImVec2 p0(a.x - 0.5f * len * dxn, a.y - 0.5f * len * dyn);
        const ImVec2 p1(a.x + 0.5f * len * dxn, a.y + 0.5f * len * dyn);
        const float hl = std::min(6.0f, 0.35f * len), hw = 0.5f * hl;
        const ImVec2 base(p1.x - hl * dxn, p1.y - hl * dyn);
        dl->AddLine(p0, base, ac, 1.2f);
        dl->AddTriangleFilled(p1, ImVec2(base.x - hw * dyn, base.y + hw * dxn),
                              ImVec2(base.x + hw * dyn, base.y - hw * dxn), ac);
      }
    }
  }
  for (const DiskDraw* d : first_movers) {
    const float cx = L.to_px_x(d->x), cy = L.to_px_y(d->y);
    const float a = std::max(3.0f, static_cast<float>(d->r * L.px_per_m) * 0.7f);
    dl->AddLine(ImVec2(cx - a, cy - a), ImVec2(cx + a, cy + a), col(kFirstMover), 2.0f);
    dl->AddLine(ImVec2(cx - a, cy + a), ImVec2(cx + a, cy - a), col(kFirstMover), 2.0f);
  }
  dl->PopClipRect();
  for (const Segment& n : v.nozzles)
    dl->AddLine(ImVec2(L.to_px_x(n.x0), L.to_px_y(n.y0)), ImVec2(L.to_px_x(n.x1), L.to_px_y(n.y1)),
                col(kNozzle), 5.0f);
  dl->AddRect(ImVec2(fr.x - 1, fr.y - 1), ImVec2(fr.x + fr.w + 1, fr.y + fr.h + 1),
              IM_COL32(200, 200, 200, 255));

  const ImU32 tc = IM_COL32(235, 235, 235, 255);
  char buf[512];
  {
    std::string t = (v.scene_name.empty() ? std::string("jeterosion") : v.scene_name) + "  -  " +
                    s.field + (f.unit.empty() ? std::string() : " (" + f.unit + ")");
    text(dl, tfont, ImVec2(fr.x, L.title.y + std::round((L.title.h - tfont->FontSize) / 2)), tc, t.c_str());
  }
  std::snprintf(buf, sizeof buf, "t = %.4f s    U_in = %.3f m/s    effects: %s", v.time_s,
                v.inlet_velocity, v.effects.empty() ? "-" : v.effects.c_str());
  text(dl, font, ImVec2(fr.x, L.label.y + std::round((L.label.h - font->FontSize) / 2)), tc, buf);

  if (!f.empty()) {
    const PixelRect& b = L.colour_bar;
    for (int k = 0; k < 256; ++k) {
      const float ya = b.y + b.h * (255 - k) / 256.0f, yb = b.y + b.h * (256 - k) / 256.0f;
      dl->AddRectFilled(ImVec2(b.x, ya), ImVec2(b.x + b.w, yb), col(map.lut[k]));
    }
    dl->AddRect(ImVec2(b.x - 1, b.y - 1), ImVec2(b.x + b.w + 1, b.y + b.h + 1), tc);
    for (double t : nice_ticks(range.lo, range.hi, 6)) {
      const float y = b.y + b.h * static_cast<float>(1.0 - (t - range.lo) / (range.hi - range.lo));
      dl->AddLine(ImVec2(b.x + b.w, y), ImVec2(b.x + b.w + 5, y), tc, 1.0f);
      const std::string lab = format_tick(t);
      text(dl, font, ImVec2(b.x + b.w + 8, y - font->FontSize / 2), tc, lab.c_str());
    }
    const std::string unit = f.unit.empty() ? s.field : f.unit;
    const ImVec2 us = text_size(font, unit.c_str());
    text(dl, font, ImVec2(b.x + b.w / 2 - us.x / 2, b.y - font->FontSize - 6), tc, unit.c_str());
  }

  if (s.axes) {
    for (double t : nice_ticks(0, v.lx, std::max(2, static_cast<int>(fr.w / 90)))) {
      const float x = L.to_px_x(t), y = fr.y + fr.h + 1;
      dl->AddLine(ImVec2(x, y), ImVec2(x, y + 5), tc, 1.0f);
      const std::string lab = format_tick(t);
      const ImVec2 ts = text_size(font, lab.c_str());
      text(dl, font, ImVec2(x - ts.x / 2, y + 7), tc, lab.c_str());
    }
    for (double t : nice_ticks(0, v.ly, std::max(2, static_cast<int>(fr.h / 70)))) {
      const float y = L.to_px_y(t), x = fr.x - 1;
      dl->AddLine(ImVec2(x - 5, y), ImVec2(x, y), tc, 1.0f);
      const std::string lab = format_tick(t);
      const ImVec2 ts = text_size(font, lab.c_str());
      text(dl, font, ImVec2(x - 8 - ts.x, y - ts.y / 2), tc, lab.c_str());
    }
    const ImVec2 xs = text_size(font, "x (m)");
    text(dl, font, ImVec2(fr.x + fr.w - xs.x, fr.y + fr.h + 8 + font->FontSize), tc, "x (m)");
    text(dl, font, ImVec2(std::max(2.0f, fr.x - 60), fr.y - font->FontSize - 4), tc, "y (m)");
  }
  return ctx.end_frame();
}

}  // namespace je::render
