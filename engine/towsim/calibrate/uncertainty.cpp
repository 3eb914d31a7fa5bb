#include "towsim/calibrate/uncertainty.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "towsim/study/executor.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/sensitivity.hpp"
#include "towsim/study/study_def.hpp"

namespace towsim::calibrate {

std::vector<Band> run_uncertainty(const UncertaintyOptions& o) {
  const study::StudyDef cases = study::load_study(o.cases_study);
  if (cases.design != "list") throw study::QueryError(o.cases_study + ": the trials cases must be a list study");
  const study::StudyDef sampled = study::load_study(o.sampled_study);
  if (sampled.samples == 0)
    throw study::QueryError(o.sampled_study + ": design " + sampled.design + " is not sampled (monte_carlo, latin_hypercube, sobol)");
  if (sampled.base_path != cases.base_path)
    throw study::QueryError(o.sampled_study + ": its base " + sampled.base_path + " is not the trials study's " +
                             cases.base_path);
  for (const std::string& name : o.quantities)
    if (!study::find_trials_quantity(name)) throw study::QueryError("uncertainty: " + name + " is not a Table 1 quantity");
  const auto trials = study::read_trials(o.inputs_csv, o.measurements_csv);
  const study::CaseTable table = study::expand(cases);
  const std::vector<long> row_of = study::match_trials_rows(cases, table, trials);  // by the inputs
  std::filesystem::create_directories(o.out_dir);
  std::vector<Band> bands;
  for (std::size_t k = 0; k < trials.size(); ++k) {
    if (row_of[k] < 0) continue;
    study::StudyDef s = sampled;
    s.name = sampled.name + "-case" + std::to_string(trials[k].number);
    study::add_command_line_set(s, study::case_overrides(cases, table, static_cast<std::size_t>(row_of[k])));
    s.histories = false;
    study::ExecOptions eo;
    eo.output = (std::filesystem::path(o.out_dir) / (s.name + ".h5")).string();
    eo.jobs = o.jobs;
    eo.progress = false;
    eo.resume = true;
    eo.command = "towsim uncertainty " + o.sampled_study;
    const study::ExecReport rep = study::run_study(s, eo);
    if (o.progress)
      std::cerr << "uncertainty: case " << trials[k].number << ": " << rep.cases << " samples (" << rep.ran << " run, "
                << rep.failures.size() << " not ok) in " << rep.wall_seconds << " s -> " << eo.output << "\n";
    const study::StudyResults r = study::read_study_results(eo.output, "uncertainty");
    for (const std::string& name : o.quantities) {
      const study::TrialsQuantity& q = *study::find_trials_quantity(name);
      const bool level = name.find("_level") != std::string::npos;
      std::vector<double> v;
      const auto col = r.q.find(name);
      for (std::size_t i = 0; col != r.q.end() && i < r.cases(); ++i)
        if (std::isfinite(col->second[i]) && (level || r.status[i] == "ok")) v.push_back(col->second[i]);
      Band b;
      b.case_number = trials[k].number;
      b.quantity = name;
      b.units = study::si_units(q);
      b.samples = static_cast<int>(v.size());
      b.p5 = v.empty() ? NAN : study::percentile(v, 5);
      b.p50 = v.empty() ? NAN : study::percentile(v, 50);
      b.p95 = v.empty() ? NAN : study::percentile(v, 95);
      const auto t = trials[k].published.find(q.trials);
      b.trials = t == trials[k].published.end() ? NAN : t->second / q.scale;
      bands.push_back(b);
    }
  }
  return bands;
}

void print_bands(std::ostream& os, const std::vector<Band>& bands) {
  os << "Prediction bands over the unlogged state (5, 50 and 95th percentiles; trials value inside the band?)\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-24s %4s %8s %10s %10s %10s %10s  %-6s  %s\n", "quantity", "case", "samples", "p5",
                "p50", "p95", "trials", "inside", "units");
  os << buf;
  int inside = 0, published = 0;
  for (const Band& b : bands) {
    const study::TrialsQuantity& q = *study::find_trials_quantity(b.quantity);
    const double s = q.scale;
    const bool has = std::isfinite(b.trials);
    const bool in = has && b.trials >= b.p5 && b.trials <= b.p95;
    published += has;
    inside += in;
    // At the printed 3 decimals a value that rounds to zero prints as 0.000, not -0.000.
    const auto shown = [](double v) { return std::abs(v) < 5e-4 ? 0.0 : v; };
    char trial[32] = "-";
    if (has) std::snprintf(trial, sizeof trial, "%.3f", shown(b.trials * s));
    std::snprintf(buf, sizeof buf, "%-24s %4d %8d %10.3f %10.3f %10.3f %10s  %-6s  %s\n", b.quantity.c_str(),
                  b.case_number, b.samples, shown(b.p5 * s), shown(b.p50 * s), shown(b.p95 * s), trial,
                  has ? (in ? "yes" : "no") : "-", q.unit);
    os << buf;
  }
  os << inside << " of " << published << " published values lie inside their 5-95 % band\n";
}

void write_bands_csv(const std::string& path, const std::vector<Band>& bands) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "case,quantity,units,p5,p50,p95,trials\n";
  char buf[320];
  for (const Band& b : bands) {
    if (b.samples == 0) continue;  // no sample with a value (every one failed before it): no band
    std::string t;
    if (std::isfinite(b.trials)) {
      std::snprintf(buf, sizeof buf, "%.10g", b.trials);
      t = buf;
    }
    std::snprintf(buf, sizeof buf, "%d,%s,%s,%.10g,%.10g,%.10g,%s\n", b.case_number, b.quantity.c_str(), b.units.c_str(),
                  b.p5, b.p50, b.p95, t.c_str());
    out << buf;
  }
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
}

}  // namespace towsim::calibrate
