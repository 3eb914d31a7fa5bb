// towsim calibrate (calibrate/): the weighted least-squares fit recovers parameters from measurements made
// by the model itself, its standard errors and correlations are well formed, a calibration file is applied
// by a configuration's `calibration:` key with the documented precedence, and bad definitions get one
// located error each.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "support.hpp"
#include "towsim/calibrate/calibration_def.hpp"
#include "towsim/calibrate/fit.hpp"
#include "towsim/calibrate/report.hpp"
#include "towsim/calibrate/uncertainty.hpp"
#include "towsim/config/error.hpp"
#include "towsim/config/source.hpp"

using namespace towsim;
using towsim::test::TempDir;

namespace {

// Two short cases of the coupled default (level flight only: the turn starts after the level window), so
// that an evaluation costs a fraction of a second.
std::string synthetic_setup(const TempDir& d, const std::string& measurements) {
  const std::string cfg = std::string(TOWSIM_CONFIG_DIR) + "/default.yaml";
  d.file("study.yaml",
         "name: synthetic\nbase: " + cfg +
             "\nset: {simulation.duration_s: 40, vehicle.guidance.turn.start_s: 30}\ndesign: list\nfactors:\n"
             "  - {key: towfish.control.depth_setpoint_m, values: [60, 100]}\n"
             "  - {key: cable.length_m, values: [150, 250]}\n"
             "  - {key: cable.links, values: [30, 50]}\n"
             "  - {key: vehicle.guidance.turn.diameter_m, values: [250, 250]}\n"
             "  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [2200, 2437]}\n"
             "output: {rate_hz: 2}\n");
  d.file("inputs.csv", "case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint\n1,60,150,250,2200\n2,100,250,250,2437\n");
  d.file("measurements.csv", measurements);
  return d.file("cal.yaml",
                "name: synthetic\nstudy: study.yaml\ntrials: {inputs: inputs.csv, measurements: measurements.csv}\n"
                "parameters:\n"
                "  - {key: cable.loading.normal_drag_coeff, initial: 0.30, lower: 0.1, upper: 0.8}\n"
                "  - {key: vehicle.hull.axial_drag_coeff, initial: 0.45, lower: 0.1, upper: 0.6}\n"
                "targets:\n  - {quantity: tension_top_level, sigma: 0.01}\n  - {quantity: speed_level, sigma: 0.01}\n"
                "optimizer: {max_evaluations: 60, xtol_rel: 1e-4}\n");
}

}  // namespace

