// Shared helpers for the tests: load a shipped config with overrides, run it, read its channels.
#pragma once
#include <string>
#include <vector>

#include "towsim/config/load_model.hpp"
#include "towsim/run/run.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::test {

inline Model load(const std::string& rel, const std::vector<std::string>& sets = {}) {
  return config::load_model_file(std::string(TOWSIM_CONFIG_DIR) + "/" + rel, sets);
}

inline const std::vector<double>& channel(const RunResult& r, const std::string& name) {
  const int c = r.history.column(name);
  if (c < 0) throw std::runtime_error("no channel " + name);
  return r.history.columns[c];
}

}  // namespace towsim::test
