#include "towsim/study/units.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "towsim/model/number_text.hpp"

namespace towsim::study {

namespace {
constexpr double kLbfPerNewton = 1.0 / 4.4482216152605, kKnotPerMs = 3600.0 / 1852.0,
                 kDegPerRad = 180.0 / 3.14159265358979323846;
}

UnitSystem parse_unit_system(const std::string& name) {
  if (name == "si") return UnitSystem::si;
  if (name == "trials") return UnitSystem::trials;
  throw std::invalid_argument("--units wants si (N, m, m/s, rad) or trials (lbf, m, kn, deg), got '" + name + "'");
}

const char* unit_system_name(UnitSystem u) { return u == UnitSystem::si ? "si" : "trials"; }

std::string DisplayUnit::suffix() const {
  if (units == "1") return "";
  std::string s = units;
  for (char& c : s)
    if (c == '/' || c == '^' || c == ' ') c = '_';
  return s;
}

std::string shown_units(const std::string& stored) { return stored == "knot" ? "kn" : stored; }

DisplayUnit display(const std::string& si, UnitSystem u) {
  const bool trials = u == UnitSystem::trials;
  if (si == "N") return trials ? DisplayUnit{"lbf", kLbfPerNewton, 0} : DisplayUnit{"N", 1.0, 0};
  if (si == "m/s") return trials ? DisplayUnit{"kn", kKnotPerMs, 2} : DisplayUnit{"m/s", 1.0, 2};
  if (si == "rad") return trials ? DisplayUnit{"deg", kDegPerRad, 2} : DisplayUnit{"rad", 1.0, 4};
  if (si == "m") return {"m", 1.0, 2};
  if (si == "rpm") return {"rpm", 1.0, 0};
  if (si == "s") return {"s", 1.0, 1};
  if (si == "1") return {"1", 1.0, 3};
  return {si, 1.0, 3};
}

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string format_quantity(const std::string& name, double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  if (name == "steps_accepted" || name == "steps_rejected" || name == "newton_failures")
    std::snprintf(buf, sizeof buf, "%.*f", v == std::round(v) ? 0 : 1, v);
  else if (name == "step_min" || name == "step_max")
    std::snprintf(buf, sizeof buf, "%.3g", v);
  else
    return format_fixed(v, decimals);
  return buf;
}

std::string csv_number(double v) { return std::isfinite(v) ? exact_number_text(v) : ""; }

}  // namespace towsim::study
