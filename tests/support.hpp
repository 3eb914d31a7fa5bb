// Shared helpers for the tests: load a shipped config with overrides, run it, read its channels.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "towsim/config/load_model.hpp"
#include "towsim/run/run.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::test {

/// The same values, bit for bit (NaN padding included, which == on doubles never finds equal).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// A temporary folder of this process, removed with everything in it when the object goes.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / ("towsim-test-" + tag + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// Writes `text` to the file `name` in the folder; returns its path.
  std::string file(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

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

/// Any program (`command`: the program and its arguments) under the same timeout; `with_stderr` false keeps
/// standard output only.
// A command's time limit catches a hang; under AddressSanitizer (the debug-asan preset, unoptimised) the
// same work takes 10 to 30 times as long, so the limit grows with it (a figure 8 run took over 30 s).
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSlowdown = 30;
#else
constexpr int kSlowdown = 1;
#endif

inline CliResult shell(const std::string& command, int seconds = 30, bool with_stderr = true) {
  const std::string cmd = "timeout -s KILL " + std::to_string(seconds * kSlowdown) + " " + command +
                          (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot start " + cmd);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

inline CliResult towsim_cli(const std::string& args, int seconds = 30, bool with_stderr = true) {
  return shell(std::string(TOWSIM_BINARY) + " " + args, seconds, with_stderr);
}

}  // namespace towsim::test
