// One run to one HDF5 file. Layout (every dataset has a `units` attribute):
//   /                 attrs: program, version, git_commit, model, created_utc, status, status_reason,
//                     status_time_s, status_component, steps, evaluations, wall_s, max_link_drift
//   /config           the resolved configuration (YAML text, 1 string)
//   /time             output times [s], a dimension scale
//   /history/<name>   one dataset per channel (tension_top, depth, roll, ...), dimension 0 = /time
//   /shapes/time      snapshot times [s] (dimension scale); /shapes/joint joint index 0..N (scale)
//   /shapes/position  [snapshot, joint, xyz] NED [m]
//   /events/time, kind, detail   what happened when (run/events.hpp), when anything did
//   /summary/<name>   the Table 1 quantities of run/summary.hpp, scalars with units
//   /waypoints/x, y, turn        the tow vehicle's waypoints (waypoint modes)
#pragma once
#include <string>

#include "towsim/model/model.hpp"
#include "towsim/run/run.hpp"

namespace towsim::io {

void write_run(const std::string& path, const Model& model, const RunResult& result);

class H5File;
/// Events as three datasets under `group`: time [s], kind, detail.
void write_events(H5File& f, const std::string& group, const std::vector<Event>& events);

/// "YYYY-MM-DDTHH:MM:SSZ" now.
std::string utc_now();

}  // namespace towsim::io
