#include "render/plot.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "render/context.hpp"
#include "render/plot_plan.hpp"
#include "render/png.hpp"

namespace je::render {

namespace {

using namespace detail;

ImU32 col(std::uint32_t rgb, int a = 255) {
  return IM_COL32((rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255, a);
}

void text_at(ImDrawList* dl, ImFont* f, ImVec2 p, const std::string& s, ImU32 c = kInk) {
  dl->AddText(f, f->FontSize, p, c, s.c_str());
}

// Vertical text reading bottom to top, centred at c: laid out horizontally at a place that
// is surely on screen (so ImGui's coarse clipping keeps every glyph), then its vertices
// are rotated by -90 degrees and moved to c.
void text_vertical(ImDrawList* dl, ImFont* f, ImVec2 c, const std::string& s, float screen_w) {
  const ImVec2 sz = text_size(f, s);
  const ImVec2 tmp(screen_w / 2, c.y);
  const int v0 = dl->VtxBuffer.Size;
  dl->AddText(f, f->FontSize, ImVec2(tmp.x - sz.x / 2, tmp.y - sz.y / 2), kInk, s.c_str());
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - tmp.x, dy = p.y - tmp.y;
    p = ImVec2(c.x + dy, c.y - dx);
  }
}

void dashed(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 c, float thick) {
  constexpr float kOn = 9, kOff = 6;
  float phase = 0;  // distance into the current on+off period
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const ImVec2 a = pts[k - 1], b = pts[k];
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    float s = 0;
    while (s < len) {
      const bool on = phase < kOn;
      const float step = std::min(len - s, on ? kOn - phase : kOn + kOff - phase);
      if (on) {
        const float t0 = s / len, t1 = (s + step) / len;
        dl->AddLine(ImVec2(a.x + (b.x - a.x) * t0, a.y + (b.y - a.y) * t0),
                    ImVec2(a.x + (b.x - a.x) * t1, a.y + (b.y - a.y) * t1), c, thick);
      }
      s += step;
      phase += step;
      if (phase >= kOn + kOff) phase = 0;
    }
  }
}

// The colour `rgb` mixed with white: weight 1 keeps it, 0 gives white.
ImU32 lighter(std::uint32_t rgb, float keep) {
  auto mix = [&](int shift) { return static_cast<int>(std::lround(255 - keep * (255 - ((rgb >> shift) & 255)))); };
  return IM_COL32(mix(16), mix(8), mix(0), 255);
}

// An open marker: the outline of the filled shape on white (the point stays findable on lines).
void hollow_marker(ImDrawList* dl, PlotSeries::Marker m, ImVec2 p, ImU32 c) {
  const float r = kMarker, t = 1.8f;
  const ImU32 w = IM_COL32(255, 255, 255, 255);
  switch (m) {
    case PlotSeries::Square:
      dl->AddRectFilled(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), w);
      dl->AddRect(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), c, 0, 0, t);
      break;
    case PlotSeries::Triangle: {
      const ImVec2 a(p.x, p.y - 1.2f * r), b(p.x - 1.1f * r, p.y + 0.8f * r), d(p.x + 1.1f * r, p.y + 0.8f * r);
      dl->AddTriangleFilled(a, b, d, w);
      dl->AddTriangle(a, b, d, c, t);
      break;
    }
    case PlotSeries::Circle:
    case PlotSeries::Cross:  // a cross is open already: drawn as a ring
      dl->AddCircleFilled(p, r, w, 16);
      dl->AddCircle(p, r, c, 16, t);
      break;
    case PlotSeries::Diamond: {
      const ImVec2 a(p.x, p.y - 1.3f * r), b(p.x + r, p.y), d(p.x, p.y + 1.3f * r), e(p.x - r, p.y);
      dl->AddQuadFilled(a, b, d, e, w);
      dl->AddQuad(a, b, d, e, c, t);
      break;
    }
  }
}

void marker(ImDrawList* dl, PlotSeries::Marker m, ImVec2 p, ImU32 c) {
  const float r = kMarker;
  switch (m) {
    case PlotSeries::Square: dl->AddRectFilled(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), c); break;
    case PlotSeries::Triangle:
      dl->AddTriangleFilled(ImVec2(p.x, p.y - 1.2f * r), ImVec2(p.x - 1.1f * r, p.y + 0.8f * r),
                            ImVec2(p.x + 1.1f * r, p.y + 0.8f * r), c);
      break;
    case PlotSeries::Circle: dl->AddCircleFilled(p, r, c, 16); break;
    case PlotSeries::Cross:
      dl->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), c, 2.0f);
      dl->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), c, 2.0f);
      break;
    case PlotSeries::Diamond:
      dl->AddQuadFilled(ImVec2(p.x, p.y - 1.3f * r), ImVec2(p.x + r, p.y), ImVec2(p.x, p.y + 1.3f * r),
                        ImVec2(p.x - r, p.y), c);
      break;
  }
}

