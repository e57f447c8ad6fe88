// Architecture rule (docs/architecture.md): render/ reads only sim/view.hpp (and writes its
// files through sim/io/files.hpp, the checked atomic writer, which holds no simulation state);
// sim/ includes no GL, ImGui or libpng header. Checked on the sources.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;

TEST_CASE("render includes only sim/view.hpp (and io/files.hpp), sim includes no GL/ImGui/libpng", "[unit]") {
  const fs::path root = JE_SOURCE_DIR;
  const std::regex sim_include(R"(#include\s+"sim/([^"]+)\")");
  const std::regex gl_include(R"(#include\s+[<"](GL/|imgui|backends/|png\.h))");
  int render_files = 0, sim_files = 0;
  for (const auto& e : fs::directory_iterator(root / "render")) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), sim_include); it != std::sregex_iterator(); ++it) {
      INFO(e.path().string());
      const std::string h = (*it)[1].str();
      CHECK((h == "view.hpp" || h == "io/files.hpp"));
    }
    ++render_files;
  }
  for (const auto& e : fs::recursive_directory_iterator(root / "sim")) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(e.path().string());
    CHECK_FALSE(std::regex_search(text, gl_include));
    ++sim_files;
  }
  CHECK(render_files > 10);
  CHECK(sim_files > 3);
}
