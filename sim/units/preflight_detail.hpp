#pragma once
// [SECTION] Internal to sim/units: the number formats of preflight's messages and its grain
// refusals (preflight_grains.cpp), shared by preflight.cpp and preflight_grains.cpp.
#include <string>

#include "sim/dem/contact_params.hpp"
#include "sim/units/preflight.hpp"

namespace je::units::detail {

// JETEROSION_STABILITY_MAP=1 (measurement only, scripts/stability_map.sh): the stability
// refusals are lifted so that the map can measure beyond them
bool measuring_map();
std::string fmt(double v, int prec = 4);
// a bound for a hint, rounded to 3 significant digits towards the safe side (down / up)
std::string fmt_down(double v);
std::string fmt_up(double v);

// Each throws InputError (exit 2) naming the key, the value and the fix (preflight_grains.cpp).
void check_cages(const scene::SceneSpec& s);
void check_light_grains(const scene::SceneSpec& s, const GrainRange& radii, Preflight& p);
void check_fast_coupled_grains(const scene::SceneSpec& s, const Preflight& p);
void check_grain_impacts(const scene::SceneSpec& s, const GrainRange& radii, const dem::ContactParams& law);

}  // namespace je::units::detail
