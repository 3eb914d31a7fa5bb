// The one strict reading of a decimal number from text that a user wrote (a CSV cell, a command-line value):
// the whole text is the number, with no leading blank, no hexadecimal (strtod reads 0x10 and 0x1p4), and a
// finite value (strtod reads nan, inf and 1e999 as infinity). A value below the smallest double is a number
// (it reads as 0 or a subnormal), as in the configuration reader.
#pragma once
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

namespace towsim::io {

inline bool parse_decimal(const std::string& text, double& out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])) ||
      text.find_first_of("xX") != std::string::npos)
    return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

}  // namespace towsim::io
