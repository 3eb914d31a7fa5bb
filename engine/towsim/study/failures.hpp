// The failed cases of a study as a user is told about them at the end of a run: how many failed, by status,
// with the first few ids and reasons of each status; and which statuses make the run's exit code non-zero
// (`--fail-on`, default `error`: diverged, lost_control and infeasible cases are outcomes of the physics).
#pragma once
#include <set>
#include <string>
#include <vector>

#include "towsim/study/executor.hpp"

namespace towsim::study {

/// The failure statuses, most severe first: error, infeasible, diverged, lost_control.
const std::vector<std::string>& failure_statuses();

/// "none" or a comma-separated list of failure statuses; std::invalid_argument otherwise.
std::set<std::string> parse_fail_on(const std::string& text);

/// "N of M cases failed: a error, b diverged" and up to three lines per status "status: case id: reason".
std::string failure_summary(const std::vector<CaseFailure>& failures, std::size_t cases);

/// The failures recorded in a study file.
std::vector<CaseFailure> failures_in(const std::string& study_h5);

}  // namespace towsim::study
