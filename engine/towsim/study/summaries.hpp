// Summaries of a study file: the paper's Table 1 style table and Monte Carlo statistics (table.hpp),
// envelope maps over two factors (envelope.hpp), and Sobol indices of a Saltelli study (here), all read
// from the study file (results.hpp) and shown in one unit system (units.hpp).
#pragma once
#include <ostream>
#include <string>

#include "towsim/study/envelope.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/sensitivity.hpp"
#include "towsim/study/table.hpp"
#include "towsim/study/units.hpp"

namespace towsim::study {

SobolIndices study_sobol(const StudyResults& r, const std::string& z, std::size_t bootstrap);

/// The indices with their intervals; an index whose interval is wider than `max_width` is flagged, with
/// the number of base samples that would bring it under (the width shrinks as 1 / sqrt(N)).
void print_sobol(const SobolIndices& idx, const std::string& z, double max_width, std::ostream& os);

}  // namespace towsim::study
