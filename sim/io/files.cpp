#include "sim/io/files.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace je::io {

void write_file_atomic(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "'");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write failed for '" + path + "' (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text;
}

void append_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw std::runtime_error("cannot append to '" + path + "'");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw std::runtime_error("write failed for '" + path + "' (disk full?)");
}

void CsvTable::row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) throw std::logic_error("CsvTable: row width differs from header");
  data_.insert(data_.end(), values.begin(), values.end());
}

std::string CsvTable::str() const {
  std::string out;
  for (auto& c : comments_) out += "# " + c + "\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) out += (i ? "," : "") + columns_[i];
  out += "\n";
  return out + rows_str(0);
}

std::string CsvTable::rows_str(std::size_t first_row) const {
  std::string out;
  char buf[40];
  const std::size_t w = columns_.size();
  for (std::size_t r = first_row; w && r < data_.size() / w; ++r) {
    for (std::size_t i = 0; i < w; ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", data_[r * w + i]);
      if (i) out += ',';
      out += buf;
    }
    out += '\n';
  }
  return out;
}

}  // namespace je::io
