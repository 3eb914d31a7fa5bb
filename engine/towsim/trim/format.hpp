// Fixed-point formatting of numbers in trim messages, and the joining of a warning's clauses.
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

/// Adds a clause to a trim warning ("; "-separated); an empty clause adds nothing.
inline void append_warning(std::string& warning, const std::string& clause) {
  if (clause.empty()) return;
  warning += (warning.empty() ? "" : "; ") + clause;
}

}  // namespace towsim
