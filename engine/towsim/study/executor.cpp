#include "towsim/study/executor.hpp"

#include <limits>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "towsim/config/error.hpp"
#include "towsim/git_commit.hpp"
#include "towsim/config/estimate.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/cf.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/study/progress.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/study_file.hpp"
#include "towsim/study/validate.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::study {

namespace fs = std::filesystem;

namespace {

// Removal on an error path: a failure to remove must not hide the error being reported.
void remove_quietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

std::string case_file(const std::string& dir, std::uint64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "case_%08llu.h5", static_cast<unsigned long long>(id));
  return (fs::path(dir) / buf).string();
}

// FNV-1a (64 bit) over length-prefixed parts: a change detector for resume, not a cryptographic hash.
std::string hash_hex(const std::vector<std::string>& parts) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto eat = [&h](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(p)[i];
      h *= 1099511628211ULL;
    }
  };
  for (const auto& part : parts) {
    const std::uint64_t n = part.size();
    eat(&n, sizeof n);
    eat(part.data(), part.size());
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string program_id() { return std::string("towsim ") + TOWSIM_VERSION + " " + TOWSIM_GIT_COMMIT; }

// What makes a case's results: the program, the case's resolved configuration and the study's output
// settings and seed. The resolved configuration is a function of the resolved base (with its includes;
// `base_digest`, hashed once per study) and the case's overrides (the study's `set`, the output rate
// and the factor values), so those are hashed instead of emitting every case's YAML (1.3 ms a case).
std::string fingerprint_of(const std::string& digest, const StudyDef& s, const std::vector<std::string>& overrides) {
  std::vector<std::string> parts{program_id(), digest, "histories=" + std::to_string(s.histories),
                                 "seed=" + std::to_string(s.seed)};
  parts.insert(parts.end(), overrides.begin(), overrides.end());
  return hash_hex(parts);
}

struct CaseOutcome {
  CaseSummary summary;
  std::string config_error;  // set when the case's configuration is invalid
  std::string fingerprint;
  RunResult run;
  bool has_run = false;
  double load_seconds = 0.0, trim_seconds = 0.0;
};

CaseOutcome run_case(const config::Source& base, const std::string& digest, const StudyDef& s, const CaseTable& t,
                     std::size_t r, bool allow_large) {
  CaseOutcome out;
  const std::vector<std::string> overrides = case_overrides(s, t, r);
  out.fingerprint = fingerprint_of(digest, s, overrides);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const Model model = load_case(base, s, t, r);
    if (!allow_large) config::check_run_limits(config::estimate_run(model), {}, "case " + std::to_string(r));
    const auto t1 = std::chrono::steady_clock::now();
    out.load_seconds = std::chrono::duration<double>(t1 - t0).count();
    Eigen::VectorXd x0;
    std::string trim_warning;
    try {
      x0 = initial_state(model, &trim_warning);
      out.trim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    } catch (const TrimError& e) {
      out.trim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      out.summary.status = "infeasible";
      out.summary.reason = e.what();
      return out;
    }
    out.run = run_simulation(model, x0);
    out.has_run = true;
    out.summary = summarize(model, out.run);
    // A case that ran ok from a trim whose loop could not reach its set point (a towfish short of its depth,
    // its wing's integral at its limit) says so in its reason: the status alone would read as asked for.
    if (out.summary.status == "ok" && !trim_warning.empty()) out.summary.reason = "trim warning: " + trim_warning;
    if (const std::string late = turn_after_end(model); out.summary.status == "ok" && !late.empty())
      out.summary.reason += (out.summary.reason.empty() ? "" : "; ") + ("warning: " + late);
  } catch (const config::ConfigError& e) {
    out.summary.status = e.infeasible() ? "infeasible" : "error";
    for (const config::Problem& p : e.problems()) out.summary.reason += (out.summary.reason.empty() ? "" : "; ") + p.str();
  } catch (const std::bad_alloc&) {
    out.summary.status = "error";
    out.summary.reason = "out of memory";
  } catch (const std::exception& e) {
    out.summary.status = "error";
    out.summary.reason = e.what();
  }
  return out;
}

