// Every shipped scene's comments say true things: each number a comment states about the scene
// (dx, tau, cell counts, cells per diameter, sizes, velocities, material values, step counts)
// is recomputed from the scene's own values and must agree to the digits it is written with
// (or 0.6 %, for rounded figures like "348,000 steps").
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "sim/scene/parse.hpp"
#include "sim/scene/write.hpp"

using namespace je;
using namespace je::scene;
namespace fs = std::filesystem;

namespace {

const std::string kNum = R"(([0-9][0-9,]*(?:\.[0-9]+)?(?:e-?[0-9]+)?))";

double number(std::string t) {
  t.erase(std::remove(t.begin(), t.end(), ','), t.end());
  return std::stod(t);
}
// the digits it is written with: half a unit of the last digit (mantissa digits for 2.3e-4)
double half_unit(const std::string& t) {
  const auto e = t.find('e');
  const std::string mant = t.substr(0, e);
  const auto dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(mant.size() - dot - 1);
  const double scale = e == std::string::npos ? 1.0 : std::pow(10.0, std::stod(t.substr(e + 1)));
  return 0.5 * std::pow(10.0, -decimals) * scale;
}

int bed_file_grains(const std::string& path) {
  std::ifstream f(path);
  int n = 0;
  for (std::string line; std::getline(f, line);)
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

struct Claim {
  const char* what;
  std::string pattern;  // ECMAScript; each group is a stated number, compared with values[i]
  std::function<std::vector<double>(const SceneSpec&)> values;
};

double tau(const SceneSpec& s) { return 0.5 + 3 * s.fluid.viscosity / (s.fluid.lattice_speed * s.dx); }
double u_peak(const SceneSpec& s) { return s.inlets.at(0).velocity; }

const std::vector<Claim>& claims() {
  static const std::vector<Claim> c = {
      {"dx", "dx = " + kNum + " m", [](auto& s) { return std::vector{s.dx}; }},
      {"cells", kNum + " x " + kNum + " cells", [](auto& s) { return std::vector{s.lx / s.dx, s.ly / s.dx}; }},
      {"box", kNum + " x " + kNum + " m box", [](auto& s) { return std::vector{s.lx, s.ly}; }},
      {"channel", "channel " + kNum + " m x " + kNum + " m", [](auto& s) { return std::vector{s.lx, s.ly}; }},
      {"width", "L = " + kNum + " m", [](auto& s) { return std::vector{s.lx}; }},
      {"tau", "tau = " + kNum, [](auto& s) { return std::vector{tau(s)}; }},
      {"cells per diameter", kNum + " cells per mean diameter",
       [](auto& s) { return std::vector{s.grains.mean_diameter / s.dx}; }},
      {"cells per obstacle", "D / " + kNum, [](auto& s) { return std::vector{2 * s.obstacles.at(0).radius / s.dx}; }},
      {"mean diameter", "D_mean = " + kNum + " mm", [](auto& s) { return std::vector{1e3 * s.grains.mean_diameter}; }},
      {"mean diameter", kNum + " mm mean diameter", [](auto& s) { return std::vector{1e3 * s.grains.mean_diameter}; }},
      {"polydispersity", "polydispersity " + kNum, [](auto& s) { return std::vector{s.grains.polydispersity}; }},
      {"bed height", "bed " + kNum + " m", [](auto& s) { return std::vector{s.grains.bed_height}; }},
      {"bed height", kNum + " m high", [](auto& s) { return std::vector{s.grains.bed_height}; }},
      {"grain density", "rho_s = " + kNum + " kg/m", [](auto& s) { return std::vector{s.grains.density}; }},
      {"stiffness", "kn = ks = " + kNum,
       [](auto& s) { return std::vector{s.grains.contact.kn == s.grains.contact.ks ? s.grains.contact.kn : NAN}; }},
      {"restitution", "e = " + kNum + "\\)", [](auto& s) { return std::vector{s.grains.contact.restitution}; }},
      {"jet height", "H = " + kNum + " m", [](auto& s) { return std::vector{s.analysis.jet_height}; }},
      {"peak velocity", "peak " + kNum + " m/s", [](auto& s) { return std::vector{u_peak(s)}; }},
      {"nozzle", "b = " + kNum + " mm", [](auto& s) { return std::vector{1e3 * s.inlets.at(0).width}; }},
      {"viscosity", "nu = " + kNum + " m\\^2/s", [](auto& s) { return std::vector{s.fluid.viscosity}; }},
      {"density", "rho = " + kNum + " kg/m", [](auto& s) { return std::vector{s.fluid.density}; }},
      {"lattice speed", "lattice speed " + kNum + " m/s", [](auto& s) { return std::vector{s.fluid.lattice_speed}; }},
      {"ramp", "ramped from " + kNum + " m/s at " + kNum + " m/s\\^2",
       [](auto& s) { return std::vector{u_peak(s), s.inlets.at(0).ramp}; }},
      {"duration", kNum + " s simulated", [](auto& s) { return std::vector{s.duration}; }},
      {"steps", kNum + " s simulated = " + kNum + " steps",
       [](auto& s) { return std::vector{s.duration, s.duration * s.fluid.lattice_speed / s.dx}; }},
      // Mach = U / c_s with c_s = lattice_speed / sqrt(3)
      {"Mach", "Mach " + kNum + " at U_max " + kNum,
       [](auto& s) { return std::vector{u_peak(s) * std::sqrt(3.0) / s.fluid.lattice_speed, u_peak(s)}; }},
      // a Poiseuille profile's mean is 2/3 of its peak
      {"mean velocity", "U_mean = " + kNum + " m/s", [](auto& s) { return std::vector{2.0 / 3.0 * u_peak(s)}; }},
      {"Reynolds", "Re = U_mean D / nu = " + kNum,
       [](auto& s) { return std::vector{2.0 / 3.0 * u_peak(s) * 2 * s.obstacles.at(0).radius / s.fluid.viscosity}; }},
      {"tangential spring", "kt = " + kNum + " +# tangential spring kn/" + kNum,
       [](auto& s) { return std::vector{s.grains.contact.kt, s.grains.contact.kn / s.grains.contact.kt}; }},
      {"grains in the bed file", kNum + " grains of",
       [](auto& s) { return std::vector{double(bed_file_grains(resolved_bed_path(s, s.grains.bed_file)))}; }},
  };
  return c;
}

// The comment text of a scene: each '#' to the end of its line, lines joined by spaces (a claim
// may wrap), the key line kept in front of an inline comment ("kt = 3.67e4  # ... kn/3").
std::string comments(const std::string& path) {
  std::ifstream f(path);
  std::string all;
  for (std::string line; std::getline(f, line);) {
    const auto h = line.find('#');
    if (h == std::string::npos) continue;
    std::string text = h == 0 ? line.substr(1) : line;
    if (!text.empty() && text[0] == ' ') text.erase(0, 1);
    all += text + " ";
  }
  return all;
}

}  // namespace

TEST_CASE("every number a shipped scene's comments state agrees with the scene", "[unit]") {
  int checked = 0;
  for (auto& e : fs::directory_iterator(std::string(JE_SOURCE_DIR) + "/assets/scenes")) {
    if (e.path().extension() != ".toml") continue;
    const SceneSpec s = load_scene(e.path().string());
    const std::string text = comments(e.path().string());
    int in_scene = 0;
    for (const auto& c : claims()) {
      const std::regex re(c.pattern);
      for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
        const std::vector<double> actual = c.values(s);
        for (std::size_t g = 0; g < actual.size(); ++g) {
          const std::string stated = (*it)[g + 1].str();
          INFO(e.path().filename().string() << ": \"" << it->str() << "\" (" << c.what << "): stated " << stated
                                            << ", the scene gives " << actual[g]);
          const double tol = std::max(half_unit(stated) * (1 + 1e-9), 0.006 * std::abs(actual[g]));
          CHECK(std::abs(number(stated) - actual[g]) <= tol);
        }
        ++in_scene;
      }
    }
    INFO(e.path().filename().string());
    CHECK(in_scene > 0);  // every scene states something checkable
    checked += in_scene;
  }
  CHECK(checked >= 40);
}
