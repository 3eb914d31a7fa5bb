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
/// A whole number below 2^53 is written out ("100000", not to_chars' shorter "1e+05", which an integer key
/// would refuse).
inline std::string exact_number_text(double v) {
  char buf[32];
  const bool whole = std::abs(v) < 9007199254740992.0 && v == std::floor(v);
  const auto r = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace towsim
