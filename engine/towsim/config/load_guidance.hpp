// The `vehicle.guidance` section: mode (heading, rudder, waypoints, figure8, preview) and its keys
// (docs/config.md). Figure-8 and preview modes generate their waypoints here (nav/patterns.hpp).
#pragma once
#include "towsim/config/reader.hpp"
#include "towsim/model/vehicle.hpp"
#include "towsim/nav/patterns.hpp"

namespace towsim::config {

void read_guidance(Section g, Vehicle& v);

/// The survey of `vehicle.guidance.survey` (for `towsim preview` as well as preview mode).
Survey read_survey(Section s);

}  // namespace towsim::config
