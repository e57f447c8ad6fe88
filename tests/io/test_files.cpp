// The one file API (sim/io/files.hpp): CSV series written as a run goes (appended rows give the
// same file as one write of the whole table, and what was appended is on disk at once), atomic
// writes that keep the earlier file when they fail, and CsvTable's text and number cells.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "sim/io/files.hpp"

using namespace je;

TEST_CASE("a CSV table appended row by row equals the table written at once", "[unit]") {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("je_files_" + std::to_string(::getpid()) + ".csv")).string();
  io::CsvTable t({"t_s", "u_m_per_s"});
  t.row({0.0, 1.5});
  io::write_file_atomic(path, t.str());
  std::size_t written = t.rows();
  for (int k = 1; k < 5; ++k) {
    t.row({0.1 * k, 1.5 + k});
    io::append_file(path, t.rows_str(written));
    written = t.rows();
    // the file holds every row so far: a process killed now keeps them
    CHECK(io::read_file(path) == t.str());
  }
  CHECK(t.rows_str(t.rows()).empty());
  CHECK(t.rows_str(4) == "0.4,5.5\n");
  std::filesystem::remove(path);
  CHECK_THROWS(io::append_file("/nonexistent_dir_je/x.csv", "1\n"));
}

TEST_CASE("an atomic write that fails leaves the earlier file and no temporary", "[unit]") {
  const auto dir = std::filesystem::temp_directory_path() / ("je_atomic_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "summary.json").string();
  io::write_file_atomic(path, "first\n");
  // the temporary's name is taken by a folder: the write cannot happen
  std::filesystem::create_directories(path + ".tmp");
  CHECK_THROWS_WITH(io::write_file_atomic(path, "second\n"), Catch::Contains(path));
  CHECK(io::read_file(path) == "first\n");
  std::filesystem::remove_all(path + ".tmp");
  // a folder in the target's place: the rename fails, the temporary is removed
  std::filesystem::create_directories(dir / "sub");
  CHECK_THROWS(io::write_file_atomic((dir / "sub").string(), "x"));
  CHECK_FALSE(std::filesystem::exists(dir / "sub.tmp"));
  // binary bytes go through unchanged
  const std::string bin("\x89PNG\0\r\n", 7);
  io::write_file_atomic(path, bin.data(), bin.size());
  CHECK(io::read_file(path) == bin);
  std::filesystem::remove_all(dir);
}

TEST_CASE("CsvTable: numbers and text cells, quoting, comments, a table read back is the table written", "[unit]") {
  io::CsvTable t({"case_id", "note", "u_m_per_s"});
  t.comment("units in the column names");
  t.text_row({"c000", "x,y", "0.5"});
  t.text_row({"c001", "say \"hi\"", "nan"});
  CHECK(t.str() == "# units in the column names\ncase_id,note,u_m_per_s\nc000,\"x,y\",0.5\nc001,\"say \"\"hi\"\"\",nan\n");
  const io::CsvTable u = io::CsvTable::parse(t.str());
  CHECK(u.columns() == t.columns());
  CHECK(u.cells() == t.cells());
  CHECK(u.cell(0, "note") == "x,y");
  CHECK(u.cell(1, "absent").empty());
  CHECK(u.index("u_m_per_s") == 2);
  CHECK(u.index("absent") == -1);
  const auto v = u.column("u_m_per_s");
  REQUIRE(v.size() == 2);
  CHECK(v[0] == 0.5);
  CHECK(std::isnan(v[1]));
  CHECK(std::isnan(u.column("case_id")[0]));  // text is not a number
  io::CsvTable n({"t_s", "x_m"});
  n.row({1.0 / 3.0, std::nan("")});
  CHECK(n.rows_str(0) == "0.333333333,nan\n");
  CHECK_THROWS_AS(n.row(std::vector<double>{1.0}), std::logic_error);
  CHECK(io::CsvTable::read("/nonexistent_dir_je/t.csv").columns().empty());
}
