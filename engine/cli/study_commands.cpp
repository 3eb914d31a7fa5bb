// towsim study, merge and case.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/calibrate/calibration_def.hpp"
#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/config/source.hpp"
#include "towsim/io/decimal.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/failures.hpp"
#include "towsim/study/results.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/study/validate.hpp"
#include "towsim/trim/at_rest.hpp"

namespace towsim::cli {

namespace {

std::set<std::string> fail_on_statuses(const std::string& text) {
  try {
    return study::parse_fail_on(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::string list_ids(const std::vector<std::uint64_t>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 20; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + (ids.size() > 20 ? ", ..." : "");
}

}  // namespace

namespace {

struct ExpandedStudy {
  study::StudyDef def;
  study::CaseTable table;
};

// A study with the command line's --set, its cases expanded, and its keys and each factor's levels checked
// against the base before any case runs.
ExpandedStudy expanded_study(const std::string& file, const std::vector<std::string>& sets) {
  ExpandedStudy s{study::load_study(file), {}};
  study::add_command_line_set(s.def, sets);
  try {
    s.table = study::expand(s.def);
  } catch (const std::invalid_argument& e) {  // a design that cannot be built (e.g. unequal list levels)
    throw config::ConfigError({{file, 0, "factors", "", e.what()}});
  }
  study::validate_study(s.def, s.table);
  return s;
}

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The value of a key path ("vehicle.tanks.0.fill") in a resolved configuration, as YAML text ("" if absent).
std::string value_text(const YAML::Node& root, const std::string& key_path) {
  YAML::Node n = YAML::Clone(root);
  std::stringstream parts(key_path);
  for (std::string part; std::getline(parts, part, '.');) {
    if (n.IsSequence()) {
      const bool index = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!index || std::stoul(part) >= n.size()) return "";
      n = n[std::stoul(part)];
    } else if (n.IsMap() && n[part]) {
      n = n[part];
    } else {
      return "";
    }
  }
  return n.IsScalar() ? n.Scalar() : "";
}

// A study that moves a calibrated value away from where the calibration put it, said once per key: a factor
// whose levels (or central 95 % of its distribution) do not reach the calibrated value, or a study `set`
// that replaces it with another; a study written before a calibration otherwise silently undoes it. A
// `--set` on the command line is taken as meant.
void warn_calibrated_keys(const std::string& file, const study::StudyDef& def, const config::Source& base) {
  const auto where = [&](const std::string& key) {
    const auto line = def.key_lines.find(key);
    return line != def.key_lines.end() ? file + ":" + std::to_string(line->second) : file;
  };
  const auto say = [&](const std::string& key, const std::string& cal, const std::string& calibrated, const std::string& what) {
    std::cerr << where(key) << ": warning: " << what << " leaves its calibrated value " << calibrated << " (" << cal
              << ") out of reach: the calibration is undone in its cases (docs/calibration.md)\n";
  };
  for (const study::Factor& f : def.factors) {
    const std::string cal = base.calibrated_by(f.key), calibrated = value_text(base.root(), f.key);
    double c = 0.0;
    if (cal.empty() || !io::parse_decimal(calibrated, c)) continue;
    double lo = 0.0, hi = 0.0;
    std::string what;
    if (f.dist) {
      lo = f.dist->quantile(0.025);
      hi = f.dist->quantile(0.975);
      what = "factor " + f.key + ", the central 95 % of its distribution " + short_number(lo) + " to " + short_number(hi) + ",";
    } else if (!f.levels.empty()) {
      lo = *std::min_element(f.levels.begin(), f.levels.end());
      hi = *std::max_element(f.levels.begin(), f.levels.end());
      what = "factor " + f.key + ", levels " + short_number(lo) + " to " + short_number(hi) + ",";
    } else {
      continue;
    }
    if (c < lo || c > hi) say(f.key, cal, calibrated, what);
  }
  const std::size_t from_file = def.fixed.size() - def.command_line_set.size();
  for (std::size_t i = 0; i < from_file; ++i) {
    const std::string& kv = def.fixed[i];
    const std::string key = kv.substr(0, kv.find('=')), value = kv.substr(kv.find('=') + 1);
    const std::string cal = base.calibrated_by(key), calibrated = value_text(base.root(), key);
    double a = 0.0, b = 0.0;
    if (cal.empty() || !io::parse_decimal(calibrated, a) || !io::parse_decimal(value, b) || std::abs(a - b) <= 1e-9 * std::abs(a)) continue;
    say(key, cal, calibrated, "set " + key + "=" + value);
  }
}

// Every case's configuration built as the study would build it on `base`; the bad ones listed.
int check_cases(const std::string& file, const ExpandedStudy& s, const config::Source& base, bool allow_large) {
  const study::CaseTable& t = s.table;
  const study::StudyEstimate est = study::estimate_study(s.def, t, 1, 1);
  if (!allow_large) study::check_study_limits(est, {}, 0);
  warn_calibrated_keys(file, s.def, base);
  std::vector<std::string> errors, infeasible, sinking, late;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    try {
      const Model m = study::load_case(base, s.def, t, r);
      if (const std::string w = turn_after_end(m); !w.empty()) late.push_back("case " + std::to_string(t.case_id[r]) + ": " + w);
      if (m.top.type == CableEnd::Type::vehicle) {
        const std::string shortfall = at_rest_report(m).shortfall();
        if (!shortfall.empty()) sinking.push_back("case " + std::to_string(t.case_id[r]) + ": " + shortfall);
      }
    } catch (const config::ConfigError& e) {
      std::string what;
      for (const config::Problem& p : e.problems()) what += (what.empty() ? "" : "; ") + p.str();
      (e.infeasible() ? infeasible : errors).push_back("case " + std::to_string(t.case_id[r]) + ": " + what);
    } catch (const std::exception& e) {
      errors.push_back("case " + std::to_string(t.case_id[r]) + ": " + e.what());
    }
  }
  const auto print_some = [](const std::vector<std::string>& v) {
    for (std::size_t i = 0; i < v.size() && i < 10; ++i) std::cerr << "  " << v[i] << "\n";
    if (v.size() > 10) std::cerr << "  ... and " << v.size() - 10 << " more\n";
  };
  if (!infeasible.empty()) {
    std::cerr << file << ": " << infeasible.size() << " of " << t.rows.size()
              << " cases ask for a state that no cable shape can reach; the study records them as infeasible"
              << " (and more if their trim finds no steady state):\n";
    print_some(infeasible);
  }
  if (!sinking.empty()) {
    std::cerr << file << ": warning: in " << sinking.size() << " of " << t.rows.size()
              << " cases the vehicle at rest would sink even with its tow recovered (under way its planes and"
              << " speed may still hold it up; `towsim check` on a case's configuration, from `towsim case`, says"
              << " more):\n";
    print_some(sinking);
  }
  if (!late.empty()) {
    std::cerr << file << ": warning: in " << late.size() << " of " << t.rows.size()
              << " cases the turn begins at or after the run's end (their turn values will be NaN):\n";
    print_some(late);
  }
  if (!errors.empty()) {
    std::cerr << file << ": " << errors.size() << " of " << t.rows.size()
              << " cases have configuration errors; the study would record them as error:\n";
    print_some(errors);
    return kInput;
  }
  std::cout << file << ": ok (study " << s.def.name << ", design " << s.def.design << ": "
            << t.rows.size() - infeasible.size() << " of " << t.rows.size() << " cases valid, "
            << infeasible.size() << " infeasible; estimate " << est.str(0) << ")\n";
  return kOk;
}

}  // namespace

int check_study_command(const std::string& file, const std::vector<std::string>& sets, bool allow_large) {
  const ExpandedStudy s = expanded_study(file, sets);
  return check_cases(file, s, config::Source::from_file(s.def.base_path), allow_large);
}

int check_calibration_command(const std::string& file, const std::vector<std::string>& sets, bool allow_large) {
  const calibrate::CalibrationDef c = calibrate::load_calibration(file);
  // Its study's cases with the fixed settings and every parameter at its initial value, then each parameter
  // at its bounds.
  std::vector<std::string> at_initial = sets;
  for (const calibrate::FixedSetting& f : c.fixed) at_initial.push_back(f.key + "=" + f.value);
  for (const calibrate::Parameter& p : c.parameters) at_initial.push_back(p.key + "=" + json_number(p.initial));
  const ExpandedStudy s = expanded_study(c.study_path, at_initial);
  const config::Source base = config::Source::from_file(s.def.base_path);
  const int code = check_cases(c.study_path, s, base, allow_large);
  if (code != kOk) return code;
  for (const calibrate::Parameter& p : c.parameters)
    for (const double bound : {p.lower, p.upper}) {
      // The first case, whose overrides end with the parameters at their initial values; then this one's bound.
      std::vector<std::string> o = s.table.rows.empty() ? at_initial : study::case_overrides(s.def, s.table, 0);
      o.push_back(p.key + "=" + json_number(bound));
      try {
        config::load_model(base.with_overrides(o), false);
      } catch (const config::ConfigError& e) {
        if (e.infeasible()) continue;
        std::cerr << file << ": parameter " << p.key << " at its bound " << json_number(bound)
                  << " gives an invalid configuration:\n" << e.what() << "\n";
        return kInput;
      }
    }
  std::cout << file << ": ok (calibration " << c.name << ": " << c.parameters.size() << " parameters, valid at "
            << "their initial values and bounds; " << c.fixed.size() << " fixed; " << c.targets.size() << " targets; "
            << c.bands.size() << " acceptance bands; study " << c.study_path << ")\n";
  return kOk;
}

namespace {
// What a study stopped by Ctrl-C or a kill -TERM says before it ends as the signal ends it (exit 130 or
// 143): where its finished cases are and how to go on. Written by an async-signal-safe write(2).
char interrupted_note[2048];
std::size_t interrupted_note_size = 0;

extern "C" void on_interrupt(int sig) {
  [[maybe_unused]] const ssize_t n = ::write(2, interrupted_note, interrupted_note_size);
  towsim::io::OutputLock::release_for_signal();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void say_on_interrupt(const std::string& name, const std::string& output) {
  const std::string note = "\n" + name + ": interrupted; the finished cases are kept in " + output +
                           ".d: the same command with --resume goes on from them\n";
  interrupted_note_size = std::min(note.size(), sizeof interrupted_note);
  std::copy_n(note.data(), interrupted_note_size, interrupted_note);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
}  // namespace

int study_command(const StudyArgs& a) {
  require_kind(a.file, DefinitionKind::study);
  const auto [k, n] = parse_shard(a.shard);
  const std::set<std::string> fail_on = fail_on_statuses(a.fail_on);
  if (a.out_given) check_output(a.out, "-o");
  // Before any case runs (or the table is listed).
  const ExpandedStudy s = expanded_study(a.file, a.sets);
  const study::StudyDef& def = s.def;
  const study::CaseTable& t = s.table;
  if (a.list) {
    std::cout << "case";
    for (const auto& key : t.keys) std::cout << "," << key;
    const bool roles = def.design == "saltelli";
    std::cout << (roles ? ",role" : "") << "\n";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::cout << t.case_id[r];
      for (double v : t.rows[r]) std::cout << "," << json_number(v);
      if (roles) std::cout << "," << t.role[r];
      std::cout << "\n";
    }
    return kOk;
  }
  study::ExecOptions o;
  o.output = a.out_given ? a.out : "results/" + def.name + ".h5";
  check_not_input(o.output, "-o", {a.file, def.base_path});
  refuse_to_replace_other(o.output, true);
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.fail_fast = a.fail_fast;
  o.progress = !a.quiet;
  o.allow_large = a.allow_large;
  o.shard = k;
  o.shards = n;
  o.command = "towsim study " + a.file + (a.jobs ? " -j " + std::to_string(a.jobs) : "") +
              (a.out_given ? " -o " + a.out : "") + (a.shard != "1/1" ? " --shard " + a.shard : "") +
              (a.resume ? " --resume" : "");
  for (const std::string& kv : a.sets) o.command += " --set " + kv;
  // The study's size before it starts: refused beyond the limits, and announced when it is long.
  const study::StudyEstimate est = study::estimate_study(def, t, k, n);
  if (!a.allow_large) study::check_study_limits(est, {}, a.jobs);
  if (est.wall_seconds(a.jobs) > 60.0) std::cerr << def.name << ": estimate " << est.str(a.jobs) << "\n";
  warn_calibrated_keys(a.file, def, config::Source::from_file(def.base_path));
  make_parent(o.output);
  say_on_interrupt(def.name, o.output);
  const study::ExecReport r = study::run_study(def, o);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!r.stale.empty())
    std::cerr << "resume: " << r.stale.size() << " finished case" << (r.stale.size() == 1 ? " was" : "s were")
              << " made by a different configuration (the study, its base or the program changed) and ran again: "
              << list_ids(r.stale) << "\n";
  if (!r.lost.empty())
    std::cerr << "resume: " << r.lost.size() << " finished case" << (r.lost.size() == 1 ? " has" : "s have")
              << " no case file any more (written by an earlier run, since deleted) and ran again: " << list_ids(r.lost)
              << "\n";
  if (!r.invalid.empty())
    std::cerr << "resume: " << r.invalid.size() << " case file" << (r.invalid.size() == 1 ? " was" : "s were")
              << " unreadable or incomplete and ran again: " << list_ids(r.invalid) << " (" << r.invalid_reasons[0]
              << ")\n";
  std::cout << def.name << ": " << r.cases << " cases (" << r.skipped << " already done, " << r.ran << " run, "
            << r.failures.size() << " failed) in " << r.wall_seconds << " s wall; " << r.case_seconds
            << " s of computing summed over the cases run\n";
  if (r.complete) std::cout << "wrote " << o.output << "\n";
  else if (a.fail_fast && r.failed > 0)
    std::cout << "stopped at the first failed case (--fail-fast); --resume runs the rest\n";
  // Exit 5 says that --fail-fast stopped the study. When every case had run (or started) before the first
  // failure ended, nothing was stopped and the study file is whole: its exit is --fail-on's, as without it.
  if (r.complete && a.fail_fast && r.failed > 0)
    std::cout << "--fail-fast stopped nothing: every case had run or started when the first failed\n";
  if (r.failed > 0 && a.fail_fast && !r.complete) {
    std::cerr << study::failure_summary(r.failures, r.cases);
    return kFailFast;
  }
  const bool fail = std::any_of(r.failures.begin(), r.failures.end(),
                                [&](const study::CaseFailure& f) { return fail_on.count(f.status) > 0; });
  if (r.failures.empty()) return kOk;
  std::string list;
  for (const auto& s : fail_on) list += (list.empty() ? "" : ",") + s;
  if (fail) {
    std::cerr << study::failure_summary(r.failures, r.cases) << "exit " << kCasesFailed << ": cases ended with status "
              << list << " (--fail-on; 'towsim case " << o.output << " ID' prints a case's configuration)\n";
    return kCasesFailed;
  }
  std::cout << study::failure_summary(r.failures, r.cases);
  return kOk;
}

int merge_command(const std::string& out, const std::vector<std::string>& shards) {
  check_output(out, "merge OUTPUT");
  study::merge_shards(shards, out);
  std::cout << "merged " << shards.size() << " shards into " << out << "\n";
  return kOk;
}

int case_command(const std::string& study_h5, long long id) {
  study::require_study_file(study_h5, "case");
  const io::H5File f = io::H5File::open_read(study_h5);
  const std::vector<long long> ids = f.read_ints("/case");
  if (std::find(ids.begin(), ids.end(), id) == ids.end())
    throw UsageError("case " + std::to_string(id) + " is not in " + study_h5 + " (cases " + std::to_string(ids.front()) +
                     " to " + std::to_string(ids.back()) + ")");
  // The configuration is rebuilt from the study's text as the file records it (an edit of the study file
  // since, a comment say, changes nothing) and its base as it is now, which must be unchanged.
  const std::string study_file = f.attr_string("/", "study_file");
  study::StudyDef s = study::load_study_string(f.read_strings("/study_text").at(0), study_file);
  study::add_command_line_set(s, study::command_line_set_of(f));
  const config::Source base = config::Source::from_file(s.base_path);
  if (f.has_attr("/", "base_digest") && f.attr_string("/", "base_digest") != study::base_digest(base))
    throw std::runtime_error(s.base_path + " (or a file it includes) changed since " + study_h5 +
                             " was made: case " + std::to_string(id) + "'s configuration cannot be rebuilt");
  const study::CaseTable t = study::expand(s);
  const auto row = static_cast<std::size_t>(id);
  const std::vector<std::string> status = f.read_strings("/results/status");
  const auto at = static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  const int trials_case = trials_case_of(study_h5, id);
  std::cout << "# case " << id << (trials_case > 0 ? " (trials case " + std::to_string(trials_case) + ")" : std::string())
            << " of study " << s.name << " (" << study_h5 << "), status " << status[at] << "\n#";
  for (std::size_t c = 0; c < t.keys.size(); ++c) std::cout << " " << t.keys[c] << "=" << json_number(t.rows[row][c]);
  std::cout << "\n# re-run it: towsim case " << study_h5 << " " << id << " > case.yaml && towsim run case.yaml\n"
            << base.with_overrides(study::case_overrides(s, t, row)).resolved_text() << "\n";
  return kOk;
}

}  // namespace towsim::cli
