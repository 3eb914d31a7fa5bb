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
#include <thread>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::study {

namespace fs = std::filesystem;

namespace {

std::string case_file(const std::string& dir, std::uint64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "case_%08llu.h5", static_cast<unsigned long long>(id));
  return (fs::path(dir) / buf).string();
}

struct CaseOutcome {
  CaseSummary summary;
  std::string config_error;  // set when the case's configuration is invalid
  RunResult run;
  bool has_run = false;
  double load_seconds = 0.0, trim_seconds = 0.0;
};

CaseOutcome run_case(const config::Source& base, const StudyDef& s, const CaseTable& t, std::size_t r) {
  CaseOutcome out;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const config::Source src = base.with_overrides(case_overrides(s, t, r));
    const Model model = config::load_model(src, false);
    const auto t1 = std::chrono::steady_clock::now();
    out.load_seconds = std::chrono::duration<double>(t1 - t0).count();
    Eigen::VectorXd x0;
    try {
      x0 = initial_state(model);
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
  } catch (const config::ConfigError& e) {
    out.summary.status = "error";
    out.summary.reason = e.what();
  } catch (const std::exception& e) {
    out.summary.status = "error";
    out.summary.reason = e.what();
  }
  return out;
}

void write_case(const std::string& dir, std::uint64_t id, const StudyDef& s, const CaseOutcome& c) {
  const std::string final_path = case_file(dir, id), tmp = final_path + ".tmp";
  {
    io::H5File f = io::H5File::create(tmp);
    f.set_attr("/", "case_id", static_cast<long long>(id));
    f.set_attr("/", "status", c.summary.status);
    f.set_attr("/", "reason", c.summary.reason);
    f.set_attr("/", "failure_time_s", c.summary.failure_time);
    f.set_attr("/", "seed", static_cast<long long>(s.seed));
    f.set_attr("/", "wall_s", c.has_run ? c.run.wall_seconds : 0.0);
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
    f.set_attr("/", "complete", 1LL);
  }
  fs::rename(tmp, final_path);
}

bool case_done(const std::string& dir, std::uint64_t id) { return fs::exists(case_file(dir, id)); }

void write_study_file(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                      const std::vector<std::string>& dirs, const std::string& path);

// Reads the finished case files of `ids` and writes the study file (temporary name, then rename).
void assemble(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
              const std::vector<std::string>& dirs, const std::string& output) {
  const std::string tmp = output + ".tmp";
  write_study_file(s, t, ids, dirs, tmp);
  fs::rename(tmp, output);
}