enum class FileState { missing, ok, stale, invalid };

// Whether the case file at `path` is complete, readable and was made for `fingerprint`; `why` says
// what is wrong otherwise. Every dataset is read, so a truncated file cannot pass.
FileState check_case_file(const std::string& path, std::uint64_t id, const std::string& fingerprint,
                          const StudyDef& s, std::string* why) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return FileState::missing;
  try {
    const io::H5File f = io::H5File::open_read(path);
    if (f.attr_int("/", "complete") != 1) throw std::runtime_error("not marked complete");
    if (f.attr_int("/", "case_id") != static_cast<long long>(id)) throw std::runtime_error("holds another case id");
    const std::string status = f.attr_string("/", "status");
    if (status != "ok" && status != "diverged" && status != "lost_control" && status != "infeasible" && status != "error")
      throw std::runtime_error("unknown status '" + status + "'");
    (void)f.attr_string("/", "reason");
    (void)f.attr_double("/", "failure_time_s");
    (void)f.attr_double("/", "wall_s");
    if (f.read_doubles("/values").size() != summary_quantities().size())
      throw std::runtime_error("/values has the wrong size");
    if (f.read_doubles("/extrema").size() != 4 * summary_channels().size())
      throw std::runtime_error("/extrema has the wrong size");
    if (f.exists("/history")) {
      std::vector<std::size_t> dims;
      const auto h = f.read_doubles("/history", &dims);
      if (dims.size() != 2 || dims[0] != summary_channels().size() + 1 || dims[1] == 0)
        throw std::runtime_error("/history has the wrong shape");
    } else if (s.histories && status == "ok") {
      throw std::runtime_error("/history is missing");
    }
    // Files of earlier versions carry no fingerprint: they are not trusted either.
    std::string fp = "(none)";
    try {
      fp = f.attr_string("/", "fingerprint");
    } catch (const std::exception&) {
    }
    if (fp != fingerprint) {
      if (why) *why = "made by another configuration (fingerprint " + fp + ", now " + fingerprint + ")";
      return FileState::stale;
    }
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return FileState::invalid;
  }
  return FileState::ok;
}

void write_case(const std::string& dir, std::uint64_t id, const StudyDef& s, const CaseOutcome& c) {
  const std::string final_path = case_file(dir, id), tmp = final_path + ".tmp";
  {
    // Built in memory and written with every write checked: a full disk gives WriteError, never a
    // truncated file that looks finished.
    io::H5File f = io::H5File::create_in_memory(tmp);
    f.set_attr("/", "case_id", static_cast<long long>(id));
    f.set_attr("/", "status", c.summary.status);
    f.set_attr("/", "reason", c.summary.reason);
    f.set_attr("/", "failure_time_s", c.summary.failure_time);
    f.set_attr("/", "seed", static_cast<long long>(s.seed));
    f.set_attr("/", "wall_s", c.has_run ? c.run.wall_seconds : 0.0);
    f.set_attr("/", "fingerprint", c.fingerprint);
    f.set_attr("/", "source", io::program_version());
    std::vector<double> values = c.summary.values, extrema = c.summary.extrema;
    values.resize(summary_quantities().size(), NAN);
    extrema.resize(4 * summary_channels().size(), NAN);
    // A case file is a staging record, kept small (few objects) because one is written per case; the
    // study file carries the names, units and axes. Rows follow summary_quantities() / summary_channels().
    f.write("/values", values, {values.size()}, "per summary_quantities()");
    f.write("/extrema", extrema, {summary_channels().size(), 4}, "per summary_channels(): min, t_min, max, t_max");
    if (s.histories && c.has_run && c.run.history.samples() > 0) {
      const TimeHistory& h = c.run.history;
      std::vector<double> block;
      block.reserve((summary_channels().size() + 1) * h.samples());
      block.insert(block.end(), h.columns[0].begin(), h.columns[0].end());
      for (const auto& ch : summary_channels()) {
        const int k = h.column(ch.name);  // absent (a channel of a part this model lacks): NaN
        if (k < 0)
          block.insert(block.end(), h.samples(), std::numeric_limits<double>::quiet_NaN());
        else
          block.insert(block.end(), h.columns[k].begin(), h.columns[k].end());
      }
      f.write_uncompressed("/history", block, {summary_channels().size() + 1, h.samples()},
                           "time [s], then per summary_channels()");
    }
    if (c.has_run && !c.run.events.empty()) write_events(f, "/events", c.run.events);
    f.set_attr("/", "complete", 1LL);
    f.commit(tmp);
  }
  // Reopened and checked before it counts as done.
  std::string why;
  if (check_case_file(tmp, id, c.fingerprint, s, &why) != FileState::ok) {
    remove_quietly(tmp);
    throw io::WriteError("case file " + tmp + " does not read back after writing: " + why);
  }
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw io::WriteError("cannot rename " + tmp + " to " + final_path + ": " + ec.message());
  }
}

