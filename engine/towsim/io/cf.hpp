// netCDF-4 / CF conventions for towsim's HDF5 files, so that xarray (h5netcdf or netCDF4 engine), h5py
// and netCDF tools read every group as a dataset: each group holds its own dimension scales (a
// coordinate variable named like its dimension, e.g. `case`, `time`), every variable carries `units`
// (numbers) and `long_name`, auxiliary coordinates (a study's factor values) are listed in each data
// variable's `coordinates` attribute, and the root carries `Conventions`, `title`, `source`, `history`
// and the program's version and git commit (CF 1.8, sections 2.6, 4.4 and 5).
#pragma once
#include <string>
#include <vector>

#include "towsim/io/h5_file.hpp"

namespace towsim::io {

/// "towsim 0.1.0 (git 1a2b3c4d5e6f)": the program, its version and git commit.
std::string program_version();

/// Root attributes of every towsim output: Conventions, title, source, history (creation time and
/// command), program, version, git_commit, created_utc.
void write_provenance(H5File& f, const std::string& title, const std::string& command);

/// A readable description of a channel (`tension_top`, `rmv_engine_rpm`, `deflection_wing`, ...), a summary
/// quantity (`tension_top_turn_max`, `rpm_level`, ...) or any other towsim name: known names from a table,
/// quantities by their suffix (level, turn min/max, ...) over their channel, anything else spelled out.
std::string long_name(const std::string& name);

/// Sets `long_name` on a dataset.
void set_long_name(H5File& f, const std::string& path, const std::string& text);

/// Writes the 1-D coordinate variable `group/name` (a dimension scale named `name`) with units and long_name.
void write_coordinate(H5File& f, const std::string& group, const std::string& name, const std::vector<double>& values,
                      const std::string& units, const std::string& text);
void write_coordinate(H5File& f, const std::string& group, const std::string& name,
                      const std::vector<long long>& values, const std::string& units, const std::string& text);

/// The coordinate `group/time` [s] with CF standard_name time and axis T.
void write_time_coordinate(H5File& f, const std::string& group, const std::vector<double>& values,
                           const std::string& text);

/// Attaches the coordinate variables `group/dims[k]` to dimension k of `path`.
void attach_dims(H5File& f, const std::string& path, const std::string& group, const std::vector<std::string>& dims);

/// Sets the CF `coordinates` attribute (blank-separated names of auxiliary coordinate variables).
void set_coordinates(H5File& f, const std::string& path, const std::vector<std::string>& names);

}  // namespace towsim::io
