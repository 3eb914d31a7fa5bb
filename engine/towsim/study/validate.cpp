#include "towsim/study/validate.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/config/source.hpp"
#include "towsim/model/number_text.hpp"

namespace towsim::study {

namespace {

// The problems of a configuration that are not cross-checks between keys (none: empty).
std::vector<config::Problem> own_problems(const config::Source& base, const std::vector<std::string>& overrides) {
  try {
    (void)config::load_model(base.with_overrides(overrides), false);
  } catch (const config::CrossCheckError&) {
  } catch (const config::ConfigError& e) {
    return e.problems();
  } catch (const std::exception& e) {
    return {{"--set", 0, overrides.empty() ? "" : overrides.back(), "", e.what()}};
  }
  return {};
}

// A problem of the study's overrides located in the study file (in_study_file), with `what`, the factor
// level that caused it, before its message.
config::Problem located(const StudyDef& s, config::Problem p, const std::string& what) {
  if (!what.empty()) p.message = what + ": " + p.message;
  return in_study_file(s, std::move(p));
}

}  // namespace

void validate_study(const StudyDef& s, const CaseTable& t) {
  const config::Source base = config::Source::from_file(s.base_path);
  std::vector<config::Problem> out;
  // The cases' histories share one time axis in the study file, at the study's own output rate: a rate per
  // case (a factor) or given in `set` / --set (which the study's rate would override) is refused.
  std::vector<std::pair<std::string, std::string>> given;  // (key, value)
  for (const std::string& kv : s.fixed) given.emplace_back(kv.substr(0, kv.find('=')), kv.substr(kv.find('=') + 1));
  for (const std::string& k : t.keys) given.emplace_back(k, "(a factor)");
  for (const auto& [key, value] : given)
    if (key == "output.rate_hz" || key == "output")
      out.push_back(in_study_file(s, {"--set", 0, key, value,
                                      "a study's histories share one time axis: give the rate in the study's "
                                      "own `output: {rate_hz: ...}`, the same for every case"}));
  if (!out.empty()) throw config::ConfigError(out);
  // The base with the fixed overrides (as case_overrides gives them): every case starts from it.
  std::vector<std::string> fixed = s.fixed;
  fixed.push_back("output.rate_hz=" + exact_number_text(s.output_rate));
  // The first case (every factor at its first level: a factor may complete a section that `set` begins),
  // then each factor (and tie) at its lowest and highest value, the others at the first case's: every problem
  // once, the base's (a typo in `set`) not hiding a factor level's.
  std::vector<std::string> first = fixed;
  for (std::size_t c = 0; c < t.keys.size() && !t.rows.empty(); ++c)
    first.push_back(t.keys[c] + "=" + exact_number_text(t.rows[0][c]));
  std::set<std::string> seen;
  for (const config::Problem& p : own_problems(base, first)) {
    std::string what;  // a problem of a factor's own key is that factor's, at its first level
    for (std::size_t c = 0; c < t.keys.size() && !t.rows.empty(); ++c)
      if (p.key == t.keys[c]) what = "factor '" + t.keys[c] + "' at " + exact_number_text(t.rows[0][c]);
    if (seen.insert(p.key + "\n" + p.message).second) out.push_back(located(s, p, what));
  }
  for (std::size_t c = 0; c < t.keys.size(); ++c) {
    if (t.rows.empty()) break;
    double lo = t.rows[0][c], hi = lo;
    for (const auto& row : t.rows) {
      lo = std::min(lo, row[c]);
      hi = std::max(hi, row[c]);
    }
    for (double level : {lo, hi}) {
      std::vector<std::string> o = first;
      o.push_back(t.keys[c] + "=" + exact_number_text(level));
      for (const config::Problem& p : own_problems(base, o))  // (a misspelt key once, not once per level)
        if (seen.insert(p.key + "\n" + p.message).second)
          out.push_back(located(s, p, "factor '" + t.keys[c] + "' at " + exact_number_text(level)));
      if (lo == hi) break;
    }
  }
  if (!out.empty()) throw config::ConfigError(out);
}

config::Problem in_study_file(const StudyDef& s, config::Problem p) {
  if (p.file != "--set") return p;
  std::set<std::string> command_line;
  for (const std::string& o : s.command_line_set) command_line.insert(o.substr(0, o.find('=')));
  for (std::string k = p.key; !k.empty(); k = k.rfind('.') == std::string::npos ? "" : k.substr(0, k.rfind('.'))) {
    if (command_line.count(k)) return p;
    if (const auto line = s.key_lines.find(k); line != s.key_lines.end()) {
      p.file = s.file;
      p.line = line->second;
      return p;
    }
  }
  return p;
}

Model load_case(const config::Source& base, const StudyDef& s, const CaseTable& t, std::size_t r) {
  const auto locate = [&](const config::ConfigError& e) {
    std::vector<config::Problem> out;
    for (const config::Problem& p : e.problems()) out.push_back(in_study_file(s, p));
    return out;
  };
  try {
    return config::load_model(base.with_overrides(case_overrides(s, t, r)), false);
  } catch (const config::CrossCheckError& e) {
    throw config::CrossCheckError(locate(e));
  } catch (const config::ConfigError& e) {
    throw config::ConfigError(locate(e));
  }
}

}  // namespace towsim::study