// Reads the finished case files of `ids` and writes the study file (temporary name, then rename).
// A failure to write is a WriteError naming the study file; a case file that does not read (it passed
// its check, so it changed since) is removed, so that --resume runs it again.
void assemble(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
              const std::vector<std::string>& dirs, const std::string& output) {
  const std::string tmp = output + ".tmp";
  std::vector<std::string> paths(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    for (const auto& dir : dirs)
      if (fs::exists(case_file(dir, ids[i]))) paths[i] = case_file(dir, ids[i]);
    if (paths[i].empty())
      throw CaseReadError("case " + std::to_string(ids[i]) + " has no case file: run the study again with --resume");
  }
  try {
    write_study_file(s, t, ids, paths, tmp);
    const io::H5File back = io::H5File::open_read(tmp);  // reopened and checked before the rename
    if (back.read_ints("/case").size() != ids.size() || back.read_strings("/results/status").size() != ids.size())
      throw io::WriteError("the study file " + tmp + " does not read back after writing");
  } catch (const io::WriteError&) {
    remove_quietly(tmp);
    throw;
  } catch (const CaseReadError&) {
    remove_quietly(tmp);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(tmp);
    throw io::WriteError("cannot write the study file " + output + ": " + e.what());
  }
  std::error_code ec;
  fs::rename(tmp, output, ec);
  if (ec) {
    remove_quietly(tmp);
    throw io::WriteError("cannot rename " + tmp + " to " + output + ": " + ec.message());
  }
}

}  // namespace

std::string case_dir(const std::string& output) { return output + ".d"; }

std::vector<std::string> command_line_set_of(const io::H5File& f) {
  return f.has_attr("/", "command_line_set") ? f.attr_strings("/", "command_line_set")
                                                              : std::vector<std::string>{};
}

std::string study_fingerprint(const StudyDef& s) {
  std::string base_text;
  try {
    base_text = config::Source::from_file(s.base_path).resolved_text();
  } catch (const std::exception& e) {
    base_text = std::string("(unreadable: ") + e.what() + ")";
  }
  std::vector<std::string> parts{program_id(), s.text, base_text};
  parts.insert(parts.end(), s.command_line_set.begin(), s.command_line_set.end());
  return hash_hex(parts);
}

std::string base_digest(const config::Source& base) { return hash_hex({base.resolved_text()}); }

std::string case_fingerprint(const std::string& digest, const StudyDef& s, const CaseTable& t, std::uint64_t id) {
  return fingerprint_of(digest, s, case_overrides(s, t, static_cast<std::size_t>(id)));
}

