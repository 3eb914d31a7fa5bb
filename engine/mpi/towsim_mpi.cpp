// towsim-mpi: a study run master/worker across MPI ranks (OpenMPI).
//
//   mpirun -n N towsim-mpi STUDY -o out.h5 [--resume]
//
// Rank 0 is the master: it hands out case ids one at a time to whichever worker asks (dynamic
// scheduling) and assembles the study file at the end. Each worker rank r writes its finished cases into
// its own directory out.h5.rank<r>.d (crash-safe per-case files, as in the threaded executor), so the
// ranks share nothing but messages; the merge checks that every case is present. With one rank the
// master runs the cases itself. Results equal the threaded executor's to the bit.
#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "towsim/config/error.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/study/executor.hpp"

namespace {

constexpr int kTagReady = 1, kTagWork = 2;

std::string rank_dir(const std::string& out, int r) { return out + ".rank" + std::to_string(r) + ".d"; }

int usage() {
  std::cerr << "usage: mpirun -n N towsim-mpi STUDY -o OUT.h5 [--resume]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::string study_file, out;
  bool resume = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "-o") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--resume")) resume = true;
    else if (study_file.empty()) study_file = argv[i];
    else return MPI_Finalize(), usage();
  }
  if (study_file.empty() || out.empty()) return MPI_Finalize(), usage();

  int code = 0;
  try {
    using namespace towsim::study;
    const StudyDef s = load_study(study_file);
    const CaseTable t = expand(s);
    std::vector<std::string> dirs;
    for (int r = 0; r < size; ++r) dirs.push_back(rank_dir(out, r));
    const std::string mine = dirs[rank];
    // Rank 0 holds the output's lock for the whole run (a second towsim or towsim-mpi fails at once).
    std::optional<towsim::io::OutputLock> lock;
    if (rank == 0) lock.emplace(towsim::io::OutputLock::acquire(out, "towsim-mpi " + study_file));
    if (!resume && std::filesystem::exists(mine)) std::filesystem::remove_all(mine);
    std::filesystem::create_directories(mine);
    MPI_Barrier(MPI_COMM_WORLD);

    if (rank == 0) {
      std::vector<std::uint64_t> todo;
      const std::string digest = base_digest(towsim::config::Source::from_file(s.base_path));
      for (std::uint64_t id : t.case_id) {
        const std::string fp = case_fingerprint(digest, s, t, id);
        bool done = false;
        for (const auto& d : dirs) done = done || case_is_done(d, id, s, fp);
        if (!done) todo.push_back(id);
      }
      std::size_t next = 0, failed = 0;
      if (size == 1) {
        for (std::uint64_t id : todo) failed += run_and_write_case(s.base_path, s, t, id, mine) != "ok";
      } else {
        // Serve work requests until every worker has been told to stop (-1).
        int stopped = 0;
        while (stopped < size - 1) {
          long long status = 0;
          MPI_Status st;
          MPI_Recv(&status, 1, MPI_LONG_LONG, MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &st);
          failed += status == 1;
          long long id = next < todo.size() ? static_cast<long long>(todo[next++]) : -1;
          if (id < 0) ++stopped;
          MPI_Send(&id, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
        }
      }
      assemble_study(s, t, t.case_id, dirs, out);
      std::cout << s.name << ": " << t.case_id.size() << " cases, " << todo.size() << " run on " << size
                << " ranks, " << failed << " failed; wrote " << out << "\n";
    } else {
      long long status = 0;  // 0: first request or ok, 1: the last case failed
      while (true) {
        MPI_Send(&status, 1, MPI_LONG_LONG, 0, kTagReady, MPI_COMM_WORLD);
        long long id = -1;
        MPI_Recv(&id, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (id < 0) break;
        status = run_and_write_case(s.base_path, s, t, static_cast<std::uint64_t>(id), mine) == "ok" ? 0 : 1;
      }
    }
  } catch (const std::exception& e) {
    // Exit codes as for towsim (docs/exit-codes.md): 8 output locked, 6 write failed, 2 bad input.
    std::cerr << "towsim-mpi rank " << rank << ": " << e.what() << "\n";
    code = dynamic_cast<const towsim::io::LockError*>(&e)    ? 8
           : dynamic_cast<const towsim::io::WriteError*>(&e) ? 6
           : dynamic_cast<const towsim::config::ConfigError*>(&e) ? 2
                                                                   : 1;
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  MPI_Finalize();
  return code;
}
