#include "towsim/calibrate/fit.hpp"

#include <nlopt.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "towsim/model/number_text.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/results.hpp"

namespace towsim::calibrate {

namespace fs = std::filesystem;

namespace {

struct Objective {
  Calibrator* cal;
  const CalibrationDef* def;
  const std::vector<int>* cases;
  std::exception_ptr error;
  double best = INFINITY;
  std::vector<double> best_x;
};

std::vector<double> unscale(const CalibrationDef& d, const double* u) {
  std::vector<double> x(d.parameters.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] = d.parameters[j].lower + u[j] * (d.parameters[j].upper - d.parameters[j].lower);
  return x;
}

double objective(unsigned n, const double* u, double* grad, void* data) {
  (void)n;
  (void)grad;  // BOBYQA uses no gradient
  auto* o = static_cast<Objective*>(data);
  try {
    const std::vector<double> x = unscale(*o->def, u);
    const double c = cost_of(o->cal->evaluate(x, *o->cases));
    if (c < o->best) {
      o->best = c;
      o->best_x = x;
    }
    return c;
  } catch (...) {
    o->error = std::current_exception();
    return HUGE_VAL;
  }
}

// The banded fit's objective and constraints share each evaluation: COBYLA asks for both at one point.
struct Banded {
  Calibrator* cal;
  const CalibrationDef* def;
  const std::vector<int>* cases;
  std::exception_ptr error;
  std::vector<double> last_u;
  double last_cost = 0;
  std::vector<BandValue> last_bands;
  double best = INFINITY;  ///< least cost of a point inside every band
  std::vector<double> best_x;
  void at(const double* u) {
    const std::size_t p = def->parameters.size();
    if (last_u.size() == p && std::equal(last_u.begin(), last_u.end(), u)) return;
    const std::vector<double> x = unscale(*def, u);
    last_cost = cost_of(cal->evaluate(x, *cases, nullptr, &last_bands));
    last_u.assign(u, u + p);
    if (worst_violation(last_bands, kBandSafety) <= 0.0 && last_cost < best) {
      best = last_cost;
      best_x = x;
    }
  }
};

double banded_objective(unsigned, const double* u, double*, void* data) {
  auto* o = static_cast<Banded*>(data);
  try {
    o->at(u);
    return o->last_cost;
  } catch (...) {
    o->error = std::current_exception();
    return HUGE_VAL;
  }
}

void banded_constraints(unsigned m, double* g, unsigned, const double* u, double*, void* data) {
  auto* o = static_cast<Banded*>(data);
  try {
    o->at(u);
    for (unsigned i = 0; i < m; ++i) g[i] = o->last_bands[i].violation() + kBandSafety * o->last_bands[i].within;
  } catch (...) {
    o->error = std::current_exception();
    for (unsigned i = 0; i < m; ++i) g[i] = HUGE_VAL;
  }
}

const char* stop_text(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "converged";
    case NLOPT_STOPVAL_REACHED: return "objective reached its stop value";
    case NLOPT_FTOL_REACHED: return "converged (objective change below tolerance)";
    case NLOPT_XTOL_REACHED: return "converged (parameter change below xtol_rel)";
    case NLOPT_MAXEVAL_REACHED: return "stopped at max_evaluations";
    case NLOPT_MAXTIME_REACHED: return "stopped at the time limit";
    case NLOPT_ROUNDOFF_LIMITED: return "stopped by round-off";
    case NLOPT_FORCED_STOP: return "stopped by an error";
    default: return "failed";
  }
}

}  // namespace

double worst_violation(const std::vector<BandValue>& bands, double safety) {
  double w = -INFINITY;
  for (const BandValue& b : bands) w = std::max(w, b.violation() + safety * b.within);
  return w;
}

double cost_of(const std::vector<Residual>& r) {
  double s = 0;
  for (const auto& e : r) s += e.residual * e.residual;
  return s;
}