StudyEstimate estimate_study(const StudyDef& s, const CaseTable& t, int shard, int shards) {
  StudyEstimate e;
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (static_cast<int>(t.case_id[r] % shards) == shard - 1) rows.push_back(r);
  e.cases = rows.size();
  if (rows.empty()) return e;
  const config::Source base = config::Source::from_file(s.base_path);
  const std::size_t n_sample = std::min<std::size_t>(rows.size(), 64);
  double seconds = 0.0, bytes = 0.0;
  std::size_t sampled = 0;
  for (std::size_t k = 0; k < n_sample; ++k) {
    const std::size_t r = rows[k * (rows.size() - 1) / std::max<std::size_t>(1, n_sample - 1)];
    try {
      const Model m = load_case(base, s, t, r);
      const config::RunEstimate re = config::estimate_run(m);
      if (!(re.steps <= e.worst.steps) || !(re.bytes <= e.worst.bytes) || sampled == 0) {
        e.worst = re;
        e.worst_case = t.case_id[r];
      }
      seconds += re.seconds;
      // Per case: its case file (time + 7 channels) and its rows of the study file (7 channels).
      bytes += 8.0 * re.samples * (1 + 2 * summary_channels().size()) + 4096.0;
      ++sampled;
    } catch (const std::exception&) {  // an invalid case is recorded as an error when it runs
    }
  }
  if (sampled > 0) {
    e.case_seconds = seconds / static_cast<double>(sampled);
    e.bytes = bytes / static_cast<double>(sampled) * static_cast<double>(e.cases);
  }
  return e;
}

double StudyEstimate::wall_seconds(int jobs) const {
  const int j = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return case_seconds * static_cast<double>(cases) / j;
}

std::string StudyEstimate::str(int jobs) const {
  return std::to_string(cases) + " cases, about " + config::human_seconds(wall_seconds(jobs)) + " wall, " +
         config::human_bytes(bytes) + " of output (largest case " + std::to_string(worst_case) + ": " + worst.str() +
         ")";
}

void check_study_limits(const StudyEstimate& e, const config::RunLimits& l, int jobs) {
  const auto refuse = [&](const std::string& why) {
    throw config::LimitError("the study is too large: " + why + ". Estimate: " + e.str(jobs) +
                             ". Check the study file, or pass --allow-large to run it anyway");
  };
  if (!(static_cast<double>(e.cases) <= l.max_cases))
    refuse(std::to_string(e.cases) + " cases (limit " + std::to_string(static_cast<long long>(l.max_cases)) + ")");
  // The largest case on its own first: its message names the configuration keys to look at.
  config::check_run_limits(e.worst, l, "case " + std::to_string(e.worst_case) + " of the study");
  if (!(e.bytes <= l.max_study_bytes))
    refuse(config::human_bytes(e.bytes) + " of output (limit " + config::human_bytes(l.max_study_bytes) + ")");
}

bool case_is_done(const std::string& dir, std::uint64_t id, const StudyDef& s, const std::string& fingerprint) {
  return check_case_file(case_file(dir, id), id, fingerprint, s, nullptr) == FileState::ok;
}

CaseFailure run_and_write_case(const config::Source& base, const std::string& digest, const StudyDef& s,
                               const CaseTable& t, std::uint64_t id, const std::string& dir) {
  const CaseOutcome c = run_case(base, digest, s, t, static_cast<std::size_t>(id), false);
  write_case(dir, id, s, c);
  return {id, c.summary.status, c.summary.reason};
}

// What a study keeps in its case folder: case files (and their half-written .tmp) and the ledger.
bool study_artifact(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name == "ledger.txt") return true;
  const std::string stem = name.size() > 4 && name.substr(name.size() - 4) == ".tmp" ? name.substr(0, name.size() - 4) : name;
  return stem.size() == 16 && stem.rfind("case_", 0) == 0 && stem.substr(13) == ".h5" &&
         std::all_of(stem.begin() + 5, stem.begin() + 13, [](char c) { return c >= '0' && c <= '9'; });
}

