// The navigation commands of the towsim command line: `preview` (a configuration's waypoint pattern to
// CSV and PNG) and `summary` (the Table 1 quantities and events stored in a run file).
#pragma once
#include <string>
#include <vector>

namespace towsim::cli {

int preview_command(const std::string& config, const std::vector<std::string>& sets, const std::string& csv,
                    const std::string& png);
int summary_command(const std::string& run_h5, bool json);

}  // namespace towsim::cli
