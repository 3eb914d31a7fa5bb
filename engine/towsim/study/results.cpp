#include "towsim/study/results.hpp"

#include <stdexcept>

#include "towsim/io/h5_file.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/study/study_def.hpp"

namespace towsim::study {

const std::vector<double>& StudyResults::quantity(const std::string& z) const {
  const auto it = q.find(z);
  if (it != q.end()) return it->second;
  std::string all;
  for (const auto& [k, v] : q) all += " " + k;
  throw QueryError("no quantity '" + z + "' in " + path + " (quantities:" + all + ")");
}

std::size_t StudyResults::column(const std::string& key) const {
  for (std::size_t c = 0; c < keys.size(); ++c)
    if (keys[c] == key) return c;
  std::string all;
  for (const auto& k : keys) all += " " + k;
  throw QueryError("no factor '" + key + "' in study " + name + " (factors:" + all + ")");
}

void require_study_file(const std::string& path, const std::string& command) {
  const io::H5File f = io::H5File::open_read(path);
  if (f.has_attr("/", "study") && f.exists("/results/status")) return;
  if (f.exists("/history") || f.has_attr("/", "model"))
    throw std::runtime_error(path + " is a run file (towsim run), not a study file: 'towsim " + command +
                             "' reads the output of 'towsim study'; for a run use 'towsim summary " + path +
                                 "' (its values) or 'towsim plot " + path + "'");
  throw std::runtime_error(path + " is not a towsim study file (no study attribute and no /results)");
}

StudyResults read_study_results(const std::string& path, const std::string& command) {
  require_study_file(path, command);
  const io::H5File f = io::H5File::open_read(path);
  StudyResults r;
  r.path = path;
  r.name = f.attr_string("/", "study");
  r.design = f.attr_string("/", "design");
  r.design_factors = static_cast<std::size_t>(f.attr_int("/", "design_factors"));
  r.keys = f.read_strings("/factor_keys");
  // Every per-case dataset holds one entry per case, no more than a study may have: a file whose sizes
  // disagree (damaged) is refused before anything is read at its word (a length of 2e14 spun the reader).
  const std::vector<std::size_t> cases = f.shape("/case");
  if (cases.size() != 1 || cases[0] > kMaxStudyCases)
    throw std::runtime_error(path + " is damaged: /case holds " + (cases.empty() ? std::string("no") : std::to_string(cases[0])) +
                             " entries; a study has at most " + std::to_string(kMaxStudyCases));
  const auto check_length = [&](const std::string& name) {
    const std::vector<std::size_t> d = f.shape(name);
    if (d.size() != 1 || d[0] != cases[0])
      throw std::runtime_error(path + " is damaged: " + name + " holds " + (d.empty() ? std::string("no") : std::to_string(d[0])) +
                               " entries for " + std::to_string(cases[0]) + " cases");
  };
  check_length("/results/status");
  check_length("/results/reason");
  check_length("/role");
  for (const auto& k : r.keys) check_length("/factors/" + k);
  for (const auto& qd : summary_quantities())
    if (f.exists("/results/" + qd.name)) check_length("/results/" + qd.name);
  r.case_id = f.read_ints("/case");
  for (const auto& k : r.keys) {
    r.factors.push_back(f.read_doubles("/factors/" + k));
    r.key_units.push_back(f.attr_string("/factors/" + k, "units"));
  }
  r.status = f.read_strings("/results/status");
  r.reason = f.read_strings("/results/reason");
  r.role = f.read_strings("/role");
  for (const auto& qd : summary_quantities())
    if (f.exists("/results/" + qd.name)) {
      r.q[qd.name] = f.read_doubles("/results/" + qd.name);
      r.units[qd.name] = f.attr_string("/results/" + qd.name, "units");
    }
  return r;
}

}  // namespace towsim::study
