#pragma once
// [SECTION] File helpers: the one place outputs reach the disk. Whole files are written
// atomically (a temporary beside the target, then rename: a crash or a full disk never leaves
// half a file, and an earlier file survives a failed write); every fwrite, fclose and rename is
// checked and a failure throws std::runtime_error naming the file. Series grow by append.
//
// CsvTable is the one table type of the project: the run's series and result tables (numbers),
// a study's results.csv and summary.csv and the tradeoff table (text cells). Column names
// carry their unit: "t_s", "u_m_per_s"; comment lines start with '#'. Cells are kept as the
// text that is written (numbers with 9 significant digits, "nan" for a missing value), so a
// table read back is the table written.
#include <cstddef>
#include <string>
#include <vector>

namespace je::io {

// Writes `bytes` (text or binary) to `path` atomically. Throws std::runtime_error on failure
// (the temporary is removed; an existing `path` is left as it was).
void write_file_atomic(const std::string& path, const char* data, std::size_t size);
inline void write_file_atomic(const std::string& path, const std::string& bytes) {
  write_file_atomic(path, bytes.data(), bytes.size());
}
std::string read_file(const std::string& path);  // throws std::runtime_error
// Appends `text` to `path` and closes it (the bytes are with the OS when this returns, so a
// process killed afterwards keeps them). Throws std::runtime_error on failure.
void append_file(const std::string& path, const std::string& text);

class CsvTable {
 public:
  // column names carry units, e.g. {"h_m", "u_m_m_per_s"}; comment lines start with '#'
  CsvTable() = default;  // filled by a checkpoint read (restart)
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  void comment(const std::string& c) { comments_.push_back(c); }
  void row(const std::vector<double>& values);   // one number per column ("%.9g"; NaN: "nan")
  void text_row(std::vector<std::string> cells);  // one text cell per column (quoted where needed)

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& at(std::size_t r) const { return cells_.at(r); }  // row r's cells
  const std::vector<std::vector<std::string>>& cells() const { return cells_; }    // every row
  int index(const std::string& name) const;  // column index, -1 if absent
  // cell of row r in column `name` ("" when the column is absent)
  std::string cell(std::size_t r, const std::string& name) const;
  // numbers of column `name` (empty if absent; a cell that is not a number reads as NaN)
  std::vector<double> column(const std::string& name) const;

  std::string str() const;                            // comments, header and every row
  std::string rows_str(std::size_t first_row) const;  // rows from first_row on, no header
  void save(const std::string& path) const { write_file_atomic(path, str()); }

  // Reads a table written by save(): comment lines are skipped, quoted cells unquoted, a
  // short row is padded with "" (a torn line cannot occur after tmp + rename; tolerated
  // anyway). A missing file gives an empty table (no columns).
  static CsvTable read(const std::string& path);
  static CsvTable parse(const std::string& text);
  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp)
    a(columns_, comments_, cells_);
  }

 private:
  std::vector<std::string> columns_, comments_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace je::io
