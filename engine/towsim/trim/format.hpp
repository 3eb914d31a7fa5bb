// Fixed-point formatting of numbers in trim messages.
#pragma once
#include <sstream>
#include <string>

namespace towsim {

inline std::string fmt(double v, int prec = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

}  // namespace towsim
