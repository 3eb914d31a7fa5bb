// A study checked before any case runs, so that a mistake fails at once instead of in every case: the base
// configuration with the study's `set` (and `towsim study --set`), and each factor and tie key at its first
// and last level (its lowest and highest value in the case table) applied alone to that base. A problem
// those keys cause (an unknown or misspelt key, a wrong type, a value out of range) is an error naming the
// study file's line of the key. Problems found only by the checks between keys (a depth deeper than the
// scope) depend on the other factors: such cases run and are recorded with status `error`.
#pragma once
#include "towsim/study/study_def.hpp"

namespace towsim::study {

/// Throws config::ConfigError with every problem found.
void validate_study(const StudyDef& s, const CaseTable& t);

}  // namespace towsim::study