void draw_panel(ImDrawList* dl, const Plot& p, const PanelPlan& P, float screen_w) {
  Context& ctx = Context::instance();
  ImFont* font = ctx.font();
  ImFont* tfont = ctx.title_font();
  const PanelGeometry& g = P.g;
  const PixelRect& a = g.area;
  const ImVec2 amin(a.x, a.y), amax(a.x + a.w, a.y + a.h);
  const bool horiz = p.horizontal && !p.categories.empty();
  const double ncat = static_cast<double>(p.categories.size());

  // ---- grid, tick marks, texts ----
  for (auto& t : P.xt) {
    const float x = g.to_px_x(t.v);
    if (p.categories.empty() || horiz) dl->AddLine(ImVec2(x, a.y), ImVec2(x, a.y + a.h), kGrid);
    dl->AddLine(ImVec2(x, a.y + a.h), ImVec2(x, a.y + a.h + 5), kInk, 1.0f);
  }
  for (auto& t : P.yt) {
    const float y = g.to_px_y(t.v);
    if (!horiz) dl->AddLine(ImVec2(a.x, y), ImVec2(a.x + a.w, y), kGrid);
    dl->AddLine(ImVec2(a.x - 5, y), ImVec2(a.x, y), kInk, 1.0f);
  }
  for (const PlacedText& t : P.texts) {
    if (t.kind == TextBox::Legend) continue;
    if (t.vertical) text_vertical(dl, font, t.pos, t.s, screen_w);
    else text_at(dl, t.title_font ? tfont : font, t.pos, t.s);
  }

  // ---- data, clipped to the axes box ----
  dl->PushClipRect(amin, amax, true);
  for (double xv : p.vlines)
    if (std::isfinite(xv) && (!g.logx || xv > 0)) {
      const float x = g.to_px_x(xv);
      dashed(dl, {ImVec2(x, a.y), ImVec2(x, a.y + a.h)}, IM_COL32(110, 110, 110, 255), 1.2f);
    }
  int nbars = 0, bar_index = 0, nerr = 0, err_index = 0;
  auto dodged = [&](const PlotSeries& s) {
    return s.style != PlotSeries::Bars && (!s.yerr.empty() || (p.dodge_markers && s.style == PlotSeries::Markers));
  };
  for (const PlotSeries& s : p.series) {
    nbars += s.style == PlotSeries::Bars;
    nerr += dodged(s);
  }
  for (const PlotSeries& s : p.series) {
    const ImU32 c = col(s.rgb);
    std::vector<ImVec2> pts;
    std::vector<std::size_t> idx;
    float shift = 0;  // dodge of grouped error bars (or markers), px
    if (dodged(s) && nerr > 1) shift = (err_index++ - 0.5f * (nerr - 1)) * p.dodge_px;
    const float sx = p.dodge_vertical ? 0 : shift, sy = p.dodge_vertical ? -shift : 0;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      if (horiz) {
        pts.emplace_back(g.to_px_x(s.y[k]), g.to_px_y(ncat - 1 - s.x[k]));
      } else {
        if ((g.logx && s.x[k] <= 0) || (g.logy && s.y[k] <= 0)) continue;
        pts.emplace_back(g.to_px_x(s.x[k]) + sx, g.to_px_y(s.y[k]) + sy);
      }
      idx.push_back(k);
    }
    if (s.style == PlotSeries::Bars) {
      double spacing = p.categories.empty() ? INFINITY : 1.0;
      for (std::size_t k = 1; k < s.x.size(); ++k) spacing = std::min(spacing, std::abs(s.x[k] - s.x[k - 1]));
      if (!std::isfinite(spacing) || spacing <= 0) spacing = 1;
      const double group = 0.8 * spacing, width = group / std::max(1, nbars);
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const double xc = s.x[idx[k]] - group / 2 + (bar_index + 0.5) * width;
        if (horiz) {
          const float base = g.to_px_x(std::clamp(0.0, g.x0, g.x1));
          const float ya = g.to_px_y(ncat - 1 - xc + width / 2), yb = g.to_px_y(ncat - 1 - xc - width / 2);
          dl->AddRectFilled(ImVec2(std::min(base, pts[k].x), ya), ImVec2(std::max(base, pts[k].x), yb), c);
          pts[k].y = 0.5f * (ya + yb);
        } else {
          const float base = g.to_px_y(g.logy ? g.y0 : std::clamp(0.0, g.y0, g.y1));
          const float xa = g.to_px_x(xc - width / 2), xb = g.to_px_x(xc + width / 2);
          dl->AddRectFilled(ImVec2(xa, std::min(base, pts[k].y)), ImVec2(xb, std::max(base, pts[k].y)), c);
          pts[k].x = 0.5f * (xa + xb);  // error bars at the bar centre
        }
      }
      ++bar_index;
    }
    if (s.style == PlotSeries::Line || s.style == PlotSeries::LineMarkers)
      if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), c, 0, 2.0f);
    if (s.style == PlotSeries::Dashed) dashed(dl, pts, c, 2.0f);
    // Error bars of +- err per point, `w` px wide with caps `cap` px each side (dashed: the
    // bar, not its caps): the outer bar first (behind), 6 px in the series colour at 40 %, then
    // the inner one, 1.5 px in the series colour.
    auto error_bars = [&](const std::vector<double>& err, const std::vector<bool>& dash, ImU32 bc, float w, float cap,
                          float cap_w) {
      if (err.empty() || horiz) return;
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const double e = std::abs(err[idx[k]]), y = s.y[idx[k]];
        if (!std::isfinite(e) || e == 0) continue;
        const float ya = g.to_px_y(g.logy && y - e <= 0 ? g.y0 : y - e) + sy, yb = g.to_px_y(y + e) + sy;
        const float x = pts[k].x;
        if (!dash.empty() && dash[idx[k]]) dashed(dl, {ImVec2(x, ya), ImVec2(x, yb)}, bc, w);
        else dl->AddLine(ImVec2(x, ya), ImVec2(x, yb), bc, w);
        dl->AddLine(ImVec2(x - cap, ya), ImVec2(x + cap, ya), bc, cap_w);
        dl->AddLine(ImVec2(x - cap, yb), ImVec2(x + cap, yb), bc, cap_w);
      }
    };
    error_bars(s.yerr_outer, s.outer_dashed, lighter(s.rgb, 0.4f), 6.0f, 9.0f, 2.5f);
    error_bars(s.yerr, {}, c, 1.5f, 4.0f, 1.5f);
    if (s.style == PlotSeries::Markers || s.style == PlotSeries::LineMarkers)
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (!s.hollow.empty() && s.hollow[idx[k]]) hollow_marker(dl, s.marker, pts[k], c);
        else marker(dl, s.marker, pts[k], c);
      }
  }
  for (auto [x, y] : p.circles)
    if (std::isfinite(x) && std::isfinite(y) && (!g.logx || x > 0) && (!g.logy || y > 0))
      dl->AddCircle(ImVec2(g.to_px_x(x), g.to_px_y(y)), 8.0f, IM_COL32(230, 20, 20, 255), 24, 2.0f);
  dl->PopClipRect();
  dl->AddRect(ImVec2(amin.x - 0.5f, amin.y - 0.5f), ImVec2(amax.x + 0.5f, amax.y + 0.5f), kInk, 0, 0, 1.0f);

  // ---- legend ----
  if (P.legend) {
    const ImVec2 b0 = P.legend_pos;
    const float pad = 7, sample = 30, row = P.legend_row;
    dl->AddRectFilled(b0, ImVec2(b0.x + P.legend_w, b0.y + P.legend_h), IM_COL32(255, 255, 255, 235));
    dl->AddRect(b0, ImVec2(b0.x + P.legend_w, b0.y + P.legend_h), IM_COL32(160, 160, 160, 255));
    for (std::size_t k = 0; k < P.named.size(); ++k) {
      const PlotSeries& s = *P.named[k];
      const ImU32 c = col(s.rgb);
      const float y = b0.y + pad + row * k + font->FontSize / 2;
      const ImVec2 l0(b0.x + pad, y), l1(b0.x + pad + sample, y);
      switch (s.style) {
        case PlotSeries::Line: dl->AddLine(l0, l1, c, 2.0f); break;
        case PlotSeries::Dashed: dashed(dl, {l0, l1}, c, 2.0f); break;
        case PlotSeries::Markers: marker(dl, s.marker, ImVec2(l0.x + sample / 2, y), c); break;
        case PlotSeries::LineMarkers:
          dl->AddLine(l0, l1, c, 2.0f);
          marker(dl, s.marker, ImVec2(l0.x + sample / 2, y), c);
          break;
        case PlotSeries::Bars: dl->AddRectFilled(ImVec2(l0.x + 6, y - 5), ImVec2(l1.x - 6, y + 5), c); break;
      }
      text_at(dl, font, ImVec2(l1.x + 6, std::round(y - font->FontSize / 2)), s.name);
    }
  }
}

}  // namespace

Image render_figure(const Figure& f) {
  const std::vector<PanelPlan> plans = plan_figure(f);
  Context& ctx = Context::instance();
  ctx.begin_frame(f.w, f.h, Rgb{255, 255, 255});
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  for (std::size_t k = 0; k < f.panels.size(); ++k) draw_panel(dl, f.panels[k], plans[k], static_cast<float>(f.w));
  return ctx.end_frame();
}

void save_figure(const Figure& f, const std::string& path) { write_png(path, render_figure(f)); }

}  // namespace je::render
