// One run to one HDF5 file. Layout (every dataset has a `units` attribute):
//   /                 attrs: program, version, git_commit, model, created_utc, status, status_reason,
//                     status_time_s, status_component, steps, evaluations, wall_s, max_link_drift
//   /config           the resolved configuration (YAML text, 1 string)
//   /time             output times [s], a dimension scale
//   /history/<name>   one dataset per channel (tension_top, depth, roll, ...), dimension 0 = /time
//   /shapes/time      snapshot times [s] (dimension scale); /shapes/joint joint index 0..N (scale)
//   /shapes/position  [snapshot, joint, xyz] NED [m]
#pragma once
#include <string>

#include "towsim/model/model.hpp"
#include "towsim/run/run.hpp"

namespace towsim::io {

void write_run(const std::string& path, const Model& model, const RunResult& result);

/// "YYYY-MM-DDTHH:MM:SSZ" now.
std::string utc_now();

}  // namespace towsim::io
