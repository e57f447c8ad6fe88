#pragma once
// Splitting a fuzz input into `--set` arguments: one per '\n'-separated line.
#include <algorithm>
#include <string>
#include <vector>

namespace je::fuzz {

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

}  // namespace je::fuzz
