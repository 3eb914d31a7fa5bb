#include "towsim/config/error.hpp"

namespace towsim::config {

std::string Problem::str() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": key '" + key + "'";
  if (!value.empty()) s += " = '" + value + "'";
  return s + ": " + message;
}

ConfigError::ConfigError(std::vector<Problem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

bool ConfigError::infeasible() const {
  for (const Problem& p : problems_)
    if (!p.infeasible) return false;
  return !problems_.empty();
}

std::string ConfigError::join(const std::vector<Problem>& problems) {
  std::string s = std::to_string(problems.size()) + " configuration error" +
                  (problems.size() == 1 ? "" : "s") + ":";
  for (const auto& p : problems) s += "\n  " + p.str();
  return s;
}

}  // namespace towsim::config
