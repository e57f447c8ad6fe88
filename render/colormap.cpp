#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace je::render {

namespace {

Colormap make_viridis() {
  // matplotlib viridis at t = k/8 (the 9-class palette #440154 ... #fde725).
  static constexpr int kAnchor[9][3] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},
                                        {49, 104, 142}, {38, 130, 142}, {31, 158, 137},
                                        {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
  Colormap m;
  for (int i = 0; i < 256; ++i) {
    const double s = i / 255.0 * 8.0;
    const int k = std::min(7, static_cast<int>(s));
    const double f = s - k;
    auto mix = [&](int c) {
      return static_cast<std::uint8_t>(
          std::lround(kAnchor[k][c] * (1 - f) + kAnchor[k + 1][c] * f));
    };
    m.lut[i] = {mix(0), mix(1), mix(2)};
  }
  return m;
}

// ---- Moreland (2009) Msh space: sRGB -> linear -> XYZ (D65) -> CIELAB -> (M, s, h) ----
struct Msh { double m, s, h; };
constexpr double kXn = 0.9505, kYn = 1.0, kZn = 1.089;  // Moreland's reference white

double to_linear(double c) { return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92; }
double to_srgb(double c) { return c > 0.0031308 ? 1.055 * std::pow(c, 1 / 2.4) - 0.055 : 12.92 * c; }
double lab_f(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }
double lab_finv(double t) { return t > 0.206893 ? t * t * t : (t - 16.0 / 116.0) / 7.787; }

Msh rgb_to_msh(double r8, double g8, double b8) {
  const double r = to_linear(r8 / 255), g = to_linear(g8 / 255), b = to_linear(b8 / 255);
  const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
  const double L = 116 * lab_f(y / kYn) - 16;
  const double a = 500 * (lab_f(x / kXn) - lab_f(y / kYn));
  const double bb = 200 * (lab_f(y / kYn) - lab_f(z / kZn));
  const double m = std::sqrt(L * L + a * a + bb * bb);
  return {m, m > 0 ? std::acos(L / m) : 0, std::atan2(bb, a)};
}

Rgb msh_to_rgb(Msh c) {
  const double L = c.m * std::cos(c.s);
  const double a = c.m * std::sin(c.s) * std::cos(c.h);
  const double b = c.m * std::sin(c.s) * std::sin(c.h);
  const double fy = (L + 16) / 116;
  const double x = kXn * lab_finv(fy + a / 500), y = kYn * lab_finv(fy),
               z = kZn * lab_finv(fy - b / 200);
  const double rl = 3.2406 * x - 1.5372 * y - 0.4986 * z;
  const double gl = -0.9689 * x + 1.8758 * y + 0.0415 * z;
  const double bl = 0.0557 * x - 0.2040 * y + 1.0570 * z;
  auto q = [](double v) {
    const double s = std::clamp(to_srgb(std::clamp(v, 0.0, 1.0)), 0.0, 1.0);
    return static_cast<std::uint8_t>(std::lround(s * 255));
  };
  return {q(rl), q(gl), q(bl)};
}

double adjust_hue(Msh sat, double m_unsat) {
  constexpr double kPi = 3.14159265358979323846;
  if (sat.m >= m_unsat) return sat.h;
  const double spin = sat.s * std::sqrt(m_unsat * m_unsat - sat.m * sat.m) / (sat.m * std::sin(sat.s));
  return sat.h > -kPi / 3 ? sat.h + spin : sat.h - spin;
}

Rgb diverging(Msh c1, Msh c2, double t) {
  constexpr double kPi = 3.14159265358979323846;
  if (c1.s > 0.05 && c2.s > 0.05 && std::abs(c1.h - c2.h) > kPi / 3) {
    const double mid = std::max({c1.m, c2.m, 88.0});  // white-ish centre, Moreland's M = 88
    if (t < 0.5) { c2 = {mid, 0, 0}; t *= 2; }
    else { c1 = {mid, 0, 0}; t = 2 * t - 1; }
  }
  if (c1.s < 0.05 && c2.s > 0.05) c1.h = adjust_hue(c2, c1.m);
  else if (c2.s < 0.05 && c1.s > 0.05) c2.h = adjust_hue(c1, c2.m);
  return msh_to_rgb({c1.m + t * (c2.m - c1.m), c1.s + t * (c2.s - c1.s), c1.h + t * (c2.h - c1.h)});
}

Colormap make_coolwarm() {
  const Msh blue = rgb_to_msh(59, 76, 192), red = rgb_to_msh(180, 4, 38);
  Colormap m;
  for (int i = 0; i < 256; ++i) m.lut[i] = diverging(blue, red, i / 255.0);
  return m;
}

}  // namespace

const Colormap& viridis() {
  static const Colormap m = make_viridis();
  return m;
}

const Colormap& coolwarm() {
  static const Colormap m = make_coolwarm();
  return m;
}

const Colormap& greys() {
  static const Colormap m = [] {
    Colormap g;
    for (int i = 0; i < 256; ++i) {
      const auto v = static_cast<std::uint8_t>(std::lround(40 + (230 - 40) * i / 255.0));
      g.lut[i] = {v, v, v};
    }
    return g;
  }();
  return m;
}

const Colormap& grain_map() {
  // three anchors, linear in sRGB: pale cream (rest) -> orange -> dark red (at the scale's top)
  static const Colormap m = [] {
    const Rgb a{240, 232, 210}, b{245, 140, 30}, c{150, 10, 20};
    Colormap g;
    for (int i = 0; i < 256; ++i) {
      const double t = i / 255.0;
      const Rgb p = t < 0.5 ? a : b, q = t < 0.5 ? b : c;
      const double u = t < 0.5 ? 2 * t : 2 * t - 1;
      auto mix = [u](int x, int y) { return static_cast<std::uint8_t>(std::lround(x + (y - x) * u)); };
      g.lut[i] = {mix(p.r, q.r), mix(p.g, q.g), mix(p.b, q.b)};
    }
    return g;
  }();
  return m;
}

bool is_diverging(std::string_view field) {
  return field == "pressure" || field == "vorticity" || field == "ux" || field == "uy";
}

const Colormap& colormap_for(std::string_view field) {
  return is_diverging(field) ? coolwarm() : viridis();
}

}  // namespace je::render
