// A number in a message, in the fewest characters that say it: a whole number as one ("1000000"), any
// other in 6 significant digits ("1e+308", "0.25", "61.2346"); never std::to_string's fixed 6 decimals,
// which spell 1e308 out in 309 digits.
#pragma once
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace towsim {

inline std::string number_text(double v) {
  char buf[32];
  if (std::abs(v) < 1e15 && v == std::floor(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// A number exactly: the shortest text that reads back as the same double ("1.9", not %.17g's
/// "1.8999999999999999"), for values that are read again (a case's configuration, CSV for pandas) and for
/// messages that echo what the user wrote.
inline std::string exact_number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace towsim
