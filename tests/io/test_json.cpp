// summary.json's writer and reader (nlohmann-json ordered_json): key order kept, non-finite
// numbers written as null, the text indented with one trailing newline, read back by pointer.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "sim/io/files.hpp"
#include "sim/io/json.hpp"

using namespace je;

TEST_CASE("Json: insertion order, NaN and inf as null, integers and doubles, trailing newline", "[unit]") {
  io::Json j = io::Json::object();
  j["zeta"] = 1;
  j["alpha"] = std::nan("");
  j["mid"]["inf"] = HUGE_VAL;
  j["mid"]["x"] = 0.1;
  j["list"] = std::vector<double>{1.5, 2.0};
  j["count"] = std::size_t(3);
  const std::string text = io::to_text(j);
  CHECK(text.back() == '\n');
  CHECK(text.find("\"zeta\"") < text.find("\"alpha\""));  // insertion order, not sorted
  CHECK(text.find("\"alpha\": null") != std::string::npos);
  CHECK(text.find("\"inf\": null") != std::string::npos);
  CHECK(text.find("\"x\": 0.1\n") != std::string::npos);  // shortest round-trip digits
  CHECK(text.find("\"count\": 3\n") != std::string::npos);
  CHECK(text.find("2.0") != std::string::npos);  // a whole double keeps its ".0"

  const std::string path =
      (std::filesystem::temp_directory_path() / ("je_json_" + std::to_string(::getpid()) + ".json")).string();
  io::write_file_atomic(path, text);
  const io::Json r = io::read_json(path);
  CHECK(io::number_at(r, "/mid/x") == 0.1);
  CHECK(io::number_at(r, "/count") == 3);
  CHECK(std::isnan(io::number_at(r, "/alpha")));    // null
  CHECK(std::isnan(io::number_at(r, "/absent/y")));  // missing
  CHECK(io::number_at(r, "/list/1") == 2.0);
  io::write_file_atomic(path, "{\"torn\": ");
  CHECK_THROWS_WITH(io::read_json(path), Catch::Contains(path));
  std::filesystem::remove(path);
}

TEST_CASE("Json: a string that is not UTF-8 (a user's path) is written, not thrown on", "[unit]") {
  io::Json j = io::Json::object();
  j["scene"] = std::string("bed_\xff.toml");
  std::string text;
  REQUIRE_NOTHROW(text = io::to_text(j));
  CHECK(text.find("bed_") != std::string::npos);
}
