#include "common.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "towsim/io/decimal.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/trials.hpp"

namespace towsim::cli {

namespace fs = std::filesystem;

long long parse_count(const std::string& text, long long lo, long long hi, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi || text.find_first_of(" \t") != std::string::npos)
    throw UsageError(option + " wants a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'");
  return v;
}

CLI::Validator count_check(long long lo, long long hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& v) -> std::string {
        try {
          (void)parse_count(v, lo, hi, what);
        } catch (const UsageError&) {  // (CLI11 puts the option's name in front)
          return "wants a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v + "'";
        }
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator named_output() {
  return CLI::Validator([](std::string& v) -> std::string { return v.empty() ? "the output file name is empty" : ""; },
                        "FILE");
}

CLI::Validator positive_check() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        double x = 0.0;
        if (!io::parse_decimal(v, x) || !(x > 0)) return "wants a positive number, got '" + v + "'";
        return "";
      },
      "NUMBER > 0");
}

std::pair<int, int> parse_shard(const std::string& shard) {
  static const std::regex re("([0-9]{1,7})/([0-9]{1,7})");
  std::smatch m;
  int k = 0, n = 0;
  if (std::regex_match(shard, m, re)) {
    k = std::stoi(m[1]);
    n = std::stoi(m[2]);
  }
  if (k < 1 || n < 1 || k > n)
    throw UsageError("--shard wants K/N with whole numbers 1 <= K <= N (e.g. 2/8), got '" + shard + "'");
  return {k, n};
}

std::pair<std::string, double> parse_assignment(const std::string& t, const std::string& option) {
  const auto eq = t.find('=');
  double v = 0.0;
  const bool good = eq != std::string::npos && eq > 0 && io::parse_decimal(t.substr(eq + 1), v);
  if (!good) throw UsageError(option + " wants QUANTITY=VALUE with a finite number VALUE, got '" + t + "'");
  return {t.substr(0, eq), v};
}

void check_output(const std::string& path, const std::string& option) {
  if (const std::string problem = io::output_file_problem(path); !problem.empty()) throw UsageError(option + ": " + problem);
}

void check_not_input(const std::string& path, const std::string& option, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs)
    if (fs::exists(path, ec) && fs::exists(in, ec) && fs::equivalent(path, in, ec))
      throw UsageError(option + ": " + path + " is this command's input " + in + "; writing there would replace it");
}

void refuse_to_replace_other(const std::string& out, bool writer_is_study) {
  std::error_code ec;
  std::string owner;
  bool folder = false;
  if (writer_is_study) {
    if (const std::string run = io::run_file_at(out); !run.empty()) owner = "the file of " + run + " (towsim run)";
  } else {
    if (fs::is_regular_file(out, ec)) {
      try {
        const io::H5File f = io::H5File::open_read(out);
        if (f.has_attr("/", "study")) owner = "the study '" + f.attr_string("/", "study") + "' (towsim study)";
      } catch (const std::exception&) {
        // (not an HDF5 file of towsim's: replaced, as any output)
      }
    }
    folder = fs::is_directory(out + ".d", ec);
    if (owner.empty() && folder) owner = "a study's case folder " + out + ".d (towsim study)";
  }
  if (owner.empty()) return;
  throw UsageError("'" + out + "' belongs to " + owner + ": " + (writer_is_study ? "a study" : "a run") +
                   " would replace it; give the " + (writer_is_study ? "study" : "run") +
                   " another output with -o, or remove that file" + (folder ? " and its folder" : "") + " first");
}

void remove_quietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

void remove_stale_scratch(const std::string& prefix) {
  try {  // a tidy-up: nothing here may fail the command
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
      const std::string name = e.path().filename().string();
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string digits = name.substr(prefix.size());
      if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(digits));
      if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
      std::error_code ec;
      fs::remove_all(e.path(), ec);
    }
  } catch (const std::exception&) {
  }
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string postprocess_script(const std::string& name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> places;
  if (!ec) places.push_back(exe.parent_path().parent_path() / "share" / "towsim" / "postprocess" / name);
  places.push_back(fs::path(TOWSIM_SOURCE_DIR) / "postprocess" / name);
  std::string looked;
  for (const auto& p : places) {
    if (fs::is_regular_file(p, ec)) return p.string();
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw std::runtime_error("cannot find the script " + name + " (looked in " + looked + ")");
}

bool run_python(const std::string& script, const std::vector<std::string>& args) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd = "MPLBACKEND=Agg " + quote(TOWSIM_PYTHON) + " " + quote(script);
  for (const auto& a : args) cmd += " " + quote(a);
  return std::system(cmd.c_str()) == 0;
}

std::vector<study::TrialsCase> shipped_trials() {
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  return study::read_trials(data + "trials-table1-inputs.csv", data + "trials-table1-calibration.csv");
}

int trials_case_of(const std::string& study_h5, long long id) {
  try {
    const auto r = study::read_study_results(study_h5, "case");
    const auto trials = shipped_trials();
    const std::vector<long> rows = study::match_trials_rows(r, trials);
    for (std::size_t k = 0; k < trials.size(); ++k)
      if (rows[k] >= 0 && r.case_id[static_cast<std::size_t>(rows[k])] == id) return trials[k].number;
  } catch (const std::exception&) {
  }
  return 0;  // (a study without the trials factors, or not over their levels)
}

}  // namespace towsim::cli
