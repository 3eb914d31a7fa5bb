// A study checked before any case runs, so that a mistake fails at once instead of in every case: the base
// configuration with the study's `set` (and `towsim study --set`), and each factor and tie key at its first
// and last level (its lowest and highest value in the case table) applied alone to that base. A problem
// those keys cause (an unknown or misspelt key, a wrong type, a value out of range) is an error naming the
// study file's line of the key. Problems found only by the checks between keys (a depth deeper than the
// scope) depend on the other factors: such cases run and are recorded with status `error`.
//
// A case's configuration problems are located the same way: a problem of an override names the study file's
// line of its key (a factor, tie or `set` key), unless `towsim study --set` gave that key.
#pragma once
#include "towsim/config/error.hpp"
#include "towsim/config/source.hpp"
#include "towsim/model/model.hpp"
#include "towsim/study/study_def.hpp"

namespace towsim::study {

/// Throws config::ConfigError with every problem found.
void validate_study(const StudyDef& s, const CaseTable& t);

/// A problem located in the study: one that names "--set" and whose key (or the longest prefix of it that
/// the study sets) is a factor, tie or `set` key of the study file gets that file and line; a key that
/// `towsim study --set` gave keeps "--set", since the command line's value is the one applied.
config::Problem in_study_file(const StudyDef& s, config::Problem p);

/// The model of case row `r` built on `base` (the study's base configuration), as every case is built; a
/// configuration problem is rethrown (as the same kind of error) with its problems located by in_study_file.
Model load_case(const config::Source& base, const StudyDef& s, const CaseTable& t, std::size_t r);

}  // namespace towsim::study
