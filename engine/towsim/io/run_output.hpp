// One run to one HDF5 file, laid out for xarray / netCDF-4 (io/cf.hpp): every group opens with
// `xr.open_dataset(path, group=..., engine="h5netcdf")`. Numbers carry `units` and `long_name`.
//   /                 attrs: Conventions, title, source, history, program, version, git_commit, model,
//                     created_utc, status, status_reason, status_time_s, status_component, steps,
//                     evaluations, wall_s, max_link_drift
//   /config           the resolved configuration (YAML text, a scalar string)
//   /history/time     output times [s], coordinate of dimension `time`
//   /history/<name>   one variable per channel (tension_top, depth, roll, ...) on `time`
//   /shapes/time      cable shape snapshot times [s] (its own dimension `time`)
//   /shapes/joint     joint index 0 (tow point) .. N (lower end), coordinate of dimension `joint`
//   /shapes/north, /shapes/east, /shapes/down   joint positions [time, joint] in NED [m]
//   /events/time, kind, detail   what happened when (run/events.hpp) on dimension `event`, when anything did
//   /summary/<name>   the Table 1 quantities of run/summary.hpp, scalars with units
//   /waypoints/x, y, turn        the tow vehicle's waypoints on dimension `waypoint` (waypoint modes)
#pragma once
#include <string>

#include "towsim/model/model.hpp"
#include "towsim/run/run.hpp"

namespace towsim::io {

/// `command` goes into the file's `history` attribute (what made it).
void write_run(const std::string& path, const Model& model, const RunResult& result,
               const std::string& command = "towsim run");

/// What a run file (write_run) at `path` holds, "a run of the model 'NAME'", or "" when `path` is no run
/// file (missing, another file, a study's): a study or merge refuses to replace one.
std::string run_file_at(const std::string& path);

/// "YYYY-MM-DDTHH:MM:SSZ" now.
std::string utc_now();

class H5File;
/// Events under `group` on their own dimension `event`: time [s], kind, detail, and (a study's table)
/// the case row of each.
void write_events(H5File& f, const std::string& group, const std::vector<Event>& events,
                  const std::vector<long long>* cases = nullptr);

}  // namespace towsim::io
