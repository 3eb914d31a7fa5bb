#include "towsim/study/study_def.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "towsim/config/reader.hpp"
#include "towsim/model/number_text.hpp"

namespace towsim::study {

using config::Limits;
using config::Section;

namespace {

// Levels of a factor: an explicit list, or a range by step or by count.
std::vector<double> read_levels(Section& f) {
  if (f.has("values")) return f.numbers("values", Limits::any(), 1);
  Section r = f.sub("range");
  const double from = r.number("from", Limits::any()), to = r.number("to", Limits::any());
  std::vector<double> v;
  if (r.has("step") == r.has("count")) {
    r.problem("step", "give exactly one of step and count");
  } else if (r.has("step")) {
    const double step = r.number("step", Limits::positive());
    // (the count is a double until it is known to fit: 1/1e-300 fits no long, nor does a negative one)
    const double levels = std::floor((to - from) / step + 1e-9) + 1.0;
    if (to < from)
      r.problem("to", "must be >= from");
    else if (!(levels <= 1e6))
      r.problem("step", "gives more than a million levels");
    else
      for (long i = 0, n = static_cast<long>(levels); i < n; ++i) v.push_back(from + static_cast<double>(i) * step);
  } else {
    const long n = r.integer("count", 2, 1000000);
    for (long i = 0; i < n; ++i) v.push_back(n == 1 ? from : from + (to - from) * static_cast<double>(i) / (n - 1));
  }
  r.finish();
  if (v.empty()) v.push_back(from);
  return v;
}

Distribution read_distribution(Section d) {
  const std::size_t problems_before = d.problem_count();
  const std::string type = d.choice("type", {"uniform", "normal", "truncated_normal", "lognormal", "discrete"});
  Distribution out = Distribution::uniform(0.0, 1.0);
  if (type == "uniform") {
    out = Distribution::uniform(d.number("low", Limits::any()), d.number("high", Limits::any()));
  } else if (type == "normal") {
    out = Distribution::normal(d.number("mean", Limits::any()), d.number("sd", Limits::positive()));
  } else if (type == "truncated_normal") {
    out = Distribution::truncated_normal(d.number("mean", Limits::any()), d.number("sd", Limits::positive()),
                                         d.number("low", Limits::any()), d.number("high", Limits::any()));
  } else if (type == "lognormal") {
    out = Distribution::lognormal(d.number("median", Limits::positive()), d.number("sigma_log", Limits::positive()));
  } else {
    std::vector<double> w;
    const std::vector<double> v = d.numbers("values", Limits::any(), 1);
    if (d.has("weights")) w = d.numbers("weights", Limits::non_negative(), 1);
    out = Distribution::discrete(v, w);
  }
  // The parameters' consistency only when each read cleanly (a missing or unreadable one stands in as 0,
  // which would add a follow-on "lo must be < hi").
  if (d.problem_count() == problems_before) try {
      out.validate();
    } catch (const std::exception& e) {
      d.problem("type", e.what());
    }
  d.finish();
  return out;
}

StudyDef parse(const config::Source& src, const std::string& text) {
  config::Reader reader(src);
  Section root = reader.root();
  StudyDef s;
  s.file = src.name();
  s.text = text;
  s.name = root.has("name") ? root.text("name") : std::filesystem::path(src.name()).stem().string();
  // The name makes the default output results/<name>.h5: it must stay a plain file name there.
  if (s.name.empty() || s.name[0] == '.' || s.name.size() > 200 ||
      s.name.find_first_of("/\\") != std::string::npos ||
      std::any_of(s.name.begin(), s.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    root.problem("name", "must be a plain file name (no '/', '\\' or leading '.', at most 200 characters): it names "
                         "the output results/<name>.h5");
  const std::string base = root.text("base");
  s.base_path = (std::filesystem::path(src.name()).parent_path() / base).lexically_normal().string();
  if (!base.empty() && !std::filesystem::exists(s.base_path)) root.problem("base", "file not found: " + s.base_path);
  else if (!base.empty() && !std::filesystem::is_regular_file(s.base_path))
    root.problem("base", "'" + s.base_path + "': not a regular file");
  if (auto fixed = root.optional_sub("set")) {
    const YAML::Node set = src.root()["set"];
    // (optional_sub reports a `set` that is not a mapping; iterating a list as a map would throw)
    if (set.IsMap())
      for (const auto& kv : set) {
        const std::string key = kv.first.as<std::string>();
        s.fixed.push_back(key + "=" + fixed->text(key));
        s.key_lines[key] = kv.first.Mark().line + 1;
      }
    fixed->finish();
  }
  s.design = root.choice("design", {"list", "grid", "one_at_a_time", "monte_carlo", "latin_hypercube", "sobol", "saltelli"});
  const bool sampled = s.design == "monte_carlo" || s.design == "latin_hypercube" || s.design == "sobol" ||
                       s.design == "saltelli";
  s.samples = sampled ? static_cast<std::size_t>(root.integer("samples", 1, 10000000)) : 0;
  if (!sampled && root.has("samples")) {
    root.read_past("samples");  // so that finish() does not call it unknown too
    root.problem("samples", "only sampled designs take samples");
  }
  s.seed = static_cast<std::uint64_t>(root.integer("seed", 0, 0, 9007199254740991L));
  std::set<std::string> varied;  // each key once, as a factor or a tie (two would fight over the same key)
  for (Section f : root.list("factors")) {
    const std::string key = f.text("key");
    if (!key.empty() && !varied.insert(key).second)  // at the second one's own line
      f.problem("key", "appears twice (factors and ties each vary a key of their own)");
    // (from the factor's own mapping: the list skips elements that are not mappings, so an index into the
    // file's list could point at a plain value, and yaml-cpp throws on a key lookup in one)
    if (f.line_of("key") > 0) s.key_lines[key] = f.line_of("key");
    // A factor key is a configuration key path (it becomes --set key=value).
    const bool good_key = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos &&
                    key.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                        std::string::npos;
    if (!good_key && f.has("key"))
      f.problem("key", "must be a configuration key path: dot-separated names of letters, digits, '_' and '-'");
    if (f.has("tie")) {
      Section t = f.sub("tie");
      s.ties.push_back({key, t.text("to"), t.number("scale", 1.0, Limits::any()), t.number("offset", 0.0, Limits::any())});
      t.finish();
    } else if (sampled) {
      Factor fac{key, {}, read_distribution(f.sub("distribution"))};
      s.factors.push_back(fac);
    } else {
      Factor fac{key, read_levels(f), std::nullopt};
      if (s.design == "one_at_a_time") s.base_point.push_back(f.number("base", Limits::any()));
      s.factors.push_back(fac);
    }
    f.finish();
  }
  // And not in `set` as well.
  for (const std::string& f : s.fixed)
    if (const std::string key = f.substr(0, f.find('=')); varied.count(key))
      root.sub("set").problem(key, "is also a factor of the study: give it in factors or in set, not both");
  for (const Tie& t : s.ties) {
    bool found = false;
    for (const Factor& f : s.factors) found = found || f.key == t.to;
    if (!found) root.problem("factors", "tie of '" + t.key + "' refers to '" + t.to + "', which is not a design factor");
  }
  if (s.factors.empty()) root.problem("factors", "needs at least one factor that is not tied");
  // The case count, before anything is expanded: a design beyond kMaxStudyCases is refused.
  double cases = 0.0;
  if (s.design == "grid") {
    cases = 1.0;
    for (const Factor& f : s.factors) cases *= static_cast<double>(f.levels.size());
  } else if (s.design == "list") {
    cases = s.factors.empty() ? 0.0 : static_cast<double>(s.factors[0].levels.size());
  } else if (s.design == "one_at_a_time") {
    cases = 1.0;
    for (const Factor& f : s.factors) cases += static_cast<double>(f.levels.size());
  } else {
    cases = static_cast<double>(s.samples) * (s.design == "saltelli" ? static_cast<double>(s.factors.size()) + 2.0 : 1.0);
  }
  if (cases > static_cast<double>(kMaxStudyCases)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the design has %.4g cases; a study holds at most %zu", cases, kMaxStudyCases);
    root.problem(sampled ? "samples" : "factors", buf);
  }
  if (auto out = root.optional_sub("output")) {
    s.output_rate = out->number("rate_hz", 2.0, Limits::positive());
    s.histories = out->boolean("histories", true);
    out->finish();
  }
  root.finish();
  reader.throw_if_any();
  return s;
}

}  // namespace

StudyDef load_study(const std::string& path) {
  return load_study_string(config::read_config_file(path, "(command line)", "(study file)"), path);
}

StudyDef load_study_string(const std::string& text, const std::string& name) {
  // The study file is read without include resolution of its own content, but through the same strict reader.
  return parse(config::Source::from_string(text, name), text);
}

CaseTable expand(const StudyDef& s) {
  CaseTable t;
  if (s.design == "list") t = list_design(s.factors);
  else if (s.design == "grid") t = full_grid(s.factors);
  else if (s.design == "one_at_a_time") t = one_at_a_time(s.factors, s.base_point);
  else if (s.design == "monte_carlo") t = monte_carlo(s.factors, s.samples, s.seed);
  else if (s.design == "latin_hypercube") t = latin_hypercube(s.factors, s.samples, s.seed);
  else if (s.design == "sobol") t = sobol_design(s.factors, s.samples, s.seed);
  else t = saltelli_design(s.factors, s.samples, s.seed);
  for (const Tie& tie : s.ties) {
    std::size_t col = 0;
    while (t.keys[col] != tie.to) ++col;
    for (auto& row : t.rows) row.push_back(tie.scale * row[col] + tie.offset);
    t.keys.push_back(tie.key);
  }
  return t;
}

void add_command_line_set(StudyDef& s, const std::vector<std::string>& overrides) {
  std::vector<config::Problem> problems;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    const std::string key = o.substr(0, eq);
    if (eq == std::string::npos || eq == 0) {
      problems.push_back({"--set", 0, o, "", "expected key.path=value"});
      continue;
    }
    for (const Factor& f : s.factors)
      if (f.key == key) problems.push_back({"--set", 0, key, o.substr(eq + 1), "is a factor of the study: change its levels in " + s.file});
    for (const Tie& t : s.ties)
      if (t.key == key) problems.push_back({"--set", 0, key, o.substr(eq + 1), "is a tied factor of the study (" + s.file + ")"});
  }
  if (!problems.empty()) throw config::ConfigError(problems);
  s.fixed.insert(s.fixed.end(), overrides.begin(), overrides.end());
  s.command_line_set.insert(s.command_line_set.end(), overrides.begin(), overrides.end());
}

std::vector<std::string> case_overrides(const StudyDef& s, const CaseTable& t, std::size_t r) {
  std::vector<std::string> o = s.fixed;
  o.push_back("output.rate_hz=" + exact_number_text(s.output_rate));
  for (std::size_t c = 0; c < t.keys.size(); ++c) o.push_back(t.keys[c] + "=" + exact_number_text(t.rows[r][c]));
  return o;
}

std::string key_units(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> suffix = {
      {"_m_s", "m/s"}, {"_kn", "knot"},   {"_deg_s", "deg/s"}, {"_deg", "deg"}, {"_kg_m3", "kg/m^3"},
      {"_per_rad", "1/rad"},
      {"_kg_m2", "kg m^2"}, {"_kg_m", "kg/m"}, {"_N_m", "N/m"}, {"_kg", "kg"}, {"_m2", "m^2"}, {"_m3", "m^3"},
      {"_hz", "Hz"}, {"_N", "N"}, {"_s", "s"}, {"_m", "m"}, {".rpm_setpoint", "rpm"}};
  for (const auto& [suf, u] : suffix)
    if (key.size() > suf.size() && key.compare(key.size() - suf.size(), suf.size(), suf) == 0) return u;
  return "1";
}

}  // namespace towsim::study
