// towsim-mpi: a study run across MPI ranks (OpenMPI), the cluster counterpart of `towsim study`.
//
//   mpirun -n N towsim-mpi STUDY [-o OUT.h5] [--resume] [--set key=value]... [--fail-on S] [-q]
//
// Every rank runs cases. Rank 0 holds the output's lock, hands out case ids one at a time to the rank that
// asks (dynamic scheduling), runs cases itself on a second thread meanwhile, keeps the ledger and prints
// progress, and assembles the study file at the end. All ranks write their case files into the one case
// directory OUT.d (crash-safe per-case files, as the threaded executor writes them), so `towsim study
// --resume`, `towsim-mpi --resume` and `towsim merge` all work on it and no per-rank folders are left.
// Results equal the threaded executor's to the bit. Exit codes as for towsim study (docs/exit-codes.md).
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "towsim/config/error.hpp"
#include "towsim/config/estimate.hpp"
#include "towsim/io/cf.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/failures.hpp"
#include "towsim/study/progress.hpp"
#include "towsim/study/validate.hpp"

namespace {

using namespace towsim::study;

constexpr int kTagReady = 1, kTagWork = 2;
constexpr auto kPoll = std::chrono::milliseconds(2);  // rank 0's wait between looks for a request
// A finished case travels to rank 0 as {case id, index of its status in kStatuses} ({-1, 0}: none yet).
const std::vector<std::string> kStatuses = {"ok", "error", "infeasible", "diverged", "lost_control"};

long long status_index(const std::string& status) {
  for (std::size_t i = 0; i < kStatuses.size(); ++i)
    if (kStatuses[i] == status) return static_cast<long long>(i);
  return 1;
}

int exit_code_of(const std::exception& e) {
  if (dynamic_cast<const towsim::io::LockError*>(&e)) return 8;
  if (dynamic_cast<const towsim::io::WriteError*>(&e)) return 6;
  if (dynamic_cast<const towsim::config::LimitError*>(&e)) return 7;
  if (dynamic_cast<const towsim::config::ConfigError*>(&e) || dynamic_cast<const std::invalid_argument*>(&e)) return 2;
  return 1;
}

struct Args {
  std::string study, out, fail_on = "error";
  std::vector<std::string> sets;
  bool resume = false, quiet = false, allow_large = false;
};

// Rank 0: serves the workers and runs cases on a second thread until every case is done.
void lead(const StudyDef& s, const CaseTable& t, const Args& a, int size, const std::string& dir) {
  const towsim::config::Source base = towsim::config::Source::from_file(s.base_path);
  const std::string digest = base_digest(base);
  std::vector<std::uint64_t> to_run;
  for (std::uint64_t id : t.case_id)
    if (!case_is_done(dir, id, s, case_fingerprint(digest, s, t, id))) to_run.push_back(id);
  std::ofstream ledger(dir + "/ledger.txt", std::ios::app);
  ledger << ledger_header(s, a.resume) << std::flush;
  if (!ledger) throw towsim::io::WriteError("cannot write " + dir + "/ledger.txt");
  std::mutex m;  // the ledger, the counts and the first error of the local thread
  std::atomic<std::size_t> next{0};
  std::vector<std::size_t> ran(static_cast<std::size_t>(size), 0);
  std::exception_ptr local_error;
  {
    Progress progress(to_run.size(), !a.quiet, s.name);
    const auto record = [&](int rank, std::uint64_t id, const std::string& status) {
      std::lock_guard<std::mutex> l(m);
      ledger << id << " " << status << " " << case_fingerprint(digest, s, t, id) << "\n" << std::flush;
      ++ran[static_cast<std::size_t>(rank)];
      ++progress.done;
      if (status != "ok") ++progress.failed;
    };
    std::thread local([&] {
      try {
        for (std::size_t k = next++; k < to_run.size(); k = next++)
          record(0, to_run[k], run_and_write_case(base, digest, s, t, to_run[k], dir).status);
      } catch (...) {
        std::lock_guard<std::mutex> l(m);
        local_error = std::current_exception();
        next = to_run.size();  // the workers are told to stop
      }
    });
    // Serve work requests until every worker has been told to stop (-1). A blocking receive spins a core in
    // OpenMPI, which the local thread needs: poll, and sleep between polls.
    int stopped = 0;
    while (stopped < size - 1) {
      long long done[2] = {-1, 0};
      MPI_Status st;
      for (int ready = 0; !ready;) {
        MPI_Iprobe(MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &ready, &st);
        if (!ready) std::this_thread::sleep_for(kPoll);
      }
      MPI_Recv(done, 2, MPI_LONG_LONG, st.MPI_SOURCE, kTagReady, MPI_COMM_WORLD, &st);
      if (done[0] >= 0) record(st.MPI_SOURCE, static_cast<std::uint64_t>(done[0]), kStatuses[static_cast<std::size_t>(done[1])]);
      const std::size_t k = next++;
      long long id = k < to_run.size() ? static_cast<long long>(to_run[k]) : -1;
      if (id < 0) ++stopped;
      MPI_Send(&id, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    }
    local.join();
  }
  if (local_error) std::rethrow_exception(local_error);
  assemble_study(s, t, t.case_id, {dir}, a.out);
  std::cout << s.name << ": " << t.case_id.size() << " cases (" << t.case_id.size() - to_run.size() << " already done, "
            << to_run.size() << " run on " << size << " ranks:";
  for (int r = 0; r < size; ++r) std::cout << (r ? ", " : " ") << "rank " << r << " " << ran[static_cast<std::size_t>(r)];
  std::cout << "); wrote " << a.out << "\n";
}

// Ranks 1..N-1: ask rank 0 for a case, run it, report it with the next request.
void work(const StudyDef& s, const CaseTable& t, const std::string& dir) {
  const towsim::config::Source base = towsim::config::Source::from_file(s.base_path);
  const std::string digest = base_digest(base);
  long long done[2] = {-1, 0};
  while (true) {
    MPI_Send(done, 2, MPI_LONG_LONG, 0, kTagReady, MPI_COMM_WORLD);
    long long id = -1;
    MPI_Recv(&id, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (id < 0) break;
    done[0] = id;
    done[1] = status_index(run_and_write_case(base, digest, s, t, static_cast<std::uint64_t>(id), dir).status);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // past ulimit -f a write fails (exit 6), as in towsim
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  CLI::App app{"towsim-mpi: a towsim study across MPI ranks (mpirun -n N towsim-mpi STUDY -o OUT.h5)"};
  app.set_version_flag("--version", towsim::io::program_version(), "Print the version and git commit, and exit");
  Args a;
  app.add_option("study", a.study, "Study definition (YAML)")->required()->check(CLI::ExistingFile);
  auto* out = app.add_option("-o,--output", a.out, "Study HDF5 file (default results/<study name>.h5)");
  app.add_option("--set", a.sets, "Override a key of the base configuration for every case: key.path=value");
  app.add_option("--fail-on", a.fail_on,
                 "Exit 9 when a case ends with one of these statuses (comma-separated error, infeasible, diverged, "
                 "lost_control, or none; default error)");
  app.add_flag("--resume", a.resume, "Keep the cases an interrupted run finished (same configuration); run the rest");
  app.add_flag("-q,--quiet", a.quiet, "No progress output");
  app.add_flag("--allow-large", a.allow_large, "Run even when the estimated size is beyond the limits");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print to standard output and end with 0; a mistake is exit 2. Rank 0 speaks.
    const int code = e.get_exit_code() == 0 ? 0 : 2;
    if (rank == 0) {
      if (code == 0) app.exit(e);
      else std::cerr << "towsim-mpi: error: " << e.what() << "\nrun 'towsim-mpi --help' for the options\n";
    }
    MPI_Finalize();
    return code;
  }

  // Rank 0 checks everything before any rank runs a case, and tells the others whether to go on.
  int code = 0;
  std::optional<towsim::io::OutputLock> lock;
  StudyDef s;
  CaseTable t;
  std::string dir;
  try {
    s = load_study(a.study);
    add_command_line_set(s, a.sets);
    if (out->count() == 0) a.out = "results/" + s.name + ".h5";
    (void)parse_fail_on(a.fail_on);
    t = expand(s);
    dir = case_dir(a.out);
    if (rank == 0) {
      validate_study(s, t);
      if (!a.allow_large) check_study_limits(estimate_study(s, t), {}, size);
      std::filesystem::create_directories(std::filesystem::absolute(a.out).parent_path());
      lock.emplace(towsim::io::OutputLock::acquire(a.out, "towsim-mpi " + a.study));
      prepare_case_dir(dir, a.resume);
    }
  } catch (const std::exception& e) {
    if (rank == 0) std::cerr << "towsim-mpi: " << e.what() << "\n";
    code = exit_code_of(e);
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (code != 0) {
    MPI_Finalize();
    return code;
  }

  try {
    if (rank == 0) {
      lead(s, t, a, size, dir);
      const std::vector<CaseFailure> failures = failures_in(a.out);
      const std::set<std::string> fail_on = parse_fail_on(a.fail_on);
      bool fail = false;
      for (const auto& f : failures) fail = fail || fail_on.count(f.status) > 0;
      if (!failures.empty()) (fail ? std::cerr : std::cout) << failure_summary(failures, t.case_id.size());
      if (fail) code = 9;
    } else {
      work(s, t, dir);
    }
  } catch (const std::exception& e) {
    std::cerr << "towsim-mpi rank " << rank << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, exit_code_of(e));
  }
  lock.reset();
  MPI_Finalize();
  return code;
}
