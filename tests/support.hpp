// Shared helpers for the tests: load a shipped config with overrides, run it, read its channels.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <stdexcept>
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

/// The towsim command line: exit code (128 + signal if a signal ended it; 137: the timeout killed a hang)
/// and everything it printed.
struct CliResult {
  int code;
  std::string out;
};

inline CliResult towsim_cli(const std::string& args, int seconds = 30) {
  const std::string cmd =
      "timeout -s KILL " + std::to_string(seconds) + " " + std::string(TOWSIM_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot start " + cmd);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

}  // namespace towsim::test
