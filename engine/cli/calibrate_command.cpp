// towsim calibrate: weighted least-squares fit of named parameters to the published trials cases.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/calibrate/calibration_def.hpp"
#include "towsim/calibrate/fit.hpp"
#include "towsim/calibrate/report.hpp"

namespace towsim::cli {

int calibrate_command(const CalibrateArgs& a) {
  require_kind(a.file, DefinitionKind::calibration);
  const calibrate::CalibrationDef def = calibrate::load_calibration(a.file);
  if (a.out_given) check_output(a.out, "-o");
  const std::string out = a.out_given ? a.out : "results/calibration/" + def.name + ".yaml";
  check_not_input(out, "-o", {a.file, def.study_path});
  make_parent(out);
  // The evaluations' study files: scratch, removed at the end (in the temporary folder, not beside the output),
  // and those of earlier calibrations that were killed, at the start.
  remove_stale_scratch("towsim-calibrate-");
  const std::string work =
      (std::filesystem::temp_directory_path() / ("towsim-calibrate-" + std::to_string(::getpid()))).string();
  // Removed however the command ends (a case with an error throws out of the fit).
  struct Scratch {
    std::string dir;
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } scratch{work};
  calibrate::Calibrator cal(def, work, a.jobs, !a.quiet);
  std::vector<double> start;
  for (const auto& p : def.parameters) start.push_back(p.initial);
  const int max_evaluations = a.max_evaluations > 0 ? a.max_evaluations : def.max_evaluations;
  const auto t0 = std::chrono::steady_clock::now();
  calibrate::FitResult f;
  if (a.evaluate_only) {
    f.cases = cal.fit_cases();
    f.initial = f.x = start;
    f.before = f.after = cal.evaluate(start, f.cases, &f.checks, def.bands.empty() ? nullptr : &f.bands);
    f.bands_met = def.bands.empty() || calibrate::worst_violation(f.bands) <= 0.0;
    f.fitted = false;
    f.band_stop = "not fitted";
    f.cost_before = f.cost = calibrate::cost_of(f.after);
    f.std_error.assign(start.size(), NAN);
    f.at_bound.assign(start.size(), false);
    f.evaluations = 1;
    f.stop = "evaluated at the initial values only";
  } else {
    f = cal.fit(cal.fit_cases(), start, max_evaluations);
  }
  calibrate::print_fit(std::cout, def, f);
  if (a.leave_one_out) calibrate::print_leave_one_out(std::cout, def, f, cal.leave_one_out(f.x, max_evaluations));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.evaluate_only) {
    std::string command = "towsim calibrate " + a.file + (a.out_given ? " -o " + a.out : "");
    if (a.max_evaluations > 0) command += " --max-evaluations " + std::to_string(a.max_evaluations);
    calibrate::write_calibration_file(out, def, f, command);
    std::cout << "\nwrote " << out << "\n";
  }
  std::cout << cal.evaluations() << " evaluations in " << wall << " s wall\n";
  return kOk;
}

}  // namespace towsim::cli
