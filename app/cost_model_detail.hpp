#pragma once
// Shared by cost_model.cpp (prediction, calibration file) and cost_calibration.cpp (measurement):
// the coefficient keys and the calibration file's JSON form. Not part of the app's interface.
#include <string>
#include <vector>

#include "app/cost_model.hpp"
#include "sim/io/json.hpp"

namespace je::app::cost_detail {
extern const char* const kModels[3];      // "bgk", "trt", "mrt" (scene::Collision order)
extern const char* const kPrecisions[2];  // "double", "float"
std::string cell_key(int model, int precision);  // "mrt/double"
double now_s();                                  // steady clock, s
double perimeter_cells(const std::vector<double>& rh, double dx);  // sum of 2 pi r / dx
io::Json to_json(const CostCoefficients& c);
// One thread count's block of the calibration file; false when it or a coefficient is missing.
bool parse_block(const std::string& text, int threads, CostCoefficients& c);
std::string read_text(const std::string& path);
}  // namespace je::app::cost_detail
