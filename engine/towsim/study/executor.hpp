// Study execution: expands a study into cases, runs them on all cores (oneTBB, dynamic scheduling, one
// model and scratch per case), and keeps every finished case safe against a kill at any moment.
//
// Crash safety: each finished case is written to its own small HDF5 file in OUT.d/ (built in memory,
// written with every write checked, reopened and checked, then renamed into place: atomic on POSIX), and
// a line is appended to OUT.d/ledger.txt. Every case file carries the fingerprint of what made it (the
// program version and the case's resolved configuration and output settings). A case counts as done
// exactly when its file reads back whole and its fingerprint is the case's current one; `--resume`
// runs the others again (missing, truncated, unreadable or made by a changed study) and reports which.
// OUT.lock (flock) keeps a second process from writing the same output. Once all cases
// of the run (or shard) are done, the study file OUT is assembled from the case files (again via a
// temporary file and a rename). Results do not depend on the number of threads or the order of execution:
// every dataset but the wall times is bit-identical for -j 1 and -j N.
#pragma once
#include <atomic>
#include <string>
#include <vector>

#include "towsim/config/estimate.hpp"
#include "towsim/config/source.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/study/study_def.hpp"

namespace towsim::study {

/// A case file that passed its check no longer reads during assembly (it was removed; --resume re-runs it).
class CaseReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ExecOptions {
  std::string output;      ///< study HDF5 file; case files go to output + ".d"
  int jobs = 0;            ///< 0: all cores
  int shard = 1, shards = 1;  ///< run the cases with id % shards == shard - 1
  bool resume = false;     ///< keep finished cases of an earlier, interrupted run
  bool fail_fast = false;  ///< stop at the first failed case
  bool progress = true;
  std::string command;     ///< recorded in the lock file (default: "towsim study FILE")
  bool allow_large = false;  ///< run cases beyond config::RunLimits (otherwise recorded as errors)
  /// Set from another thread to start no more cases (the Python binding's Ctrl-C): the cases running
  /// finish and are kept, as after a kill, and the study file is not assembled.
  const std::atomic<bool>* cancel = nullptr;
};

/// A case's status and why (a failure unless the status is ok).
struct CaseFailure {
  std::uint64_t id = 0;
  std::string status, reason;
};

struct ExecReport {
  std::size_t cases = 0, ran = 0, skipped = 0, failed = 0;
  double wall_seconds = 0.0;      ///< wall time of the study
  double case_seconds = 0.0;      ///< sum over cases of the integration (run_simulation) time
  double setup_seconds = 0.0;     ///< sum over cases of building the case's configuration and model
  double trim_seconds = 0.0;      ///< sum over cases of the trim (initial equilibrium)
  double write_seconds = 0.0;     ///< sum over cases of writing the case file
  double assemble_seconds = 0.0;  ///< writing the study file at the end
  bool complete = false;  ///< the study file was assembled
  std::string fingerprint;  ///< of the study (program, study text, resolved base configuration)
  std::vector<std::uint64_t> stale;    ///< resume: case files made by another configuration, run again
  std::vector<std::uint64_t> invalid;  ///< resume: case files unreadable or incomplete, run again
  std::vector<std::uint64_t> lost;     ///< resume: cases the ledger records as written whose files are gone, run again
  std::vector<std::string> invalid_reasons;
  std::vector<CaseFailure> failures;   ///< every case of the run (or shard) not ok, by id (resumed ones too)
};

/// The size of a study (or shard) before it runs, from up to 64 of its cases spread over the table.
struct StudyEstimate {
  std::size_t cases = 0;
  config::RunEstimate worst;    ///< the largest sampled case
  std::uint64_t worst_case = 0;
  double case_seconds = 0.0;    ///< mean single-core time of a case
  double bytes = 0.0;           ///< case files and study file
  double wall_seconds(int jobs) const;
  std::string str(int jobs) const;
};
StudyEstimate estimate_study(const StudyDef& s, const CaseTable& t, int shard = 1, int shards = 1);
/// Throws config::LimitError when the study (case count, output) or its largest case is beyond `limits`.
void check_study_limits(const StudyEstimate& e, const config::RunLimits& limits, int jobs);

/// Runs the study. Throws io::LockError when another process holds the output, io::WriteError when a
/// case file or the study file cannot be written (the study stops; --resume continues it).
ExecReport run_study(const StudyDef& study, const ExecOptions& options);

/// Joins shard outputs (their OUT.d directories) into one study file, after checking that every case of
/// the study is present and complete. Throws with the missing case ids otherwise.
void merge_shards(const std::vector<std::string>& shard_outputs, const std::string& output);

/// Directory of the case files of a study output.
std::string case_dir(const std::string& output);

/// The `towsim study --set` overrides a study file was made with (none: empty).
std::vector<std::string> command_line_set_of(const io::H5File& study_file);

// Building blocks for other executors (the MPI master/worker in engine/mpi/).
/// Fingerprint of the study (program, study text, resolved base configuration), for the ledger and file.
std::string study_fingerprint(const StudyDef& s);
/// Digest of a resolved base configuration (its includes merged), computed once per study.
std::string base_digest(const config::Source& base);
/// Fingerprint of case `id`: program, the resolved base (`digest`) with the case's overrides, output
/// settings and seed.
std::string case_fingerprint(const std::string& digest, const StudyDef& s, const CaseTable& t, std::uint64_t id);
/// True when case `id` has its file in dir, it reads back whole and carries `fingerprint`.
bool case_is_done(const std::string& dir, std::uint64_t id, const StudyDef& s, const std::string& fingerprint);
/// Runs case `id` of the table (from the resolved base and its digest) and writes its case file into dir;
/// returns its status and reason.
CaseFailure run_and_write_case(const config::Source& base, const std::string& digest, const StudyDef& s,
                               const CaseTable& t, std::uint64_t id, const std::string& dir);
/// Creates the case directory (emptied first unless `resume`) and removes half-written files of a killed run.
void prepare_case_dir(const std::string& dir, bool resume);
/// The ledger's header line for a run of the study (time, pid, program, study, fingerprint).
std::string ledger_header(const StudyDef& s, bool resume);
/// Writes the study file from the case files of `ids`, each found in one of `dirs`.
void assemble_study(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                    const std::vector<std::string>& dirs, const std::string& output);

}  // namespace towsim::study