Calibrator::Calibrator(const CalibrationDef& def, std::string work_dir, int jobs, bool progress)
    : def_(def), work_dir_(std::move(work_dir)), jobs_(jobs), progress_(progress) {
  study_ = study::load_study(def.study_path);
  if (study_.design != "list")
    throw std::runtime_error(def.file + ": study " + def.study_path + " has design " + study_.design +
                             "; a calibration needs a list study over the trials inputs");
  trials_ = study::read_trials(def.inputs_csv, def.measurements_csv);
  const study::CaseTable t = study::expand(study_);
  study_row_ = study::match_trials_rows(study_, t, trials_);
  for (std::size_t k = 0; k < trials_.size(); ++k) {
    const bool wanted = def.cases.empty() ? !trials_[k].published.empty()
                                          : std::count(def.cases.begin(), def.cases.end(), trials_[k].number) > 0;
    if (!wanted) continue;
    if (trials_[k].published.empty())
      throw std::runtime_error(def.file + ": case " + std::to_string(trials_[k].number) + " has no published measurements");
    if (study_row_[k] < 0)
      throw std::runtime_error(def.file + ": case " + std::to_string(trials_[k].number) + " is not in study " +
                               def.study_path);
    std::vector<std::pair<std::string, std::string>> needed;  // (what, quantity)
    for (const Target& t : def.targets) needed.emplace_back("target", t.quantity);
    for (const AcceptanceBand& b : def.bands) needed.emplace_back("band", b.quantity);
    for (const auto& [what, quantity] : needed) {
      const study::TrialsQuantity& q = *study::find_trials_quantity(quantity);  // (validated by the loader)
      if (trials_[k].published.count(q.trials) == 0)
        throw std::runtime_error(def.file + ": " + what + " " + quantity + ": case " + std::to_string(trials_[k].number) +
                                 " has no value in column '" + q.trials + "' of " + def.measurements_csv);
    }
    fit_cases_.push_back(trials_[k].number);
  }
  for (int c : def.cases)
    if (std::count(fit_cases_.begin(), fit_cases_.end(), c) == 0)
      throw std::runtime_error(def.file + ": case " + std::to_string(c) + " is not a trials case of " + def.inputs_csv);
  if (fit_cases_.empty()) throw std::runtime_error(def.file + ": no case to fit");
  fs::remove_all(work_dir_);
  fs::create_directories(work_dir_);
}