TEST_CASE("calibrate: the fit recovers the parameters that made the measurements", "[calibrate]") {
  TempDir d("calibrate-synthetic");
  // (the measurements file repeats the inputs in its first five columns, as the trials data does)
  const std::string header = "case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint,tension_level_trials_lb,vdt_speed_level_trials_mps\n";
  const char* inputs[] = {"1,60,150,250,2200", "2,100,250,250,2437"};
  // First the "measurements": the model itself at cable normal drag 0.45 and RMV axial drag 0.25.
  std::string path = synthetic_setup(d, header + inputs[0] + ",1,1\n" + inputs[1] + ",1,1\n");
  calibrate::CalibrationDef def = calibrate::load_calibration(path);
  std::vector<double> truth{0.45, 0.25};
  std::string rows;
  {
    calibrate::Calibrator cal(def, d / "work", 0, false);
    const auto r = cal.evaluate(truth, cal.fit_cases());
    REQUIRE(r.size() == 4);
    for (const auto& e : r) REQUIRE(e.status == "ok");
    char buf[128];
    for (int c = 0; c < 2; ++c) {
      std::snprintf(buf, sizeof buf, "%s,%.10g,%.10g\n", inputs[c], r[2 * c].towsim, r[2 * c + 1].towsim);
      rows += buf;
    }
  }
  path = synthetic_setup(d, header + rows);
  def = calibrate::load_calibration(path);
  calibrate::Calibrator cal(def, d / "work", 0, false);
  const calibrate::FitResult f = cal.fit(cal.fit_cases(), {0.30, 0.45}, def.max_evaluations);
  INFO("fitted " << f.x[0] << ", " << f.x[1] << "; cost " << f.cost_before << " -> " << f.cost << "; " << f.stop);
  // Tolerance: xtol_rel 1e-4 on parameters scaled to their range; the residuals are smooth in both, so the
  // optimum is found to well within 1 % of the range (0.007 and 0.005).
  CHECK(f.x[0] == Approx(truth[0]).margin(0.007));
  CHECK(f.x[1] == Approx(truth[1]).margin(0.005));
  CHECK(f.cost < 1e-2 * f.cost_before);
  // Standard errors exist (two parameters, four residuals) and are small; the correlation is a correlation.
  for (int j = 0; j < 2; ++j) CHECK(std::isfinite(f.std_error[j]));
  CHECK(f.correlation(0, 0) == Approx(1.0));
  CHECK(f.correlation(0, 1) == Approx(f.correlation(1, 0)));
  CHECK(std::abs(f.correlation(0, 1)) <= 1.0 + 1e-9);
  // The out-of-fit check, one per case: each towfish held its level depth (its set point within 0.5 m)
  // and left it by less than 2.3 % in the 10 s of turn; a departure is a distance, never negative.
  REQUIRE(f.checks.size() == 2);
  const double setpoint[] = {60.0, 100.0};
  for (int c = 0; c < 2; ++c) {
    INFO("case " << f.checks[c].case_number << ": level depth " << f.checks[c].depth_level << " m, departure "
                 << f.checks[c].depth_departure << " m");
    CHECK(f.checks[c].case_number == c + 1);
    CHECK(f.checks[c].status == "ok");
    CHECK(f.checks[c].depth_level == Approx(setpoint[c]).margin(0.5));
    REQUIRE(std::isfinite(f.checks[c].depth_departure));
    CHECK(f.checks[c].depth_departure < study::kTowfishDepthAgreement * setpoint[c]);
  }
  std::ostringstream report;
  calibrate::print_fit(report, def, f);
  CHECK_THAT(report.str(), Catch::Contains("out of the fit, at the fitted values: towfish depth in the turns") &&
                               !Catch::Contains("warning: the towfish left its depth"));
  // The calibration file holds the fitted values, nested by their keys, and is applied by `calibration:`.
  calibrate::write_calibration_file(d / "fitted.yaml", def, f, "test");
  d.file("run.yaml", "include: " + std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml\ncalibration: fitted.yaml\n");
  const auto src = config::Source::from_file(d / "run.yaml");
  CHECK(src.root()["cable"]["loading"]["normal_drag_coeff"].as<double>() == Approx(f.x[0]).epsilon(1e-3));
  CHECK(src.file_of("cable.loading.normal_drag_coeff") == d / "fitted.yaml");
}

TEST_CASE("calibrate: standard errors are s^2 (J^T J)^-1 whatever the parameters' scales, and none in an unseen direction",
          "[calibrate]") {
  // A linear model r = J x with columns of a governor gain (range 2e-4) beside a ballast mass (range 700
  // kg), derivatives 1e5 and 1e-2 per unit: J^T J's singular values spread over 14 decades. The closed form
  // s^2 (J^T J)^-1 of this well-posed 3 x 2 problem, by Cramer's rule, is the oracle; it must hold to
  // 1e-9 relative (double precision on a condition number of 10 in the scaled parameters).
  Eigen::MatrixXd J(3, 2);
  J << 1.0e5, 0.01, 2.0e5, -0.02, -1.0e5, 0.03;
  const double cost = 2.0, s2 = cost / (3 - 2);
  const double a = J.col(0).squaredNorm(), b = J.col(0).dot(J.col(1)), c = J.col(1).squaredNorm(), det = a * c - b * b;
  const auto cov = calibrate::parameter_covariance(J, {2e-4, 700.0}, cost);
  CHECK(cov.std_error[0] == Approx(std::sqrt(s2 * c / det)).epsilon(1e-9));
  CHECK(cov.std_error[1] == Approx(std::sqrt(s2 * a / det)).epsilon(1e-9));
  CHECK(cov.correlation(0, 1) == Approx(-b / std::sqrt(a * c)).epsilon(1e-9));
  CHECK(cov.correlation(1, 0) == Approx(cov.correlation(0, 1)));
  // The residuals do not see the third parameter: it has no standard error, and the first two keep theirs.
  // (A fourth residual that sees nothing keeps m - p = 1, so s^2 and J^T J of the first two are as above.)
  Eigen::MatrixXd J3 = Eigen::MatrixXd::Zero(4, 3);
  J3.topLeftCorner(3, 2) = J;
  const auto cov3 = calibrate::parameter_covariance(J3, {2e-4, 700.0, 1.0}, cost);
  CHECK(cov3.std_error[0] == Approx(cov.std_error[0]).epsilon(1e-9));
  CHECK(cov3.std_error[1] == Approx(cov.std_error[1]).epsilon(1e-9));
  CHECK(std::isnan(cov3.std_error[2]));
  CHECK(std::isnan(cov3.correlation(0, 2)));
  // Two parameters that only act together (equal columns in the scaled units) are not identified apart.
  Eigen::MatrixXd Jd(3, 2);
  Jd << 1.0, 2.0, 2.0, 4.0, 3.0, 6.0;
  const auto covd = calibrate::parameter_covariance(Jd, {2.0, 1.0}, cost);
  CHECK(std::isnan(covd.std_error[0]));
  CHECK(std::isnan(covd.std_error[1]));
}

TEST_CASE("calibrate: with acceptance bands, the least sum of squares that keeps every case inside them",
          "[calibrate]") {
  // Measurements from the model at cable drag 0.45 and RMV drag 0.25, but case 1's tension 2 % higher: the
  // least-squares optimum splits that between the two cases' tensions (and their speeds), with case 1 0.78 %
  // low and case 2 0.95 % high (both drags move the two tensions nearly together, so their 1.7 % spread
  // stays). A band of 0.9 % on the tension then asks for another point; the banded
  // fit's cost can only be higher than the least-squares one (same objective, a smaller feasible set), it
  // keeps both cases inside, and the report and the file say so. A band the optimum keeps changes nothing.
  TempDir d("calibrate-bands");
  const std::string header = "case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint,tension_level_trials_lb,vdt_speed_level_trials_mps\n";
  const char* inputs[] = {"1,60,150,250,2200", "2,100,250,250,2437"};
  std::string path = synthetic_setup(d, header + inputs[0] + ",1,1\n" + inputs[1] + ",1,1\n");
  std::string rows;
  {
    const calibrate::CalibrationDef def = calibrate::load_calibration(path);
    calibrate::Calibrator cal(def, d / "work", 0, false);
    const auto r = cal.evaluate({0.45, 0.25}, cal.fit_cases());
    char buf[128];
    for (int c = 0; c < 2; ++c) {
      std::snprintf(buf, sizeof buf, "%s,%.10g,%.10g\n", inputs[c], r[2 * c].towsim * (c == 0 ? 1.02 : 1.0), r[2 * c + 1].towsim);
      rows += buf;
    }
  }
  path = synthetic_setup(d, header + rows);
  calibrate::CalibrationDef plain = calibrate::load_calibration(path);
  calibrate::CalibrationDef banded = plain;
  banded.bands = {{"tension_top_level", 0.009}};
  calibrate::Calibrator cal_plain(plain, d / "work-plain", 0, false);
  const calibrate::FitResult ls = cal_plain.fit(cal_plain.fit_cases(), {0.30, 0.45}, plain.max_evaluations, false);
  std::vector<calibrate::BandValue> at_ls;
  calibrate::Calibrator cal(banded, d / "work", 0, false);
  cal.evaluate(ls.x, cal.fit_cases(), nullptr, &at_ls);
  REQUIRE(at_ls.size() == 2);
  INFO("least squares " << ls.x[0] << ", " << ls.x[1] << " (cost " << ls.cost << "): case 1 tension " << at_ls[0].deviation
                        << ", case 2 " << at_ls[1].deviation);
  REQUIRE(calibrate::worst_violation(at_ls) > 0.0);
  const calibrate::FitResult f = cal.fit(cal.fit_cases(), {0.30, 0.45}, banded.max_evaluations);
  INFO("banded " << f.x[0] << ", " << f.x[1] << " (cost " << f.cost << "): " << f.band_stop);
  CHECK(f.bands_met);
  REQUIRE(f.bands.size() == 2);
  for (const auto& b : f.bands) CHECK(std::abs(b.deviation) <= 0.009);
  CHECK(f.cost >= ls.cost * (1.0 - 1e-6));
  CHECK(f.band_stop.find("the least squares within the bands") != std::string::npos);
  std::ostringstream report;
  calibrate::print_fit(report, banded, f);
  CHECK_THAT(report.str(), Catch::Contains("tension_top_level        within 0.9 %: 2 of 2 cases inside"));
  calibrate::write_calibration_file(d / "fitted.yaml", banded, f, "test");
  std::ifstream in(d / "fitted.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("# Acceptance bands: tension_top_level within 0.9 %;\n#   every case inside: "));
  // Leave-one-out with the bands: each case refitted alone (its band kept) and the other predicted. The 2 %
  // that one case's tension differs from the model's shows in the other's prediction, outside 0.9 %, and the
  // report names both.
  std::ostringstream loo;
  calibrate::print_leave_one_out(loo, banded, f, cal.leave_one_out(f.x, banded.max_evaluations));
  CHECK_THAT(loo.str(), Catch::Contains("left-out cases predicted inside every band: 0 of 2\n  case 1: tension_top_level -") &&
                            Catch::Contains("\n  case 2: tension_top_level "));
  // A band wide enough for the optimum: the least-squares fit itself.
  banded.bands = {{"tension_top_level", 0.05}};
  calibrate::Calibrator cal_wide(banded, d / "work-wide", 0, false);
  const calibrate::FitResult w = cal_wide.fit(cal_wide.fit_cases(), {0.30, 0.45}, banded.max_evaluations, false);
  CHECK(w.x == ls.x);
  CHECK(w.band_stop == "the least-squares optimum keeps every case in its bands");
  // A definition's bands: quantity and width validated.
  const std::string base = "name: b\nstudy: study.yaml\ntrials: {inputs: inputs.csv, measurements: measurements.csv}\n"
                           "parameters:\n  - {key: cable.loading.normal_drag_coeff, initial: 0.3, lower: 0.1, upper: 0.8}\n"
                           "targets:\n  - {quantity: tension_top_level, sigma: 0.01}\n";
  const auto error_of = [&](const std::string& text) {
    try {
      calibrate::load_calibration(d.file("b.yaml", text));
      return std::string("(accepted)");
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
  };
  CHECK(error_of(base + "bands:\n  - {quantity: tension_top_level, within: 0.05}\n") == "(accepted)");
  CHECK_THAT(error_of(base + "bands:\n  - {quantity: tension, within: 0.05}\n"), Catch::Contains("is not a Table 1 quantity"));
  CHECK_THAT(error_of(base + "bands:\n  - {quantity: tension_top_level, within: 0}\n"), Catch::Contains("within"));
  CHECK_THAT(error_of(base + "bands:\n  - {quantity: speed_level, within: 0.05}\n  - {quantity: speed_level, within: 0.1}\n"),
             Catch::Contains("has a band twice"));
}

TEST_CASE("calibrate: a fixed setting is applied to every evaluation and written into the calibration file",
          "[calibrate]") {
  TempDir d("calibrate-fixed");
  const std::string header = "case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint,tension_level_trials_lb,vdt_speed_level_trials_mps\n";
  const std::string path = synthetic_setup(d, header + "1,60,150,250,2200,1,1\n2,100,250,250,2437,1,1\n");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Without the cable's tangential drag the level tension falls (docs/calibration.md: by 8 to 30 %).
  const std::string fixed_path = d.file("cal-fixed.yaml", text + "fixed:\n  - {key: cable.loading.tangential_drag_coeff, value: 0}\n");
  const calibrate::CalibrationDef plain = calibrate::load_calibration(path), fixed = calibrate::load_calibration(fixed_path);
  REQUIRE(fixed.fixed.size() == 1);
  CHECK(fixed.fixed[0].key == "cable.loading.tangential_drag_coeff");
  CHECK(fixed.fixed[0].value == "0");
  const std::vector<double> x{0.45, 0.25};
  calibrate::Calibrator a(plain, d / "work-a", 0, false), b(fixed, d / "work-b", 0, false);
  const auto ra = a.evaluate(x, a.fit_cases()), rb = b.evaluate(x, b.fit_cases());
  REQUIRE(ra.size() == 4);
  REQUIRE(rb.size() == 4);
  for (int c = 0; c < 2; ++c) {
    INFO("case " << c + 1 << ": tension " << ra[2 * c].towsim << " N, with the fixed setting " << rb[2 * c].towsim << " N");
    CHECK(rb[2 * c].towsim < 0.95 * ra[2 * c].towsim);
  }
  // The file carries the fixed value beside the fitted ones, and says which is which.
  calibrate::FitResult f;
  f.x = x;
  f.initial = x;
  f.std_error = {0.01, 0.01};
  f.at_bound = {false, false};
  f.cases = {1, 2};
  calibrate::write_calibration_file(d / "fitted.yaml", fixed, f, "test");
  std::ifstream out(d / "fitted.yaml");
  const std::string written((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
  CHECK_THAT(written, Catch::Contains("#   cable.loading.tangential_drag_coeff = 0 (fixed, not fitted)"));
  const YAML::Node y = YAML::LoadFile(d / "fitted.yaml");
  CHECK(y["cable"]["loading"]["tangential_drag_coeff"].as<double>() == 0.0);
  CHECK(y["cable"]["loading"]["normal_drag_coeff"].as<double>() == Approx(0.45));
  // A towfish that left its depth by more than the paper's 2.3 % is named (case 2: 2.5 m of 100 m), one
  // within it is not (case 1: 1.2 m of 60 m, 2.0 %), nor one at 2.3 % as printed (case 4: 2.33 m of
  // 100 m), nor a case without a value (case 3).
  f.checks = {{1, "ok", 60.0, 1.2}, {2, "ok", 100.0, 2.5}, {3, "diverged", NAN, NAN}, {4, "ok", 100.0, 2.33}};
  std::ostringstream report;
  calibrate::print_fit(report, fixed, f);
  INFO(report.str());
  CHECK_THAT(report.str(), Catch::Contains("  case 1 1.20 m (2.0 %)  ok\n  case 2 2.50 m (2.5 %)  ok\n"
                                           "  case 3 -  diverged\n  case 4 2.33 m (2.3 %)  ok\n") &&
                               Catch::Contains("warning: the towfish left its depth by more than 2.3 % in the turns of case 2:"));
  // Two beyond: the warning names both.
  f.checks[0].depth_departure = 6.0;
  std::ostringstream two;
  calibrate::print_fit(two, fixed, f);
  CHECK_THAT(two.str(), Catch::Contains("in the turns of cases 1, 2:"));
}

TEST_CASE("a killed calibration's scratch folder is removed by the next calibration, a live one's is kept",
          "[calibrate][cli]") {
  TempDir d("calibrate-scratch");
  const std::string header = "case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint,tension_level_trials_lb";
  // A target without its measurement column is a named error (it was "map::at").
  const std::string no_speed = synthetic_setup(d, header + "\n1,60,150,250,2200,1\n2,100,250,250,2437,1\n");
  const auto missing = towsim::test::towsim_cli("calibrate " + no_speed + " --evaluate-only -q", 120);
  CHECK(missing.code != 0);
  CHECK_THAT(missing.out, Catch::Contains("target speed_level: case 1 has no value in column 'vdt_speed_level_trials_mps'"));
  const std::string path =
      synthetic_setup(d, header + ",vdt_speed_level_trials_mps\n1,60,150,250,2200,1,1\n2,100,250,250,2437,1,1\n");
  // A process that has ended: kill -9 left its folder behind.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  REQUIRE(child > 0);
  waitpid(child, nullptr, 0);
  const auto tmp = std::filesystem::temp_directory_path();
  const auto dead = tmp / ("towsim-calibrate-" + std::to_string(child));
  const auto live = tmp / ("towsim-calibrate-" + std::to_string(getpid()));
  for (const auto& p : {dead, live}) {
    std::filesystem::create_directories(p);
    std::ofstream(p / "case.h5") << "left behind";
  }
  const auto r = towsim::test::towsim_cli("calibrate " + path + " --evaluate-only -q", 120);
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(!std::filesystem::exists(dead));
  CHECK(std::filesystem::exists(live / "case.h5"));  // this test process still runs
  std::filesystem::remove_all(live);
}

TEST_CASE("calibration files: the calibrated values win over included estimates, the including file wins over both",
          "[calibrate][config]") {
  TempDir d("calibration-key");
  d.file("estimate.yaml", "a: {x: 1, y: 2}\nb: 3\n");
  d.file("fit.yaml", "a: {x: 10}\n");
  d.file("system.yaml", "include: estimate.yaml\ncalibration: fit.yaml\nb: 4\n");
  d.file("user.yaml", "include: system.yaml\na: {y: 20}\n");
  d.file("override.yaml", "include: system.yaml\na: {x: 30}\n");
  const auto sys = config::Source::from_file(d / "system.yaml");
  CHECK(sys.root()["a"]["x"].as<int>() == 10);  // calibrated over the estimate
  CHECK(sys.root()["a"]["y"].as<int>() == 2);
  CHECK(sys.root()["b"].as<int>() == 4);
  CHECK_FALSE(sys.root()["calibration"]);
  CHECK(config::Source::from_file(d / "user.yaml").root()["a"]["x"].as<int>() == 10);
  CHECK(config::Source::from_file(d / "override.yaml").root()["a"]["x"].as<int>() == 30);
  // A section the configuration lacks is not created.
  d.file("fit-more.yaml", "a: {x: 10}\nvehicle: {mass: 1}\n");
  d.file("partial.yaml", "include: estimate.yaml\ncalibration: fit-more.yaml\n");
  const auto partial = config::Source::from_file(d / "partial.yaml");
  CHECK(partial.root()["a"]["x"].as<int>() == 10);
  CHECK_FALSE(partial.root()["vehicle"]);
  // A calibration file holds values only; a missing one is named.
  d.file("bad-fit.yaml", "include: estimate.yaml\n");
  d.file("bad.yaml", "calibration: bad-fit.yaml\n");
  CHECK_THROWS_WITH(config::Source::from_file(d / "bad.yaml"), Catch::Contains("holds values only"));
  d.file("missing.yaml", "calibration: nowhere.yaml\n");
  CHECK_THROWS_WITH(config::Source::from_file(d / "missing.yaml"), Catch::Contains("nowhere.yaml"));
}

TEST_CASE("calibration definitions: one located error per mistake", "[calibrate]") {
  TempDir d("calibrate-errors");
  const std::string study = std::string(TOWSIM_SOURCE_DIR) + "/studies/table1.yaml";
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  const std::string head = "study: " + study + "\ntrials: {inputs: " + data + "trials-table1-inputs.csv, measurements: " +
                           data + "trials-table1-calibration.csv}\n";
  const auto error_of = [&](const std::string& body) {
    try {
      calibrate::load_calibration(d.file("c.yaml", head + body));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string p = "parameters:\n  - {key: cable.loading.normal_drag_coeff, initial: 0.5, lower: 0.1, upper: 1}\n";
  const std::string t = "targets:\n  - {quantity: tension_top_level, sigma: 0.03}\n";
  CHECK_THAT(error_of(p + "targets:\n  - {quantity: tension, sigma: 0.03}\n"),
             Catch::Contains("targets.0.quantity") && Catch::Contains("not a Table 1 quantity"));
  CHECK_THAT(error_of("parameters:\n  - {key: k, initial: 2, lower: 0.1, upper: 1}\n" + t),
             Catch::Contains("parameters.0.initial") && Catch::Contains("within [lower, upper]"));
  CHECK_THAT(error_of("parameters:\n  - {key: k, initial: 0.5, lower: 1, upper: 0.1}\n" + t),
             Catch::Contains("parameters.0.upper"));
  CHECK_THAT(error_of(p + "  - {key: cable.loading.normal_drag_coeff, initial: 0.5, lower: 0.1, upper: 1}\n" + t),
             Catch::Contains("fitted twice"));
  CHECK_THAT(error_of(p + "targets:\n  - {quantity: tension_top_level, sigma: 0}\n"), Catch::Contains("sigma"));
  CHECK_THAT(error_of(p + t + "cases: [1, 1]\n"), Catch::Contains("distinct"));
  CHECK_THAT(error_of(p + t + "fixed:\n  - {key: cable.loading.normal_drag_coeff, value: 0.3}\n"),
             Catch::Contains("fixed.0.key") && Catch::Contains("both fitted and fixed"));
  CHECK_THAT(error_of(p + t + "fixed:\n  - {key: vehicle.control.depth.ki}\n"), Catch::Contains("fixed.0.value"));
  CHECK_THAT(error_of(p + t + "fixed:\n  - {key: cable.loading, value: 0}\n"),
             Catch::Contains("fixed.0.key") && Catch::Contains("overlaps 'cable.loading.normal_drag_coeff'"));
  CHECK(error_of(p + t + "fixed:\n  - {key: vehicle.control.depth.ki, value: 0}\n") == "(accepted)");
  CHECK_THAT(error_of(p + t + "optimiser: {max_evaluations: 5}\n"), Catch::Contains("optimiser"));
  CHECK(error_of(p + t) == "(accepted)");
}

TEST_CASE("the shipped calibration: made by studies/calibration.yaml, within its bounds, applied by the default",
          "[calibrate]") {
  const auto def = calibrate::load_calibration(std::string(TOWSIM_SOURCE_DIR) + "/studies/calibration.yaml");
  const auto fit = config::Source::from_file(std::string(TOWSIM_CONFIG_DIR) + "/calibration/trials-1998.yaml");
  const auto dflt = config::Source::from_file(std::string(TOWSIM_CONFIG_DIR) + "/default.yaml");
  const auto at = [](const config::Source& src, const std::string& key) {
    YAML::Node n = YAML::Clone(src.root());
    std::size_t from = 0;
    for (;;) {
      const auto dot = key.find('.', from);
      n.reset(YAML::Node(n[key.substr(from, dot == std::string::npos ? std::string::npos : dot - from)]));
      if (dot == std::string::npos) return n;
      from = dot + 1;
    }
  };
  for (const auto& p : def.parameters) {
    INFO(p.key);
    const YAML::Node a = at(fit, p.key), b = at(dflt, p.key);
    REQUIRE(a.IsScalar());
    CHECK(a.as<double>() >= p.lower);
    CHECK(a.as<double>() <= p.upper);
    CHECK(b.as<double>() == a.as<double>());
    CHECK(dflt.file_of(p.key).find("calibration/trials-1998.yaml") != std::string::npos);
  }
  // The fixed settings the fit was made with come with it.
  REQUIRE(!def.fixed.empty());
  for (const auto& f : def.fixed) {
    INFO(f.key);
    const YAML::Node a = at(fit, f.key);
    REQUIRE(a.IsScalar());
    CHECK(a.Scalar() == f.value);
    CHECK(at(dflt, f.key).Scalar() == f.value);
    CHECK(dflt.file_of(f.key).find("calibration/trials-1998.yaml") != std::string::npos);
  }
}

TEST_CASE("uncertainty: per trials case, percentile bands of a sampled study and the trials value beside them",
          "[calibrate][uncertainty]") {
  TempDir d("uncertainty");
  const std::string base = std::string(TOWSIM_CONFIG_DIR) + "/figure8.yaml";
  const std::string data = std::string(TOWSIM_SOURCE_DIR) + "/data/";
  // Trials cases 1 and 3, flown to the end of their level legs (100 s).
  d.file("cases.yaml", "name: cases\nbase: " + base +
                           "\nset: {simulation.duration_s: 100}\ndesign: list\nfactors:\n"
                           "  - {key: towfish.control.depth_setpoint_m, values: [20, 60]}\n"
                           "  - {key: cable.length_m, values: [50, 120]}\n  - {key: cable.links, values: [10, 24]}\n"
                           "  - {key: vehicle.guidance.figure8.turn_diameter_m, values: [250, 250]}\n"
                           "  - {key: vehicle.propulsion.governor.rpm_setpoint, values: [1895, 2102]}\n");
  d.file("sampled.yaml", "name: sampled\nbase: " + base +
                             "\ndesign: latin_hypercube\nsamples: 4\nseed: 3\nfactors:\n"
                             "  - {key: vehicle.fuel.fill, distribution: {type: uniform, low: 0.05, high: 1.0}}\n");
  calibrate::UncertaintyOptions o;
  o.sampled_study = d / "sampled.yaml";
  o.cases_study = d / "cases.yaml";
  o.inputs_csv = data + "trials-table1-inputs.csv";
  o.measurements_csv = data + "trials-table1-calibration.csv";
  o.out_dir = d / "out";
  o.quantities = {"rmv_depth_level", "tension_top_level"};
  o.progress = false;
  const auto bands = calibrate::run_uncertainty(o);
  REQUIRE(bands.size() == 4);
  CHECK(bands[0].case_number == 1);
  CHECK(bands[2].case_number == 3);
  for (const auto& b : bands) {
    INFO(b.case_number << " " << b.quantity);
    CHECK(b.samples == 4);
    CHECK(b.p5 <= b.p50);
    CHECK(b.p50 <= b.p95);
  }
  CHECK(bands[0].trials == Approx(3.1));                  // case 1's RMV depth, m
  CHECK(bands[1].trials == Approx(597 * 4.4482216152605));  // case 1's tension, lb -> N
  CHECK(bands[1].units == "N");
  calibrate::write_bands_csv(d / "bands.csv", bands);
  std::ifstream in(d / "bands.csv");
  std::string header;
  std::getline(in, header);
  CHECK(header == "case,quantity,units,p5,p50,p95,trials");
  std::ostringstream os;
  calibrate::print_bands(os, bands);
  CHECK_THAT(os.str(), Catch::Contains("published values lie inside their 5-95 % band"));
  // A list study as the sampled one is refused with its name.
  o.sampled_study = d / "cases.yaml";
  CHECK_THROWS_WITH(calibrate::run_uncertainty(o), Catch::Contains("is not sampled"));
}
