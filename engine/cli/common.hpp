// Shared pieces of the towsim command line: exit codes (docs/exit-codes.md), command-line value parsing,
// output paths and the postprocessing scripts run through Debian's python3.
#pragma once
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "towsim/io/h5_file.hpp"
#include "towsim/study/trials.hpp"

namespace towsim::cli {

// Exit codes (docs/exit-codes.md; tests/test_hostile_inputs.cpp runs each one).
enum Exit : int {
  kOk = 0,
  kError = 1,        // anything else: an unreadable input HDF5 file, a failed plot, out of memory
  kInput = 2,        // bad command line, configuration or study file (every problem listed)
  kDiverged = 3,     // towsim run: the run diverged or lost control (what was computed is written)
  kNoTrim = 4,       // towsim trim / run: no steady tow (the depth set point cannot be reached)
  kFailFast = 5,     // towsim study --fail-fast stopped at a failed case
  kWrite = 6,        // an output could not be written (disk full, file size limit, I/O error, permission)
  kTooLarge = 7,     // refused: the estimated run or study is beyond the limits (--allow-large)
  kLocked = 8,       // the output is being written by another towsim process
  kCasesFailed = 9,  // towsim study: the study file is written, but cases ended with a --fail-on status
};

// A command-line value that is wrong: exit 2 with the message.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// A whole number from a command-line value, or a UsageError naming the option and the range.
long long parse_count(const std::string& text, long long lo, long long hi, const std::string& option);
/// CLI11 check for a count: a message in the option's own terms instead of CLI11's range text.
CLI::Validator count_check(long long lo, long long hi, const std::string& what);
/// CLI11 check for an output file name that is given: '' would be taken as "not given" and silently skipped.
CLI::Validator named_output();
/// CLI11 check for a positive finite number (CLI11's own prints its range as 1.8e308 written out).
CLI::Validator positive_check();
/// --shard K/N, strictly: two whole numbers, 1 <= K <= N.
std::pair<int, int> parse_shard(const std::string& shard);
/// QUANTITY=VALUE with a finite VALUE (`option` names the option in the message).
std::pair<std::string, double> parse_assignment(const std::string& text, const std::string& option);

/// An output file name given with -o: not empty, not a directory, not an existing device, FIFO or socket.
void check_output(const std::string& path, const std::string& option);
/// A UsageError when the output `path` is one of the command's `inputs` (the same file, by any name):
/// writing it would replace what the command reads.
void check_not_input(const std::string& path, const std::string& option, const std::vector<std::string>& inputs);
/// What another towsim command wrote at `out`, which a run (`writer_is_study` false) or a study must not
/// replace: a UsageError naming it (a study's file or case folder for a run; a run's file for a study). Any
/// other file at `out`, the writer's own kind among them, is replaced as before.
void refuse_to_replace_other(const std::string& out, bool writer_is_study);
/// Creates the folder of an output file (io::make_parent_folder).
inline void make_parent(const std::string& path) { io::make_parent_folder(path); }
void remove_quietly(const std::string& path);
/// Removes the scratch folders `<temp>/<prefix><pid>` whose process no longer runs (a command killed with
/// kill -9 cannot remove its own); a live process's folder, or one that another user owns, is left.
void remove_stale_scratch(const std::string& prefix);

std::string json_number(double v);

/// A script of postprocess/ (plot.py, heatmap.py): next to the installed program (../share/towsim/postprocess),
/// in the build tree's source directory, or a std::runtime_error naming where it looked.
std::string postprocess_script(const std::string& name);
/// Runs Debian's python3 (TOWSIM_PYTHON) with `script` and `args` (each quoted); false when it failed.
bool run_python(const std::string& script, const std::vector<std::string>& args);

/// The sea trials' inputs and published measurements shipped in data/.
std::vector<study::TrialsCase> shipped_trials();
/// The sea-trials case (Table 1's number) that case `id` of a study flies, matched by its inputs as the
/// trials tables match them; 0 when none.
int trials_case_of(const std::string& study_h5, long long id);

}  // namespace towsim::cli