std::vector<Residual> Calibrator::evaluate(const std::vector<double>& x, const std::vector<int>& cases,
                                           std::vector<CaseCheck>* checks, std::vector<BandValue>* bands) {
  // The study restricted to `cases` (a list design: every factor keeps the levels of those rows).
  study::StudyDef s = study_;
  std::vector<std::size_t> ks;
  for (int c : cases)
    for (std::size_t k = 0; k < trials_.size(); ++k)
      if (trials_[k].number == c) ks.push_back(k);
  for (auto& f : s.factors) {
    std::vector<double> levels;
    for (std::size_t k : ks) levels.push_back(f.levels[static_cast<std::size_t>(study_row_[k])]);
    f.levels = levels;
  }
  s.histories = false;
  std::vector<std::string> sets;
  for (const FixedSetting& f : def_.fixed) sets.push_back(f.key + "=" + f.value);
  for (std::size_t j = 0; j < x.size(); ++j) sets.push_back(def_.parameters[j].key + "=" + exact_number_text(x[j]));
  study::add_command_line_set(s, sets);
  study::ExecOptions o;
  o.output = (fs::path(work_dir_) / "evaluation.h5").string();
  o.jobs = jobs_;
  o.progress = false;
  o.command = "towsim calibrate " + def_.file;
  fs::remove_all(study::case_dir(o.output));
  fs::remove(o.output);
  const study::ExecReport rep = study::run_study(s, o);
  if (!rep.complete) throw std::runtime_error("calibration evaluation " + o.output + " did not complete");
  const study::StudyResults r = study::read_study_results(o.output, "calibrate");
  const std::vector<long> rows = study::match_trials_rows(r, trials_);
  ++evaluations_;
  std::vector<Residual> out;
  if (checks) checks->clear();
  if (bands) bands->clear();
  for (std::size_t k : ks) {
    const long i = rows[k];
    if (checks) {
      CaseCheck c;
      c.case_number = trials_[k].number;
      c.status = i < 0 ? "missing" : r.status[static_cast<std::size_t>(i)];
      const auto lv = r.q.find("depth_level");
      c.depth_level = i < 0 || lv == r.q.end() ? NAN : lv->second[static_cast<std::size_t>(i)];
      c.depth_departure = study::towfish_depth_departure(r, i);
      checks->push_back(c);
    }
    // An error is a mistake in the input (a parameter key, a value out of range), not a model failure.
    if (i >= 0 && r.status[static_cast<std::size_t>(i)] == "error")
      throw std::runtime_error("calibration case " + std::to_string(trials_[k].number) + " failed with an error: " +
                               r.reason[static_cast<std::size_t>(i)]);
    for (const Target& t : def_.targets) {
      const study::TrialsQuantity& q = *study::find_trials_quantity(t.quantity);  // (validated by the loader)
      Residual e;
      e.case_number = trials_[k].number;
      e.quantity = t.quantity;
      e.status = i < 0 ? "missing" : r.status[static_cast<std::size_t>(i)];
      e.trials = trials_[k].published.at(q.trials);
      // (NaN where the case has no value that counts: study::towsim_value)
      e.towsim = study::towsim_value(r, q, i) * q.scale;
      if (!std::isfinite(e.towsim))
        e.residual = def_.failed_residual;
      else
        e.residual = q.difference ? (e.towsim - e.trials) / t.sigma : (e.towsim / e.trials - 1.0) / t.sigma;
      out.push_back(e);
    }
    if (bands)
      for (const AcceptanceBand& b : def_.bands) {
        const study::TrialsQuantity& q = *study::find_trials_quantity(b.quantity);
        const double trials = trials_[k].published.at(q.trials), v = study::towsim_value(r, q, i) * q.scale;
        bands->push_back({trials_[k].number, b.quantity, q.difference ? v - trials : v / trials - 1.0, b.within});
      }
  }
  if (progress_) {
    std::cerr << "calibrate: evaluation " << evaluations_ << ":";
    for (std::size_t j = 0; j < x.size(); ++j) std::cerr << " " << def_.parameters[j].key << "=" << x[j];
    std::cerr << "  cost " << cost_of(out);
    if (bands && !bands->empty()) std::cerr << "  worst band violation " << worst_violation(*bands);
    std::cerr << "\n";
  }
  return out;
}

std::vector<double> parameter_ranges(const CalibrationDef& d) {
  std::vector<double> r;
  for (const Parameter& q : d.parameters) r.push_back(q.upper - q.lower);
  return r;
}