void write_study_file(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                      const std::vector<std::string>& dirs, const std::string& tmp) {
  io::H5File out = io::H5File::create(tmp);
  out.set_attr("/", "program", std::string("towsim"));
  out.set_attr("/", "version", std::string(TOWSIM_VERSION));
  out.set_attr("/", "git_commit", std::string(TOWSIM_GIT_COMMIT));
  out.set_attr("/", "created_utc", io::utc_now());
  out.set_attr("/", "study", s.name);
  out.set_attr("/", "study_file", fs::absolute(s.file).lexically_normal().string());
  out.set_attr("/", "design", s.design);
  out.set_attr("/", "seed", static_cast<long long>(s.seed));
  out.write_strings("/study_text", {s.text});
  {
    std::ifstream in(s.base_path);
    std::stringstream ss;
    ss << in.rdbuf();
    out.write_strings("/base_config_text", {ss.str()});
  }
  const std::size_t n = ids.size(), d = t.keys.size();
  std::vector<long long> id_ll(ids.begin(), ids.end());
  out.write("/case", id_ll, {n}, "1");
  // The case table: one dataset per factor, dimension 0 = /case.
  std::vector<std::string> role;
  for (std::size_t c = 0; c < d; ++c) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = t.rows[ids[i]][c];
    const std::string p = "/factors/" + t.keys[c];
    out.write(p, col, {n}, key_units(t.keys[c]));
    out.attach_scale(p, 0, "/case", "case");
  }
  for (std::size_t i = 0; i < n; ++i) role.push_back(t.role.empty() ? "" : t.role[ids[i]]);
  out.write_strings("/role", role);
  out.write_strings("/factor_keys", t.keys);
  out.set_attr("/", "design_factors", static_cast<long long>(s.factors.size()));

  // Per-case results, case files opened in table order; the paths are found once.
  const std::size_t nq = summary_quantities().size(), nc = summary_channels().size();
  std::vector<std::string> path(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& dir : dirs)
      if (case_done(dir, ids[i])) path[i] = case_file(dir, ids[i]);
  // Time histories: one [case, time] table per channel, rows appended case by case (memory stays flat),
  // NaN after the end of a shorter (failed) run. The longest run gives the time axis.
  // Every run of a study has the same output times unless its duration is a factor (then the longest
  // run's are taken), and failed runs have fewer: scan until the first complete history, or all cases.
  std::size_t samples = 0;
  std::vector<double> time_axis;
  const bool varying = std::find(t.keys.begin(), t.keys.end(), "simulation.duration_s") != t.keys.end();
  if (s.histories)
    for (std::size_t i = 0; i < n; ++i) {
      const io::H5File f = io::H5File::open_read(path[i]);
      if (f.exists("/history") && f.shape("/history")[1] > samples) {
        std::vector<std::size_t> dims;
        const auto h = f.read_doubles("/history", &dims);
        samples = dims[1];
        time_axis.assign(h.begin(), h.begin() + static_cast<long>(samples));
      }
      if (!varying && samples > 0 && f.attr_string("/", "status") == "ok") break;
    }
  std::vector<io::RowAppender> hist;
  if (samples > 0) {
    out.write("/histories/time", time_axis, {samples}, "s");
    for (const auto& ch : summary_channels()) hist.emplace_back(out, "/histories/" + ch.name, samples, ch.units, 64);
  }
  std::vector<std::string> status(n), reason(n);
  std::vector<double> failure_time(n), wall(n), values(n * nq), extrema(n * nc * 4), row(samples);
  for (std::size_t i = 0; i < n; ++i) {
    const io::H5File f = io::H5File::open_read(path[i]);
    status[i] = f.attr_string("/", "status");
    reason[i] = f.attr_string("/", "reason");
    failure_time[i] = f.attr_double("/", "failure_time_s");
    wall[i] = f.attr_double("/", "wall_s");
    const auto v = f.read_doubles("/values"), e = f.read_doubles("/extrema");
    std::copy(v.begin(), v.end(), values.begin() + i * nq);
    std::copy(e.begin(), e.end(), extrema.begin() + i * nc * 4);
    std::vector<std::size_t> dims;
    const std::vector<double> h = hist.empty() || !f.exists("/history") ? std::vector<double>{}
                                                                          : f.read_doubles("/history", &dims);
    for (std::size_t c = 0; c < hist.size(); ++c) {
      std::fill(row.begin(), row.end(), NAN);
      if (!h.empty()) {
        const auto first = h.begin() + static_cast<long>((c + 1) * dims[1]);
        std::copy(first, first + static_cast<long>(std::min(dims[1], samples)), row.begin());
      }
      hist[c].append(row.data());
    }
  }
  hist.clear();  // flushes every table
  for (const auto& ch : summary_channels())
    if (samples > 0) {
      out.attach_scale("/histories/" + ch.name, 0, "/case", "case");
      out.attach_scale("/histories/" + ch.name, 1, "/histories/time", "time");
    }
  out.write_strings("/results/status", status);
  out.write_strings("/results/reason", reason);
  out.write("/results/failure_time", failure_time, {n}, "s");
  out.write("/results/wall_time", wall, {n}, "s");
  // A case's random draws come from streams keyed by (seed, case id): with /case this replays any case.
  out.write("/results/seed", std::vector<long long>(n, static_cast<long long>(s.seed)), {n}, "1");
  for (std::size_t q = 0; q < nq; ++q) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = values[i * nq + q];
    const std::string p = "/results/" + summary_quantities()[q].name;
    out.write(p, col, {n}, summary_quantities()[q].units);
    out.attach_scale(p, 0, "/case", "case");
  }
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> block(n * 4);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) block[i * 4 + k] = extrema[(i * nc + c) * 4 + k];
    const std::string p = "/extrema/" + summary_channels()[c].name;
    out.write(p, block, {n, 4}, summary_channels()[c].units + " (min, max); s (times)");
    out.attach_scale(p, 0, "/case", "case");
    io::set_column_names(out, p, {"min", "time_of_min", "max", "time_of_max"},
                         {summary_channels()[c].units, "s", summary_channels()[c].units, "s"});
  }
  out.flush();
}

// Progress: a bar on a terminal, plain lines every 10 s otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool on) : total_(total), on_(on), t0_(std::chrono::steady_clock::now()) {
    if (on_) thread_ = std::thread([this] { loop(); });
  }
  ~Progress() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (on_) print(true);
  }
  std::atomic<std::size_t> done{0}, failed{0};

 private:
  std::size_t total_;
  bool on_, stop_ = false, tty_ = isatty(2) != 0;
  std::chrono::steady_clock::time_point t0_;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread thread_;
  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (!stop_) {
      cv_.wait_for(l, std::chrono::milliseconds(tty_ ? 250 : 10000));
      if (!stop_) print(false);
    }
  }
  void print(bool last) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const std::size_t d = done.load(), f = failed.load();
    const double rate = el > 0 ? d / el : 0.0;
    const double eta = rate > 0 ? (total_ - d) / rate : 0.0;
    char line[200];
    if (tty_) {
      const int w = 30, fill = total_ ? static_cast<int>(w * d / total_) : w;
      std::snprintf(line, sizeof line, "\r[%.*s%*s] %zu/%zu done, %zu failed, %.1f cases/s, ETA %.0f s ",
                    fill, "##############################", w - fill, "", d, total_, f, rate, eta);
      std::fputs(line, stderr);
      if (last) std::fputs("\n", stderr);
    } else {
      std::snprintf(line, sizeof line, "progress: %zu/%zu done, %zu failed, %.1f cases/s, ETA %.0f s\n", d, total_, f,
                    rate, eta);
      std::fputs(line, stderr);
    }
    std::fflush(stderr);
  }
};

}  // namespace