void prepare_case_dir(const std::string& dir, bool resume) {
  std::error_code ec;
  // A fresh run empties the folder of an earlier run of the study, and nothing else: a file, or a folder
  // that holds anything but case files and a ledger, is not a study's to delete.
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw io::WriteError(dir + " exists and is not a folder: a study keeps its case files there; move it away or "
                         "choose another -o");
  if (fs::exists(dir) && !resume) {
    for (const auto& e : fs::directory_iterator(dir))
      if (!e.is_regular_file() || !study_artifact(e.path()))
        throw io::WriteError(dir + " holds " + e.path().filename().string() + ", which is not a study's case file: "
                             "a fresh run would delete it with the folder; move it away or choose another -o");
    fs::remove_all(dir, ec);
  }
  if (ec) throw io::WriteError("cannot clear " + dir + ": " + ec.message());
  fs::create_directories(dir, ec);
  if (ec) throw io::WriteError("cannot create " + dir + ": " + ec.message());
  for (const auto& e : fs::directory_iterator(dir))  // half-written files of a killed run
    if (e.path().extension() == ".tmp") fs::remove(e.path());
}

// The cases that the ledger of earlier runs into `dir` records as written (a missing or unreadable ledger
// records none).
std::set<std::uint64_t> ledger_written(const std::string& dir) {
  std::set<std::uint64_t> out;
  std::ifstream in((fs::path(dir) / "ledger.txt").string());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::uint64_t id = 0;
    std::string status, fingerprint;
    if (ls >> id >> status >> fingerprint) out.insert(id);
  }
  return out;
}

std::string ledger_header(const StudyDef& s, bool resume) {
  return "# " + io::utc_now() + " pid " + std::to_string(getpid()) + " " + program_id() + " study " + s.file +
         " fingerprint " + study_fingerprint(s) + (resume ? " (resume)" : "") + "\n";
}

void assemble_study(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                    const std::vector<std::string>& dirs, const std::string& output) {
  assemble(s, t, ids, dirs, output);
}

