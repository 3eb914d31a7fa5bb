#include "towsim/study/study_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "towsim/config/source.hpp"
#include "towsim/io/cf.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/study/executor.hpp"

namespace towsim::study {

namespace fs = std::filesystem;

namespace {

// Whether t is an output time k / rate (to rounding).
bool on_grid(double t, double rate) {
  const double k = t * rate;
  return std::abs(k - std::round(k)) <= 1e-9 * std::max(1.0, k);
}

// Opens a case file for assembly; an unreadable one is removed and reported.
io::H5File open_case(const std::string& path) {
  try {
    return io::H5File::open_read(path);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(path, ec);
    throw CaseReadError("case file " + path + " is unreadable (" + e.what() +
                        "); it was removed: run the study again with --resume to re-run that case");
  }
}

// One group of the study file: its `case` coordinate and the factor values as auxiliary coordinates.
struct CaseGroup {
  io::H5File& f;
  std::string group;
  const std::vector<std::string>& keys;

  void begin(const std::vector<long long>& ids, const std::vector<std::vector<double>>& factor_values) {
    io::write_coordinate(f, group, "case", ids, "1", "case id (row of the study's case table)");
    for (std::size_t c = 0; c < keys.size(); ++c) {
      const std::string p = group + "/" + keys[c];
      f.write(p, factor_values[c], {ids.size()}, key_units(keys[c]));
      io::set_long_name(f, p, "study factor " + keys[c]);
      io::attach_dims(f, p, group, {"case"});
    }
  }
  // A data variable on `dims` (the first is always `case`) with its long name and the factor coordinates.
  void describe(const std::string& name, const std::string& text, const std::vector<std::string>& dims = {"case"}) {
    const std::string p = group + "/" + name;
    io::set_long_name(f, p, text);
    io::attach_dims(f, p, group, dims);
    io::set_coordinates(f, p, keys);
  }
  void numbers(const std::string& name, const std::vector<double>& v, const std::string& units, const std::string& text) {
    f.write(group + "/" + name, v, {v.size()}, units);
    describe(name, text);
  }
  void strings(const std::string& name, const std::vector<std::string>& v, const std::string& text) {
    f.write_strings(group + "/" + name, v);
    describe(name, text);
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void write_study_file(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                      const std::vector<std::string>& case_paths, const std::string& path) {
  io::H5File out = io::H5File::create(path);
  io::write_provenance(out, "towsim study " + s.name + " (" + s.design + ")", "towsim study " + s.file);
  out.set_attr("/", "fingerprint", study_fingerprint(s));
  out.set_attr("/", "study", s.name);
  out.set_attr("/", "study_file", fs::absolute(s.file).lexically_normal().string());
  out.set_attr("/", "design", s.design);
  out.set_attr("/", "seed", static_cast<long long>(s.seed));
  out.set_attr("/", "design_factors", static_cast<long long>(s.factors.size()));
  out.set_attr("/", "base_digest", base_digest(config::Source::from_file(s.base_path)));
  if (!s.command_line_set.empty()) out.set_attr_strings("/", "command_line_set", s.command_line_set);
  out.write_string("/study_text", s.text);
  io::set_long_name(out, "/study_text", "the study file as given (YAML)");
  out.write_string("/base_config_text", read_text(s.base_path));
  io::set_long_name(out, "/base_config_text", "the base run configuration as given (YAML)");

  const std::size_t n = ids.size(), d = t.keys.size();
  const std::vector<long long> id_ll(ids.begin(), ids.end());
  std::vector<std::vector<double>> factor_values(d, std::vector<double>(n));
  std::vector<std::string> role(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < d; ++c) factor_values[c][i] = t.rows[ids[i]][c];
    role[i] = t.role.empty() ? "" : t.role[ids[i]];
  }
  // The root: case ids, Saltelli roles and the factor keys (design factors, then tied).
  io::write_coordinate(out, "/", "case", id_ll, "1", "case id (row of the study's case table)");
  out.write_strings("/role", role);
  io::set_long_name(out, "/role", "Saltelli role of the case (A, B, AB_<factor>; empty for other designs)");
  io::attach_dims(out, "/role", "/", {"case"});
  out.write_strings("/factor_keys", t.keys);
  out.make_scale("/factor_keys", "factor_keys");
  io::set_long_name(out, "/factor_keys", "factor configuration keys (design factors, then tied factors)");
  CaseGroup factors{out, "/factors", t.keys};
  factors.begin(id_ll, factor_values);

  // Per-case results, case files opened in table order.
  const std::size_t nq = summary_quantities().size(), nc = summary_channels().size();
  // Time histories: one [case, time] table per channel, rows appended case by case (memory stays flat),
  // NaN after the end of a shorter (failed) run. Every run of a study has the same output times unless its
  // duration is a factor (then the longest run's are taken), and failed runs have fewer: scan until the
  // first complete history, or all cases.
  std::size_t samples = 0;
  std::vector<double> time_axis;
  const bool varying = std::find(t.keys.begin(), t.keys.end(), "simulation.duration_s") != t.keys.end();
  if (s.histories)
    for (std::size_t i = 0; i < n; ++i) {
      const io::H5File f = open_case(case_paths[i]);
      if (f.exists("/history") && f.shape("/history")[1] > samples) {
        std::vector<std::size_t> dims;
        const auto h = f.read_doubles("/history", &dims);
        // A run that lost control ends on the state that lost it, off the output grid: not a time of the
        // study's axis (the grid's times are k / rate).
        std::size_t n_grid = dims[1];
        if (f.attr_string("/", "status") != "ok" && n_grid > 1 && !on_grid(h[n_grid - 1], s.output_rate)) --n_grid;
        if (n_grid > samples) {
          samples = n_grid;
          time_axis.assign(h.begin(), h.begin() + static_cast<long>(samples));
        }
      }
      if (!varying && samples > 0 && f.attr_string("/", "status") == "ok") break;
    }
  CaseGroup histories{out, "/histories", t.keys};
  std::vector<io::RowAppender> hist;
  if (samples > 0) {
    histories.begin(id_ll, factor_values);
    io::write_time_coordinate(out, "/histories", time_axis, io::long_name("time"));
    for (const auto& ch : summary_channels()) hist.emplace_back(out, "/histories/" + ch.name, samples, ch.units, 64);
  }
  std::vector<std::string> status(n), reason(n);
  std::vector<double> failure_time(n), wall(n), values(n * nq), extrema(n * nc * 4), row(samples);
  std::vector<Event> events;  // every case's, in one table with each event's case row
  std::vector<long long> event_case;
  for (std::size_t i = 0; i < n; ++i) {
    const io::H5File f = open_case(case_paths[i]);
    if (f.exists("/events/time")) {
      const auto et = f.read_doubles("/events/time");
      const auto ek = f.read_strings("/events/kind"), ed = f.read_strings("/events/detail");
      for (std::size_t k = 0; k < et.size(); ++k) events.push_back({et[k], ek[k], ed[k]});
      event_case.insert(event_case.end(), et.size(), static_cast<long long>(i));
    }
    status[i] = f.attr_string("/", "status");
    reason[i] = f.attr_string("/", "reason");
    failure_time[i] = f.attr_double("/", "failure_time_s");
    wall[i] = f.attr_double("/", "wall_s");
    const auto v = f.read_doubles("/values"), e = f.read_doubles("/extrema");
    std::copy(v.begin(), v.end(), values.begin() + static_cast<long>(i * nq));
    std::copy(e.begin(), e.end(), extrema.begin() + static_cast<long>(i * nc * 4));
    std::vector<std::size_t> dims;
    const std::vector<double> h = hist.empty() || !f.exists("/history") ? std::vector<double>{}
                                                                          : f.read_doubles("/history", &dims);
    for (std::size_t c = 0; c < hist.size(); ++c) {
      std::fill(row.begin(), row.end(), NAN);
      if (!h.empty()) {
        // The case's samples at the axis's times (a lost run's last sample, off the grid, is in its case
        // file and its extrema, not here).
        const auto first = h.begin() + static_cast<long>((c + 1) * dims[1]);
        for (std::size_t k = 0; k < std::min(dims[1], samples); ++k)
          if (std::abs(h[k] - time_axis[k]) <= 1e-9 * std::max(1.0, std::abs(time_axis[k]))) row[k] = first[static_cast<long>(k)];
      }
      hist[c].append(row.data());
    }
  }
  for (auto& h : hist) h.flush();  // (a destructor could not report a failed write)
  hist.clear();
  if (samples > 0)
    for (const auto& ch : summary_channels()) histories.describe(ch.name, io::long_name(ch.name), {"case", "time"});

  CaseGroup results{out, "/results", t.keys};
  results.begin(id_ll, factor_values);
  results.strings("status", status, "case status: ok, diverged, lost_control, infeasible or error");
  results.strings("reason", reason, "why the case failed; for an ok case a trim warning (a set point not reached), else empty");
  results.numbers("failure_time", failure_time, "s", "simulated time at which the run failed (NaN for a run that did not fail, or failed before it started)");
  results.numbers("wall_time", wall, "s", "wall-clock time of the run");
  // A case's random draws come from streams keyed by (seed, case id): with `case` this replays any case.
  out.write("/results/seed", std::vector<long long>(n, static_cast<long long>(s.seed)), {n}, "1");
  results.describe("seed", "study seed (a case's random draws are keyed by seed and case id)");
  for (std::size_t q = 0; q < nq; ++q) {
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = values[i * nq + q];
    const Quantity& qd = summary_quantities()[q];
    results.numbers(qd.name, col, qd.units, io::long_name(qd.name));
  }

  CaseGroup extrema_group{out, "/extrema", t.keys};
  extrema_group.begin(id_ll, factor_values);
  static const char* kParts[4] = {"min", "time_of_min", "max", "time_of_max"};
  for (std::size_t c = 0; c < nc; ++c) {
    const Quantity& ch = summary_channels()[c];
    for (std::size_t k = 0; k < 4; ++k) {
      std::vector<double> col(n);
      for (std::size_t i = 0; i < n; ++i) col[i] = extrema[(i * nc + c) * 4 + k];
      const std::string what = k == 0 ? "minimum of " : k == 1 ? "time of the minimum of " : k == 2 ? "maximum of "
                                                                                                     : "time of the maximum of ";
      extrema_group.numbers(ch.name + "_" + kParts[k], col, k % 2 == 0 ? ch.units : "s",
                            what + io::long_name(ch.name) + " over the run");
    }
  }
  if (!events.empty()) io::write_events(out, "/events", events, &event_case);
  out.close_checked();
}

}  // namespace towsim::study
