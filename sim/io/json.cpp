#include "sim/io/json.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/io/files.hpp"

namespace je::io {

Json read_json(const std::string& path) {
  const std::string text = read_file(path);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error("'" + path + "' is not valid JSON: " + e.what());
  }
}

double number_at(const Json& j, const std::string& pointer) {
  const Json::json_pointer p(pointer);
  if (!j.contains(p)) return NAN;
  const Json& v = j.at(p);
  return v.is_number() ? v.get<double>() : NAN;
}

}  // namespace je::io