ExecReport run_study(const StudyDef& s, const ExecOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseTable t = expand(s);
  const config::Source base = config::Source::from_file(s.base_path);
  const std::string digest = base_digest(base);
  const std::string dir = case_dir(o.output);
  // Checked here as well as by each front end (towsim study, towsim.study): a device named as the output
  // would be replaced by the study file.
  if (const std::string problem = io::output_file_problem(o.output); !problem.empty())
    throw io::WriteError("study output: " + problem);
  if (const std::string run = io::run_file_at(o.output); !run.empty())  // (towsim.study, towsim-mpi, uncertainty)
    throw std::runtime_error("study output: '" + o.output + "' is the file of " + run +
                             " (towsim run): a study would replace it; give the study another output");
  // One writer per output: a second process fails here, before it touches anything.
  const io::OutputLock lock = io::OutputLock::acquire(o.output, o.command.empty() ? "towsim study " + s.file : o.command);
  prepare_case_dir(dir, o.resume);

  ExecReport rep;
  rep.fingerprint = study_fingerprint(s);
  std::vector<std::uint64_t> mine, pending;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (static_cast<int>(t.case_id[r] % o.shards) == o.shard - 1) mine.push_back(t.case_id[r]);
  // A finished case is kept only when its file reads back whole and was made by the same configuration
  // (fingerprint); any other file is removed and its case runs again.
  const std::set<std::uint64_t> written = o.resume ? ledger_written(dir) : std::set<std::uint64_t>{};
  for (std::uint64_t id : mine) {
    const std::string path = case_file(dir, id);
    if (!fs::exists(path)) {  // (the fingerprint costs a configuration: only for files to check)
      // Written by an earlier run and gone since (deleted, or lost with a disk): named, as a stale file is.
      if (written.count(id)) rep.lost.push_back(id);
      pending.push_back(id);
      continue;
    }
    std::string why;
    switch (check_case_file(path, id, case_fingerprint(digest, s, t, id), s, &why)) {
      case FileState::ok: {
        ++rep.skipped;
        const io::H5File f = io::H5File::open_read(path);
        const std::string status = f.attr_string("/", "status");
        if (status != "ok") rep.failures.push_back({id, status, f.attr_string("/", "reason")});
        continue;
      }
      case FileState::missing:
        break;
      case FileState::stale:
        rep.stale.push_back(id);
        fs::remove(path);
        break;
      case FileState::invalid:
        rep.invalid.push_back(id);
        rep.invalid_reasons.push_back(why);
        fs::remove(path);
        break;
    }
    pending.push_back(id);
  }
  rep.cases = mine.size();

  std::mutex ledger_mutex;
  std::ofstream ledger((fs::path(dir) / "ledger.txt").string(), std::ios::app);
  ledger << ledger_header(s, o.resume) << std::flush;
  if (!ledger) throw io::WriteError("cannot write " + (fs::path(dir) / "ledger.txt").string());
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> failed{0}, ran{0};
  std::atomic<long long> case_us{0}, setup_us{0}, trim_us{0}, write_us{0};
  std::mutex error_mutex;
  std::exception_ptr first_error;  // a case file that could not be written: the study stops
  std::vector<char> done(t.rows.size(), 0);
  for (std::uint64_t id : mine) done[id] = 1;
  for (std::uint64_t id : pending) done[id] = 0;
  {
    Progress progress(pending.size(), o.progress);
    const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(std::max(1, jobs)));
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, pending.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t k = range.begin(); k != range.end(); ++k) {
            if (stop.load() || (o.cancel && o.cancel->load())) return;
            const std::uint64_t id = pending[k];
            try {
              const CaseOutcome c = run_case(base, digest, s, t, static_cast<std::size_t>(id), o.allow_large);
              const auto c1 = std::chrono::steady_clock::now();
              write_case(dir, id, s, c);
              const auto c2 = std::chrono::steady_clock::now();
              ++ran;
              done[id] = 1;
              case_us += c.has_run ? static_cast<long long>(c.run.wall_seconds * 1e6) : 0;
              setup_us += static_cast<long long>(c.load_seconds * 1e6);
              trim_us += static_cast<long long>(c.trim_seconds * 1e6);
              write_us += std::chrono::duration_cast<std::chrono::microseconds>(c2 - c1).count();
              const bool bad = c.summary.status != "ok";
              ++progress.done;
              std::lock_guard<std::mutex> l(ledger_mutex);
              if (bad) {
                ++failed;
                ++progress.failed;
                rep.failures.push_back({id, c.summary.status, c.summary.reason});
                if (o.fail_fast) stop = true;
              }
              ledger << id << " " << c.summary.status << " " << c.fingerprint << "\n" << std::flush;
            } catch (...) {
              stop = true;
              std::lock_guard<std::mutex> l(error_mutex);
              if (!first_error) first_error = std::current_exception();
            }
          }
        },
        tbb::simple_partitioner());
  }
  std::sort(rep.failures.begin(), rep.failures.end(),
            [](const CaseFailure& a, const CaseFailure& b) { return a.id < b.id; });
  rep.ran = ran.load();
  rep.failed = failed.load();
  rep.case_seconds = case_us.load() * 1e-6;
  rep.setup_seconds = setup_us.load() * 1e-6;
  rep.trim_seconds = trim_us.load() * 1e-6;
  rep.write_seconds = write_us.load() * 1e-6;
  if (first_error) std::rethrow_exception(first_error);
  bool all = true;
  for (std::uint64_t id : mine) all = all && done[id];
  if (all) {
    const auto a0 = std::chrono::steady_clock::now();
    assemble(s, t, mine, {dir}, o.output);
    rep.assemble_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
    rep.complete = true;
  }
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