ParameterCovariance parameter_covariance(const Eigen::MatrixXd& J, const std::vector<double>& ranges, double cost) {
  const Eigen::Index m = J.rows(), p = J.cols();
  Eigen::VectorXd range(p);
  for (Eigen::Index j = 0; j < p; ++j) range(j) = ranges[static_cast<std::size_t>(j)];
  // The SVD of J over the parameters as scaled to [0, 1], whose columns are comparable, not of J^T J in
  // the parameters' own units: with a gain of range 1e-4 beside a mass of range 700 kg, J^T J's singular
  // values spread over 14 decades, and a cut relative to the largest dropped the mass's direction, giving
  // it a standard error of 5e-5 kg (towsim calibrate, 2026-12-25) instead of tens of kg.
  const Eigen::MatrixXd Ju = J * range.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ju, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  const double cut = 1e-8 * (sv.size() ? sv(0) : 0.0);
  const double s2 = m > p ? cost / static_cast<double>(m - p) : 1.0;
  Eigen::MatrixXd cov_u = Eigen::MatrixXd::Zero(p, p);
  std::vector<bool> identified(static_cast<std::size_t>(p), true);
  for (Eigen::Index k = 0; k < p; ++k) {
    const bool kept = k < sv.size() && sv(k) > cut;
    if (kept) cov_u += (s2 / (sv(k) * sv(k))) * V.col(k) * V.col(k).transpose();
    // A direction the residuals do not see leaves every parameter in it without a standard error (a
    // pseudo-inverse would give it none of the variance, as if it were known exactly).
    for (Eigen::Index j = 0; j < p && !kept; ++j)
      if (std::abs(V(j, k)) > 1e-6) identified[static_cast<std::size_t>(j)] = false;
  }
  ParameterCovariance c;
  c.std_error.assign(static_cast<std::size_t>(p), NAN);
  c.correlation = Eigen::MatrixXd::Constant(p, p, NAN);
  for (Eigen::Index j = 0; j < p; ++j)
    if (identified[static_cast<std::size_t>(j)] && cov_u(j, j) > 0)
      c.std_error[static_cast<std::size_t>(j)] = range(j) * std::sqrt(cov_u(j, j));
  for (Eigen::Index a = 0; a < p; ++a)
    for (Eigen::Index b = 0; b < p; ++b)
      if (std::isfinite(c.std_error[static_cast<std::size_t>(a)]) && std::isfinite(c.std_error[static_cast<std::size_t>(b)]))
        c.correlation(a, b) = cov_u(a, b) / std::sqrt(cov_u(a, a) * cov_u(b, b));
  return c;
}

Eigen::MatrixXd Calibrator::jacobian(const std::vector<double>& x, const std::vector<int>& cases, std::size_t m) {
  const std::size_t p = x.size();
  Eigen::MatrixXd J(m, p);
  for (std::size_t j = 0; j < p; ++j) {
    const Parameter& q = def_.parameters[j];
    const double h = def_.jacobian_step * (q.upper - q.lower);
    std::vector<double> lo = x, hi = x;
    hi[j] = std::min(q.upper, x[j] + h);
    lo[j] = std::max(q.lower, x[j] - h);
    const auto rh = evaluate(hi, cases), rl = evaluate(lo, cases);
    for (std::size_t i = 0; i < m; ++i) J(i, j) = (rh[i].residual - rl[i].residual) / (hi[j] - lo[j]);
  }
  return J;
}

