// Units in which study summaries are shown: `si` (as stored: N, m, m/s, rad, rpm, s) or `trials` (as sea
// trials report them: force in lbf, speed in knots, angles in degrees; lengths in m). The table, its CSV,
// the statistics and the envelope all convert through display(), so one choice holds for every output.
#pragma once
#include <string>

namespace towsim::study {

enum class UnitSystem { si, trials };

/// "si" or "trials"; anything else is std::invalid_argument naming the accepted values.
UnitSystem parse_unit_system(const std::string& name);
const char* unit_system_name(UnitSystem u);

struct DisplayUnit {
  std::string units;   ///< shown units ("lbf", "kn", "deg", or the stored units)
  double scale = 1.0;  ///< shown = stored * scale
  int decimals = 2;    ///< for tables
  double show(double stored) const { return stored * scale; }
  /// The stored value of a value given in the shown units (an --exceed threshold).
  double stored(double shown) const { return shown / scale; }
  /// A suffix for column names: "N", "lbf", "m_s", "kn", "deg", ""; never contains '/'.
  std::string suffix() const;
};

/// A factor's stored units as printed: "kn" for the UDUNITS name "knot" that the file keeps for CF readers,
/// as the keys (`speed_kn`) and the docs write it; any other units as stored.
std::string shown_units(const std::string& stored);

/// How a value stored in `si_units` is shown in the system `u`.
DisplayUnit display(const std::string& si_units, UnitSystem u);

/// A shown value at `decimals` ("-" for none); one that rounds to zero prints without a sign (0.00).
std::string format_fixed(double v, int decimals);
/// A summary quantity's value as tables show it: step counts as integers (a mean of them to 1 decimal),
/// the integrator's step sizes in 3 significant digits (0.001 s, not 0.00), the rest as format_fixed.
std::string format_quantity(const std::string& name, double v, int decimals);
/// A CSV cell: full precision (17 significant digits), empty for no value.
std::string csv_number(double v);

}  // namespace towsim::study
