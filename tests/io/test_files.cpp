// CSV series written as a run goes: appended rows give the same file as one write of the whole
// table, and what was appended is on disk at once (no buffering in the process).
#include <catch2/catch.hpp>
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