std::string case_dir(const std::string& output) { return output + ".d"; }

bool case_is_done(const std::string& dir, std::uint64_t id) { return case_done(dir, id); }

std::string run_and_write_case(const std::string& base_config, const StudyDef& s, const CaseTable& t, std::uint64_t id,
                               const std::string& dir) {
  const config::Source base = config::Source::from_file(base_config);
  const CaseOutcome c = run_case(base, s, t, static_cast<std::size_t>(id));
  write_case(dir, id, s, c);
  return c.summary.status;
}

void assemble_study(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                    const std::vector<std::string>& dirs, const std::string& output) {
  assemble(s, t, ids, dirs, output);
}

ExecReport run_study(const StudyDef& s, const ExecOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseTable t = expand(s);
  const config::Source base = config::Source::from_file(s.base_path);
  const std::string dir = case_dir(o.output);
  if (fs::exists(dir) && !o.resume) fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(dir))  // half-written files of a killed run
    if (e.path().extension() == ".tmp") fs::remove(e.path());

  ExecReport rep;
  std::vector<std::uint64_t> mine, todo;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (static_cast<int>(t.case_id[r] % o.shards) == o.shard - 1) mine.push_back(t.case_id[r]);
  for (std::uint64_t id : mine) {
    if (case_done(dir, id)) ++rep.skipped;
    else todo.push_back(id);
  }
  rep.cases = mine.size();

  std::mutex ledger_mutex;
  std::ofstream ledger((fs::path(dir) / "ledger.txt").string(), std::ios::app);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> failed{0};
  std::atomic<long long> case_us{0}, setup_us{0}, trim_us{0}, write_us{0};
  {
    Progress progress(todo.size(), o.progress);
    const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(std::max(1, jobs)));
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, todo.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t k = range.begin(); k != range.end(); ++k) {
            if (stop.load()) return;
            const std::uint64_t id = todo[k];
            const CaseOutcome c = run_case(base, s, t, static_cast<std::size_t>(id));
            const auto c1 = std::chrono::steady_clock::now();
            write_case(dir, id, s, c);
            const auto c2 = std::chrono::steady_clock::now();
            case_us += c.has_run ? static_cast<long long>(c.run.wall_seconds * 1e6) : 0;
            setup_us += static_cast<long long>(c.load_seconds * 1e6);
            trim_us += static_cast<long long>(c.trim_seconds * 1e6);
            write_us += std::chrono::duration_cast<std::chrono::microseconds>(c2 - c1).count();
            const bool bad = c.summary.status != "ok";
            if (bad) {
              ++failed;
              ++progress.failed;
              if (o.fail_fast) stop = true;
            }
            ++progress.done;
            std::lock_guard<std::mutex> l(ledger_mutex);
            ledger << id << " " << c.summary.status << "\n" << std::flush;
          }
        },
        tbb::simple_partitioner());
  }
  rep.ran = todo.size();
  rep.failed = failed.load();
  rep.case_seconds = case_us.load() * 1e-6;
  rep.setup_seconds = setup_us.load() * 1e-6;
  rep.trim_seconds = trim_us.load() * 1e-6;
  rep.write_seconds = write_us.load() * 1e-6;
  bool all = true;
  for (std::uint64_t id : mine) all = all && case_done(dir, id);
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
  std::vector<std::string> dirs;
  std::string text, study_file;
  for (const auto& p : shard_outputs) {
    const io::H5File f = io::H5File::open_read(p);
    const std::string this_text = f.read_strings("/study_text").at(0);
    if (text.empty()) {
      text = this_text;
      study_file = f.attr_string("/", "study_file");
    } else if (this_text != text) {
      throw std::runtime_error("merge: " + p + " belongs to a different study");
    }
    if (!fs::is_directory(case_dir(p))) throw std::runtime_error("merge: case directory " + case_dir(p) + " is missing");
    dirs.push_back(case_dir(p));
  }
  const StudyDef s = load_study(study_file);
  if (s.text != text) throw std::runtime_error("merge: " + study_file + " changed since the shards ran");
  const CaseTable t = expand(s);
  std::vector<std::uint64_t> missing;
  for (std::uint64_t id : t.case_id) {
    bool found = false;
    for (const auto& d : dirs) found = found || case_done(d, id);
    if (!found) missing.push_back(id);
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    throw std::runtime_error("merge: " + std::to_string(missing.size()) + " of " + std::to_string(t.case_id.size()) +
                             " cases are not finished in the shards given (" + list +
                             (missing.size() > 20 ? ", ..." : "") + ")");
  }
  assemble(s, t, t.case_id, dirs, output);
}

}  // namespace towsim::study