FitResult Calibrator::fit(const std::vector<int>& cases, const std::vector<double>& start, int max_evaluations,
                          bool uncertainty) {
  const std::size_t p = def_.parameters.size();
  FitResult f;
  f.cases = cases;
  f.initial = start;
  const int evaluations_at_start = evaluations_;
  f.before = evaluate(start, cases);
  f.cost_before = cost_of(f.before);
  Objective o{this, &def_, &cases, nullptr, f.cost_before, start};
  std::vector<double> u(p), lb(p, 0.0), ub(p, 1.0), step(p);
  for (std::size_t j = 0; j < p; ++j) {
    const Parameter& q = def_.parameters[j];
    u[j] = (start[j] - q.lower) / (q.upper - q.lower);
    step[j] = std::max(0.05, std::min(0.25, std::min(u[j], 1.0 - u[j]) * 0.5));
  }
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(p));
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  nlopt_set_min_objective(opt, objective, &o);
  nlopt_set_xtol_rel(opt, def_.xtol_rel);
  nlopt_set_maxeval(opt, std::max(1, max_evaluations - 1));
  nlopt_set_initial_step(opt, step.data());
  double minf = 0;
  const nlopt_result res = nlopt_optimize(opt, u.data(), &minf);
  nlopt_destroy(opt);
  if (o.error) std::rethrow_exception(o.error);
  f.stop = stop_text(res);
  f.x = o.best_x;  // the best evaluated point (BOBYQA returns it too; this also covers a stop by error)
  f.after = evaluate(f.x, cases, &f.checks, def_.bands.empty() ? nullptr : &f.bands);
  if (!def_.bands.empty()) {
    if (worst_violation(f.bands, kBandSafety) <= 0.0) {
      f.band_stop = "the least-squares optimum keeps every case in its bands";
    } else if (fit_in_bands(cases, f.x, max_evaluations, f.band_stop)) {
      f.after = evaluate(f.x, cases, &f.checks, &f.bands);
    }
  }
  f.bands_met = def_.bands.empty() || worst_violation(f.bands) <= 0.0;
  f.cost = cost_of(f.after);
  f.at_bound.resize(p);
  for (std::size_t j = 0; j < p; ++j) {
    const Parameter& q = def_.parameters[j];
    const double tol = 1e-6 * (q.upper - q.lower);
    f.at_bound[j] = f.x[j] <= q.lower + tol || f.x[j] >= q.upper - tol;
  }
  f.std_error.assign(p, NAN);
  f.correlation = Eigen::MatrixXd::Constant(p, p, NAN);
  if (uncertainty) {
    const std::size_t m = f.after.size();
    const Eigen::MatrixXd J = jacobian(f.x, cases, m);
    const ParameterCovariance c = parameter_covariance(J, parameter_ranges(def_), f.cost);
    f.std_error = c.std_error;
    f.correlation = c.correlation;
  }
  f.evaluations = evaluations_ - evaluations_at_start;
  return f;
}

bool Calibrator::fit_in_bands(const std::vector<int>& cases, std::vector<double>& x, int max_evaluations,
                              std::string& stop) {
  const std::size_t p = def_.parameters.size(), m = cases.size() * def_.bands.size();
  Banded o{this, &def_, &cases, nullptr, {}, 0, {}, INFINITY, {}};
  std::vector<double> u(p), lb(p, 0.0), ub(p, 1.0), step(p), tol(m, 0.0);
  for (std::size_t j = 0; j < p; ++j) {
    const Parameter& q = def_.parameters[j];
    u[j] = (x[j] - q.lower) / (q.upper - q.lower);
    // From the optimum, small first moves: the bands are missed by a little where they are missed at all.
    step[j] = std::max(1e-3, std::min(0.02, std::min(u[j], 1.0 - u[j]) * 0.5));
  }
  nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, static_cast<unsigned>(p));
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  nlopt_set_min_objective(opt, banded_objective, &o);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(m), banded_constraints, &o, tol.data());
  nlopt_set_xtol_rel(opt, def_.xtol_rel);
  nlopt_set_maxeval(opt, std::max(1, max_evaluations));
  nlopt_set_initial_step(opt, step.data());
  double minf = 0;
  const nlopt_result res = nlopt_optimize(opt, u.data(), &minf);
  nlopt_destroy(opt);
  if (o.error) std::rethrow_exception(o.error);
  if (o.best_x.empty()) {
    stop = std::string("no point inside every band found by COBYLA, ") + stop_text(res) + ": the least-squares optimum is kept";
    return false;
  }
  x = o.best_x;
  stop = std::string("the least squares within the bands, by COBYLA from the least-squares optimum, ") + stop_text(res);
  return true;
}

std::vector<LeaveOneOut> Calibrator::leave_one_out(const std::vector<double>& x, int max_evaluations) {
  std::vector<LeaveOneOut> out;
  for (int c : fit_cases_) {
    std::vector<int> rest;
    for (int k : fit_cases_)
      if (k != c) rest.push_back(k);
    LeaveOneOut l;
    l.case_number = c;
    l.x = fit(rest, x, max_evaluations, false).x;
    l.predicted = evaluate(l.x, {c}, nullptr, def_.bands.empty() ? nullptr : &l.bands);
    out.push_back(l);
  }
  return out;
}

}  // namespace towsim::calibrate
