// A study definition (YAML in studies/): a base run configuration, fixed overrides, factors over any
// configuration key, a design and a seed; expanded into a stable case table. Format (docs/studies.md):
//
//   name: envelope
//   base: ../configs/default.yaml          # relative to the study file
//   set: {simulation.duration_s: 200}      # fixed overrides for every case
//   design: grid                           # list | grid | one_at_a_time | monte_carlo | latin_hypercube
//                                          # | sobol | saltelli
//   samples: 256                           # sampled designs (saltelli: base samples N, N (d + 2) runs)
//   seed: 1
//   factors:
//     - {key: towfish.control.depth_setpoint_m, values: [40, 60, 80]}
//     - {key: tow_point.speed_kn, range: {from: 6, to: 10, step: 2}}      # or count: n
//     - {key: cable.loading.normal_drag_coeff, distribution: {type: normal, mean: 0.2, sd: 0.02}}
//     - {key: cable.length_m, tie: {to: towfish.control.depth_setpoint_m, scale: 2.5, offset: 0}}
//   output: {rate_hz: 2, histories: true}
// Tied factors are not design dimensions: value = scale * (the other factor's value) + offset.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "towsim/study/design.hpp"

namespace towsim::study {

struct Tie {
  std::string key, to;
  double scale = 1.0, offset = 0.0;
};

struct StudyDef {
  std::string name, file, text;    ///< text: the study file as given
  std::string base_path;           ///< resolved path of the base configuration
  std::vector<std::string> fixed;  ///< key=value overrides for every case
  std::string design;
  std::size_t samples = 0;
  std::uint64_t seed = 0;
  std::vector<Factor> factors;
  std::vector<double> base_point;  ///< one_at_a_time
  std::vector<Tie> ties;
  double output_rate = 2.0;        ///< [Hz] time histories kept per case
  bool histories = true;
  std::map<std::string, int> key_lines;  ///< line in the study file of each factor, tie and `set` key
  std::vector<std::string> command_line_set;  ///< `towsim study --set` overrides (also in `fixed`, last)
};

/// Most cases a study file may define (a larger design is a configuration error, found before anything is
/// expanded; config::RunLimits::max_cases, far lower, is what the command line runs without --allow-large).
constexpr std::size_t kMaxStudyCases = 10000000;

StudyDef load_study(const std::string& path);
StudyDef load_study_string(const std::string& text, const std::string& name);

/// Adds `towsim study --set key=value` overrides: applied to every case after the study's `set`, recorded in the
/// study file and in every case's fingerprint.
void add_command_line_set(StudyDef& s, const std::vector<std::string>& overrides);

/// The case table: design columns, then tied columns (same order as the factors and ties).
CaseTable expand(const StudyDef& s);

/// Configuration overrides of case row `r` (fixed overrides first, then one per column).
std::vector<std::string> case_overrides(const StudyDef& s, const CaseTable& t, std::size_t r);

/// Units of a configuration key from its suffix (`_m` -> m, `_deg` -> deg, ...), "1" if none.
std::string key_units(const std::string& key);

}  // namespace towsim::study
