// Study execution: expands a study into cases, runs them on all cores (oneTBB, dynamic scheduling, one
// model and scratch per case), and keeps every finished case safe against a kill at any moment.
//
// Crash safety: each finished case is written to its own small HDF5 file in OUT.d/, first under a
// temporary name and then renamed into place (atomic on POSIX), and a line is appended to OUT.d/ledger.txt.
// A case counts as done exactly when its file exists; `--resume` runs only the others. Once all cases
// of the run (or shard) are done, the study file OUT is assembled from the case files (again via a
// temporary file and a rename). Results do not depend on the number of threads or the order of execution:
// every dataset but the wall times is bit-identical for -j 1 and -j N.
#pragma once
#include <string>
#include <vector>

#include "towsim/study/study_def.hpp"

namespace towsim::study {

struct ExecOptions {
  std::string output;      ///< study HDF5 file; case files go to output + ".d"
  int jobs = 0;            ///< 0: all cores
  int shard = 1, shards = 1;  ///< run the cases with id % shards == shard - 1
  bool resume = false;     ///< keep finished cases of an earlier, interrupted run
  bool fail_fast = false;  ///< stop at the first failed case
  bool progress = true;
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
};

ExecReport run_study(const StudyDef& study, const ExecOptions& options);

/// Joins shard outputs (their OUT.d directories) into one study file, after checking that every case of
/// the study is present and complete. Throws with the missing case ids otherwise.
void merge_shards(const std::vector<std::string>& shard_outputs, const std::string& output);

/// Directory of the case files of a study output.
std::string case_dir(const std::string& output);

// Building blocks for other executors (the MPI master/worker in engine/mpi/).
/// True when case `id` has its (complete, renamed) file in dir.
bool case_is_done(const std::string& dir, std::uint64_t id);
/// Runs case `id` of the table and writes its case file into dir; returns its status.
std::string run_and_write_case(const std::string& base_config, const StudyDef& s, const CaseTable& t, std::uint64_t id,
                               const std::string& dir);
/// Writes the study file from the case files of `ids`, each found in one of `dirs`.
void assemble_study(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                    const std::vector<std::string>& dirs, const std::string& output);

}  // namespace towsim::study
