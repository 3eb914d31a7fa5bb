#include "towsim/study/failures.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

#include "towsim/io/h5_file.hpp"

namespace towsim::study {

const std::vector<std::string>& failure_statuses() {
  static const std::vector<std::string> s = {"error", "infeasible", "diverged", "lost_control"};
  return s;
}

std::set<std::string> parse_fail_on(const std::string& text) {
  const std::invalid_argument bad("--fail-on wants 'none' or a comma-separated list of error, infeasible, diverged, "
                                  "lost_control; got '" + text + "'");
  std::set<std::string> out;
  if (text == "none") return out;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s, ',');) {
    if (std::find(failure_statuses().begin(), failure_statuses().end(), s) == failure_statuses().end()) throw bad;
    out.insert(s);
  }
  if (out.empty()) throw bad;
  return out;
}

std::string failure_summary(const std::vector<CaseFailure>& failures, std::size_t cases) {
  std::map<std::string, std::vector<const CaseFailure*>> by;
  for (const auto& f : failures) by[f.status].push_back(&f);
  std::string s = std::to_string(failures.size()) + " of " + std::to_string(cases) + " cases failed:";
  for (const auto& status : failure_statuses())
    if (by.count(status)) s += " " + std::to_string(by[status].size()) + " " + status + ",";
  s.back() = '\n';
  for (const auto& status : failure_statuses()) {
    if (!by.count(status)) continue;
    const auto& list = by[status];
    for (std::size_t i = 0; i < list.size() && i < 3; ++i)
      s += "  " + status + ": case " + std::to_string(list[i]->id) + ": " + list[i]->reason + "\n";
    if (list.size() > 3) s += "  " + status + ": ... and " + std::to_string(list.size() - 3) + " more\n";
  }
  return s;
}

std::vector<CaseFailure> failures_in(const std::string& study_h5) {
  const io::H5File f = io::H5File::open_read(study_h5);
  const auto ids = f.read_ints("/case");
  const auto status = f.read_strings("/results/status"), reason = f.read_strings("/results/reason");
  std::vector<CaseFailure> out;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (status[i] != "ok") out.push_back({static_cast<std::uint64_t>(ids[i]), status[i], reason[i]});
  return out;
}

}  // namespace towsim::study
