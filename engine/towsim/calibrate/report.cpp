#include "towsim/calibrate/report.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace towsim::calibrate {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s : s + std::string(w - s.size(), ' '); }

// root[a][b]...[z] = value for the key a.b...z, creating the mappings on the way.
void put_nested(YAML::Node root, const std::string& key, const std::string& value) {
  YAML::Node cur = root;
  std::size_t from = 0;
  for (;;) {
    const auto dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (dot == std::string::npos) {
      cur[part] = value;
      return;
    }
    if (!cur[part]) cur[part] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[part];
    cur.reset(next);
    from = dot + 1;
  }
}

void print_residuals(std::ostream& os, const CalibrationDef& def, const FitResult& f) {
  os << "\nresiduals (towsim against trials; r in sigmas, before -> after)\n";
  os << pad("quantity", 24) << " case      trials  towsim before  towsim after   r before  r after  status\n";
  for (std::size_t i = 0; i < f.after.size(); ++i) {
    const Residual& b = f.before[i];
    const Residual& a = f.after[i];
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s %4d %11.3f %13.3f %13.3f %10.2f %8.2f  %s\n", pad(a.quantity, 24).c_str(),
                  a.case_number, a.trials, b.towsim, a.towsim, b.residual, a.residual, a.status.c_str());
    os << buf;
  }
  os << "\nmean |r| per target, before -> after:";
  for (const Target& t : def.targets)
    os << "  " << t.quantity << " " << fmt("%.2f", mean_abs_residual(f.before, t.quantity)) << " -> "
       << fmt("%.2f", mean_abs_residual(f.after, t.quantity));
  os << "\n";
}

// A band's width or a deviation as the tables print it (study::band_text).
std::string band_text(const std::string& quantity, double v) {
  return study::band_text(*study::find_trials_quantity(quantity), v);
}

void print_bands(std::ostream& os, const CalibrationDef& def, const FitResult& f) {
  if (def.bands.empty()) return;
  os << "\nacceptance bands, at the " << (f.fitted ? "fitted values: " + f.band_stop : std::string("initial values"))
     << "\n";
  for (const AcceptanceBand& b : def.bands) {
    int inside = 0, n = 0, tight = 0;
    double margin = INFINITY;
    std::string outside;
    for (const BandValue& v : f.bands) {
      if (v.quantity != b.quantity) continue;
      ++n;
      if (v.violation() <= 0.0) ++inside;
      else outside += " " + std::to_string(v.case_number) + (std::isfinite(v.deviation) ? " (" + band_text(b.quantity, v.deviation) + ")" : " (no value)");
      if (-v.violation() < margin) margin = -v.violation(), tight = v.case_number;
    }
    os << "  " << pad(b.quantity, 24) << " within " << band_text(b.quantity, b.within) << ": " << inside << " of " << n
       << " cases inside";
    if (n) os << "; least margin " << band_text(b.quantity, margin) << " (case " << tight << ")";
    if (!outside.empty()) os << "; outside:" << outside;
    os << "\n";
  }
}

void print_checks(std::ostream& os, const FitResult& f) {
  if (f.checks.empty()) return;
  os << "\nout of the fit, at the " << (f.fitted ? "fitted" : "initial") << " values: towfish depth in the turns (largest departure from its level depth;"
     << " the paper has SIMRMS within " << fmt("%.1f", 100.0 * study::kTowfishDepthAgreement) << " % of the trials)\n";
  std::vector<int> beyond;
  for (const CaseCheck& c : f.checks) {
    const double frac = c.depth_departure / c.depth_level;
    os << "  case " << c.case_number;
    if (std::isfinite(frac)) os << fmt(" %.2f m", c.depth_departure) << fmt(" (%.1f %%)", 100.0 * frac);
    else os << " -";
    os << "  " << c.status << "\n";
    if (study::beyond_depth_agreement(frac)) beyond.push_back(c.case_number);
  }
  if (!beyond.empty()) {
    os << "warning: the towfish left its depth by more than " << fmt("%.1f", 100.0 * study::kTowfishDepthAgreement)
       << " % in the turns of case";
    for (std::size_t k = 0; k < beyond.size(); ++k) os << (k ? ", " : (beyond.size() > 1 ? "s " : " ")) << beyond[k];
    os << ": its wing may be asked for more lift than it has (docs/calibration.md)\n";
  }
}

}  // namespace

double mean_abs_residual(const std::vector<Residual>& r, const std::string& quantity) {
  double s = 0;
  int n = 0;
  for (const auto& e : r)
    if (e.quantity == quantity) {
      s += std::abs(e.residual);
      ++n;
    }
  return n ? s / n : NAN;
}

