// Configuration errors: each names file, line, key and value; all of a file's errors travel together.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace towsim::config {

struct Problem {
  std::string file;
  int line = 0;  // 1-based; 0 when the value has no line (a --set override)
  std::string key;
  std::string value;
  std::string message;
  bool infeasible = false;  // well-formed input that no physical state can meet (an unreachable set point)
  std::string str() const;
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Problem> problems);
  const std::vector<Problem>& problems() const { return problems_; }
  /// Every problem is an unreachable set point: a study records the case as `infeasible`, the command
  /// line exits 4 as for a failed trim.
  bool infeasible() const;

 private:
  std::vector<Problem> problems_;
  static std::string join(const std::vector<Problem>& problems);
};

/// Problems found only by the checks that need several keys at once (a depth deeper than the scope): each
/// key is valid on its own. A study records such a case as an error and goes on.
class CrossCheckError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

}  // namespace towsim::config
