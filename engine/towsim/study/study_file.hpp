// The study file: the finished case files of a study assembled into one HDF5 file laid out for xarray and
// netCDF-4 (io/cf.hpp). Every group opens as a dataset with its own `case` coordinate (case ids) and the
// factor values as auxiliary coordinates (CF `coordinates`), so a case is selected by its factor values:
//   /            provenance (Conventions, title, source, history, version, git_commit), study, study_file,
//                design, seed, design_factors, fingerprint; `case`, `role` [case], `factor_keys`
//                [factor_keys], `study_text` and `base_config_text` (scalar strings)
//   /factors     <key> [case] per factor (units from the key's suffix)
//   /results     status, reason (strings), failure_time, wall_time, seed and the summary quantities [case]
//   /extrema     <channel>_min, _time_of_min, _max, _time_of_max [case]
//   /histories   `time` [s] and <channel> [case, time] (NaN after a failed run's end)
#pragma once
#include <string>
#include <vector>

#include "towsim/study/study_def.hpp"

namespace towsim::study {

/// Writes the study file `path` from the case files `case_paths` (one per id of `ids`, in table order).
/// Throws CaseReadError (and removes the file) when a case file does not read.
void write_study_file(const StudyDef& s, const CaseTable& t, const std::vector<std::uint64_t>& ids,
                      const std::vector<std::string>& case_paths, const std::string& path);

}  // namespace towsim::study
