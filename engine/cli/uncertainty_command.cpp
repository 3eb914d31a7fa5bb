// towsim uncertainty: the trials cases under the tow vehicle's unlogged fuel, ballast and BG.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/calibrate/uncertainty.hpp"

namespace towsim::cli {

int uncertainty_command(const UncertaintyArgs& a) {
  if (a.out.empty()) throw UsageError("-o: the output folder name is empty");
  require_kind(a.file, DefinitionKind::study);
  require_kind(a.cases, DefinitionKind::study);
  calibrate::UncertaintyOptions o;
  o.sampled_study = a.file;
  o.cases_study = a.cases;
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  o.inputs_csv = data + "trials-table1-inputs.csv";
  o.measurements_csv = data + "trials-table1-calibration.csv";
  o.out_dir = a.out;
  o.quantities = a.quantities;
  o.jobs = a.jobs;
  o.progress = !a.quiet;
  const auto bands = calibrate::run_uncertainty(o);
  calibrate::print_bands(std::cout, bands);
  const std::string csv = (std::filesystem::path(a.out) / (std::filesystem::path(a.file).stem().string() + "-bands.csv")).string();
  calibrate::write_bands_csv(csv, bands);
  std::cout << "wrote " << csv << " (towsim figures STUDY.h5 --uncertainty " << csv << " draws it)\n";
  return kOk;
}

}  // namespace towsim::cli
