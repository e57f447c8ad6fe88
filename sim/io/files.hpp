#pragma once
// [SECTION] File helpers: atomic writes (tmp + rename, so a crash never leaves half a file)
// and CSV tables whose header row carries the unit of every column: "t_s", "u_m_per_s"...
#include <string>
#include <vector>

namespace je::io {

// Writes `text` to `path` atomically. Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, const std::string& text);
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
  void row(const std::vector<double>& values);
  std::size_t rows() const { return data_.size() / (columns_.empty() ? 1 : columns_.size()); }
  std::string str() const;                         // comments, header and every row
  std::string rows_str(std::size_t first_row) const;  // rows from first_row on, no header
  // column by name (empty if absent); used by the plots
  std::vector<double> column(const std::string& name) const {
    std::vector<double> v;
    for (std::size_t c = 0; c < columns_.size(); ++c)
      if (columns_[c] == name)
        for (std::size_t r = 0; r < rows(); ++r) v.push_back(data_[r * columns_.size() + c]);
    return v;
  }
  const std::vector<std::string>& columns() const { return columns_; }
  void save(const std::string& path) const { write_file_atomic(path, str()); }

  template <class A>
  void checkpoint(A& a) {  // restart (sim/io/checkpoint.hpp)
    a(columns_, comments_, data_);
  }

 private:
  std::vector<std::string> columns_, comments_;
  std::vector<double> data_;
};

}  // namespace je::io