void print_fit(std::ostream& os, const CalibrationDef& def, const FitResult& f) {
  os << "calibration " << def.name << ": " << def.parameters.size() << " parameters "
     << (f.fitted ? "fitted to " : "evaluated (not fitted) on ") << f.cases.size()
     << " trials cases (";
  for (std::size_t i = 0; i < f.cases.size(); ++i) os << (i ? ", " : "") << f.cases[i];
  os << "), " << f.after.size() << " residuals; " << f.evaluations << (f.evaluations == 1 ? " evaluation; " : " evaluations; ") << f.stop << "\n";
  os << "sum of squared residuals: " << fmt("%.4g", f.cost_before) << " -> " << fmt("%.4g", f.cost) << "\n\n";
  os << pad("parameter", 48) << "     initial      fitted   std error       lower       upper\n";
  for (std::size_t j = 0; j < def.parameters.size(); ++j) {
    const Parameter& q = def.parameters[j];
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s %11.5g %11.5g %11.3g %11.5g %11.5g%s\n", pad(q.key, 48).c_str(), f.initial[j], f.x[j],
                  f.std_error[j], q.lower, q.upper, f.at_bound[j] ? "  AT BOUND" : "");
    os << buf;
  }
  for (const FixedSetting& x : def.fixed) os << pad(x.key, 48) << " fixed at " << x.value << " (not fitted)\n";
  if (f.correlation.size() > 0 && def.parameters.size() > 1) {
    os << "\ncorrelation of the fitted parameters\n";
    for (std::size_t a = 0; a < def.parameters.size(); ++a) {
      os << pad(def.parameters[a].key, 48);
      for (std::size_t b = 0; b < def.parameters.size(); ++b)
        os << fmt(" %6.2f", f.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
      os << "\n";
    }
  }
  print_residuals(os, def, f);
  print_bands(os, def, f);
  print_checks(os, f);
}

void print_leave_one_out(std::ostream& os, const CalibrationDef& def, const FitResult& f,
                         const std::vector<LeaveOneOut>& loo) {
  os << "\nleave-one-out: each case refitted without it, then predicted (mean |r| of its targets, in sigmas)\n";
  os << pad("case left out", 14) << " in the fit  predicted";
  for (const Parameter& q : def.parameters) os << "  " << q.key;
  os << "\n";
  double in_sum = 0, out_sum = 0;
  for (const LeaveOneOut& l : loo) {
    double in = 0, out = 0;
    int n = 0;
    for (const auto& e : f.after)
      if (e.case_number == l.case_number) in += std::abs(e.residual), ++n;
    for (const auto& e : l.predicted) out += std::abs(e.residual);
    in /= n ? n : 1;
    out /= l.predicted.empty() ? 1 : static_cast<double>(l.predicted.size());
    in_sum += in;
    out_sum += out;
    os << pad(std::to_string(l.case_number), 14) << fmt(" %10.2f", in) << fmt(" %10.2f", out);
    for (double v : l.x) os << "  " << fmt("%.4g", v);
    os << "\n";
  }
  if (!loo.empty())
    os << pad("mean", 14) << fmt(" %10.2f", in_sum / loo.size()) << fmt(" %10.2f", out_sum / loo.size()) << "\n";
  if (def.bands.empty() || loo.empty()) return;
  // The bands' own over-fitting check: is a case that the fit did not see predicted inside them?
  int inside = 0;
  std::string outside;
  for (const LeaveOneOut& l : loo) {
    if (worst_violation(l.bands) <= 0.0) {
      ++inside;
      continue;
    }
    outside += "\n  case " + std::to_string(l.case_number) + ":";
    for (const BandValue& v : l.bands)
      if (v.violation() > 0.0)
        outside += " " + v.quantity + " " + (std::isfinite(v.deviation) ? band_text(v.quantity, v.deviation) : "no value");
  }
  os << "left-out cases predicted inside every band: " << inside << " of " << loo.size() << outside << "\n";
}

void write_calibration_file(const std::string& path, const CalibrationDef& def, const FitResult& f,
                            const std::string& command) {
  YAML::Node root(YAML::NodeType::Map);
  for (const FixedSetting& x : def.fixed) put_nested(root, x.key, x.value);
  for (std::size_t j = 0; j < def.parameters.size(); ++j)
    put_nested(root, def.parameters[j].key, fmt("%.6g", f.x[j]));  // (six significant digits: a fit held at a band's edge keeps it)
  YAML::Emitter e;
  e << root;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << "# Calibrated values, written by `" << command << "` (towsim " << TOWSIM_VERSION << ").\n"
        << "# Fitted by weighted least squares to trials cases";
    for (std::size_t i = 0; i < f.cases.size(); ++i) out << (i ? ", " : " ") << f.cases[i];
    out << " of " << def.measurements_csv << ";\n# sum of squared residuals " << fmt("%.4g", f.cost_before) << " -> "
        << fmt("%.4g", f.cost) << " over " << f.after.size() << " residuals (" << f.stop << ").\n";
    if (!def.bands.empty()) {
      out << "# Acceptance bands:";
      for (std::size_t k = 0; k < def.bands.size(); ++k)
        out << (k ? "," : "") << " " << def.bands[k].quantity << " within " << band_text(def.bands[k].quantity, def.bands[k].within);
      out << ";\n#   " << (f.bands_met ? "every case inside: " : "NOT every case inside: ") << f.band_stop << ".\n";
    }
    for (std::size_t j = 0; j < def.parameters.size(); ++j)
      out << "#   " << def.parameters[j].key << " = " << fmt("%.6g", f.x[j]) << " +- " << fmt("%.2g", f.std_error[j])
          << " (initial " << fmt("%.4g", f.initial[j]) << ", range " << fmt("%.4g", def.parameters[j].lower) << " to "
          << fmt("%.4g", def.parameters[j].upper) << (f.at_bound[j] ? ", AT BOUND" : "") << ")\n";
    for (const FixedSetting& x : def.fixed) out << "#   " << x.key << " = " << x.value << " (fixed, not fitted)\n";
    out << "# A configuration applies this file with `calibration: <this file>` (docs/calibration.md).\n"
        << e.c_str() << "\n";
    if (!out.flush()) throw std::runtime_error(path + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace towsim::calibrate
