#pragma once
// [SECTION] Json: summary.json, bench and tradeoff output, and reading them back.
// nlohmann-json's ordered_json (Debian nlohmann-json3-dev): keys keep insertion order, so
// summaries diff well. The serializer writes non-finite numbers as null (JSON has no NaN) and
// floating-point numbers in the shortest form that reads back to the same double (a whole
// double keeps its ".0": 3.0, an integer type prints as 3).
#include <string>

#include <nlohmann/json.hpp>

namespace je::io {

using Json = nlohmann::ordered_json;

// The text of a JSON file: indented by 2, one trailing newline; a byte that is not valid UTF-8
// in a string (a path or scene name from the user) is replaced by U+FFFD instead of throwing.
inline std::string to_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// Parses a JSON file written by to_text. Throws std::runtime_error naming the file.
Json read_json(const std::string& path);

// The number at `pointer` ("/results/onset/time_s"), NaN when absent, null or not a number.
double number_at(const Json& j, const std::string& pointer);

}  // namespace je::io