void merge_shards(const std::vector<std::string>& shard_outputs, const std::string& output) {
  if (shard_outputs.empty()) throw std::runtime_error("merge: no shard files given");
  if (const std::string run = io::run_file_at(output); !run.empty())
    throw std::runtime_error("merge: '" + output + "' is the file of " + run +
                             " (towsim run): the merged study would replace it; give it another output");
  std::vector<std::string> dirs;
  std::string text, study_file;
  std::vector<std::string> sets;
  std::set<long long> in_given;  // the case ids of the shards given
  for (const auto& p : shard_outputs) {
    if (std::count(shard_outputs.begin(), shard_outputs.end(), p) > 1)
      throw std::runtime_error("merge: " + p + " is given more than once");
    if (!fs::exists(p))
      throw std::runtime_error(fs::is_directory(case_dir(p))
                                   ? "merge: shard " + p + " did not finish (" + case_dir(p) +
                                         " holds the cases it ran): run its towsim study again with --resume, then merge"
                                   : "merge: shard " + p + " does not exist");
    require_study_file(p, "merge");
    const io::H5File f = io::H5File::open_read(p);
    const std::string this_text = f.read_strings("/study_text").at(0);
    const std::vector<std::string> this_sets = command_line_set_of(f);
    if (text.empty()) {
      text = this_text;
      sets = this_sets;
      study_file = f.attr_string("/", "study_file");
    } else if (this_text != text || this_sets != sets) {
      throw std::runtime_error("merge: " + p + " belongs to a different study (or was run with other --set values)");
    }
    if (!fs::is_directory(case_dir(p))) throw std::runtime_error("merge: case directory " + case_dir(p) + " is missing");
    dirs.push_back(case_dir(p));
    for (const long long id : f.read_ints("/case")) in_given.insert(id);
  }
  StudyDef s = load_study(study_file);
  if (s.text != text) throw std::runtime_error("merge: " + study_file + " changed since the shards ran");
  add_command_line_set(s, sets);
  const io::OutputLock lock = io::OutputLock::acquire(output, "towsim merge " + output);
  const CaseTable t = expand(s);
  const std::string digest = base_digest(config::Source::from_file(s.base_path));
  std::vector<std::uint64_t> missing;
  std::string stale;
  for (std::uint64_t id : t.case_id) {
    const std::string fp = case_fingerprint(digest, s, t, id);
    bool found = false;
    for (const auto& d : dirs) {
      std::string why;
      const FileState st = check_case_file(case_file(d, id), id, fp, s, &why);
      found = found || st == FileState::ok;
      if (st == FileState::stale || st == FileState::invalid)
        if (stale.empty()) stale = " (e.g. " + case_file(d, id) + ": " + why + ")";
    }
    if (!found) missing.push_back(id);
  }
  if (!missing.empty()) {
    // Cases of no shard given: a shard's file is missing from the command line, not unfinished.
    std::size_t elsewhere = 0;
    for (std::uint64_t id : missing) elsewhere += in_given.count(static_cast<long long>(id)) == 0;
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    const std::string count = std::to_string(missing.size()) + " of " + std::to_string(t.case_id.size()) + " cases";
    const std::string ids = " (" + list + (missing.size() > 20 ? ", ..." : "") + ")";
    if (elsewhere == missing.size())
      throw std::runtime_error("merge: " + count + " belong to none of the " + std::to_string(shard_outputs.size()) +
                               " shard files given" + ids + ": give every shard's file to merge");
    throw std::runtime_error("merge: " + count + " are not finished in the shards given" + ids + stale +
                             (elsewhere > 0 ? "; " + std::to_string(elsewhere) +
                                                  " of them belong to none of the shard files given (give every "
                                                  "shard's file), the others: run their shards again with --resume"
                                            : "; run their shards again with --resume"));
  }
  assemble(s, t, t.case_id, dirs, output);
}

}  // namespace towsim::study
