#include "sim/io/files.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace je::io {

void write_file_atomic(const std::string& path, const char* data, std::size_t size) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
  bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  ok = std::fflush(f) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write failed for '" + path + "' (disk full?); the earlier file, if any, is kept");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  std::string text;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw std::runtime_error("read failed for '" + path + "'");
  return text;
}

void append_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw std::runtime_error("cannot append to '" + path + "'");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw std::runtime_error("write failed for '" + path + "' (disk full?)");
}

// ---------------------------------------------------------------------------------------
// [SECTION] CsvTable
// ---------------------------------------------------------------------------------------
namespace {

std::string number_cell(double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}

void put_line(std::string& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    out += quoted(cells[i]);
  }
  out += '\n';
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (q) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        q = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      q = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

void CsvTable::row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) throw std::logic_error("CsvTable: row width differs from header");
  std::vector<std::string> r;
  r.reserve(values.size());
  for (double v : values) r.push_back(number_cell(v));
  cells_.push_back(std::move(r));
}

void CsvTable::text_row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size()) throw std::logic_error("CsvTable: row width differs from header");
  cells_.push_back(std::move(cells));
}

int CsvTable::index(const std::string& name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == name) return int(c);
  return -1;
}

std::string CsvTable::cell(std::size_t r, const std::string& name) const {
  const int c = index(name);
  return c < 0 ? std::string() : at(r)[std::size_t(c)];
}

std::vector<double> CsvTable::column(const std::string& name) const {
  std::vector<double> v;
  const int c = index(name);
  if (c < 0) return v;
  v.reserve(cells_.size());
  for (auto& r : cells_) {
    const std::string& s = r[std::size_t(c)];
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    v.push_back(end != s.c_str() && *end == '\0' ? d : NAN);
  }
  return v;
}

std::string CsvTable::str() const {
  std::string out;
  for (auto& c : comments_) out += "# " + c + "\n";
  put_line(out, columns_);
  return out + rows_str(0);
}

std::string CsvTable::rows_str(std::size_t first_row) const {
  std::string out;
  for (std::size_t r = first_row; r < cells_.size(); ++r) put_line(out, cells_[r]);
  return out;
}

CsvTable CsvTable::parse(const std::string& text) {
  CsvTable t;
  bool header = false;
  std::size_t p = 0;
  while (p < text.size()) {
    std::size_t e = text.find('\n', p);
    if (e == std::string::npos) e = text.size();
    const std::string line = text.substr(p, e - p);
    p = e + 1;
    if (line.empty() || line == "\r") continue;
    if (line[0] == '#') {
      if (!header) t.comments_.push_back(line.size() > 2 && line[1] == ' ' ? line.substr(2) : line.substr(1));
      continue;
    }
    auto cells = split_line(line);
    if (!header) {
      t.columns_ = std::move(cells);
      header = true;
      continue;
    }
    cells.resize(t.columns_.size());
    t.cells_.push_back(std::move(cells));
  }
  return t;
}

CsvTable CsvTable::read(const std::string& path) {
  if (!std::filesystem::exists(path)) return CsvTable();
  return parse(read_file(path));
}

}  // namespace je::io
