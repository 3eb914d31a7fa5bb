#include "towsim/study/trials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "towsim/io/csv_file.hpp"
#include "towsim/io/decimal.hpp"

namespace towsim::study {

namespace {

// A published figure of a case, NaN where the measurements file leaves it blank.
double published_or_nan(const TrialsCase& c, const std::string& column) {
  const auto it = c.published.find(column);
  return it == c.published.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

constexpr double kLbPerN = 1.0 / 4.4482216152605, kDegPerRad = 180.0 / 3.14159265358979323846;

// The trials data files: a header line, then rows of as many fields (io/csv_file.hpp: a regular file of at
// most kMaxTrialsFileBytes, blank and '#' lines skipped).
constexpr std::uintmax_t kMaxTrialsFileBytes = 1024 * 1024;

std::vector<std::vector<std::string>> read_csv(const std::string& path, std::vector<std::string>& header) {
  std::vector<std::vector<std::string>> rows;
  for (io::CsvLine& l : io::read_csv_file(path, kMaxTrialsFileBytes, "trials data file")) {
    if (header.empty()) {
      header = std::move(l.cells);
      continue;
    }
    if (l.cells.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(l.number) + ": " + std::to_string(l.cells.size()) +
                               " fields, the header has " + std::to_string(header.size()));
    rows.push_back(std::move(l.cells));
  }
  return rows;
}

double number(const std::string& path, const std::string& cell) {
  double v = 0.0;
  if (!io::parse_decimal(cell, v)) throw std::runtime_error(path + ": '" + cell + "' is not a number (a finite decimal one)");
  return v;
}

const TrialsQuantity kRows[] = {
    {"1a engine rpm, level", "rpm_level", "rpm_level_trials", "rpm_level_simrms_ratio", true, false, 1.0, "rpm", 0.015},
    {"1a engine rpm, turn max", "rpm_turn_max", "rpm_turnmax_trials", "rpm_turnmax_simrms_ratio", true, false, 1.0, "rpm"},
    {"1a RMV tow tension, level", "tension_top_level", "tension_level_trials_lb", "tension_level_simrms_ratio", true, false, kLbPerN, "lbf", 0.05},
    {"1a RMV tow tension, turn min", "tension_top_turn_min", "tension_turnmin_trials_lb", "tension_turnmin_simrms_ratio", true, false, kLbPerN, "lbf", 0.15},
    {"1b RMV depth, level", "rmv_depth_level", "rmv_depth_level_trials_m", "rmv_depth_level_simrms_ratio", true, false, 1.0, "m"},
    {"1b RMV depth, turn min", "rmv_depth_turn_min", "rmv_depth_turnmin_trials_m", "rmv_depth_turnmin_simrms_ratio", true, false, 1.0, "m"},
    {"1b RMV pitch, level", "rmv_pitch_level", "rmv_pitch_level_trials_deg", "rmv_pitch_level_simrms_deg", false, true, kDegPerRad, "deg"},
    {"1b RMV pitch, turn max", "rmv_pitch_turn_max", "rmv_pitch_turnmax_trials_deg", "rmv_pitch_turnmax_simrms_deg", false, true, kDegPerRad, "deg"},
    {"1c RMV roll, level", "rmv_roll_level", "rmv_roll_level_trials_deg", "rmv_roll_level_simrms_deg", false, true, kDegPerRad, "deg"},
    {"1c RMV roll, turn extreme", "rmv_roll_turn_extreme", "rmv_roll_turnext_trials_deg", "rmv_roll_turnext_simrms_deg", false, true, kDegPerRad, "deg", 5.0},
    {"1c towfish speed, level", "speed_level", "vdt_speed_level_trials_mps", "vdt_speed_level_simrms_ratio", true, false, 1.0, "m/s", 0.05},
    {"1c towfish speed, turn min", "speed_turn_min", "vdt_speed_turnmin_trials_mps", "vdt_speed_turnmin_simrms_ratio", true, false, 1.0, "m/s", 0.10},
};

std::size_t column_ending(const StudyResults& r, const std::vector<std::string>& names) {
  for (const std::string& n : names)
    for (std::size_t c = 0; c < r.keys.size(); ++c)
      if (r.keys[c] == n) return c;
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : " or ") + n;
  throw std::runtime_error("study " + r.name + " has no factor " + all + ": the trials tables match cases by them");
}


}  // namespace

bool is_level(const TrialsQuantity& q) { return std::string(q.quantity).find("_level") != std::string::npos; }

double towsim_value(const StudyResults& r, const TrialsQuantity& q, long i) {
  if (i < 0 || (r.status[i] != "ok" && !is_level(q)) || !r.q.count(q.quantity)) return NAN;
  return r.q.at(q.quantity)[i];
}

std::string band_text(const TrialsQuantity& q, double v) {
  char buf[48];
  if (q.difference) std::snprintf(buf, sizeof buf, "%.3g %s", v, q.unit);
  else std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * v);
  return buf;
}

std::string si_units(const TrialsQuantity& q) {
  const std::string u = q.unit;
  return u == "lbf" ? "N" : u == "deg" ? "rad" : u;
}

const TrialsQuantity* find_trials_quantity(const std::string& name) {
  for (const TrialsQuantity& q : kRows)
    if (name == q.quantity) return &q;
  return nullptr;
}

std::vector<long> match_trials_rows(const StudyDef& s, const CaseTable& t, const std::vector<TrialsCase>& trials) {
  StudyResults r;  // the case table seen as study results (factor columns only)
  r.name = s.name;
  r.keys = t.keys;
  r.factors.assign(t.keys.size(), std::vector<double>(t.rows.size()));
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    for (std::size_t c = 0; c < t.keys.size(); ++c) r.factors[c][i] = t.rows[i][c];
  r.case_id.assign(t.case_id.begin(), t.case_id.end());
  return match_trials_rows(r, trials);
}

const std::vector<TrialsQuantity>& trials_quantities() {
  static const std::vector<TrialsQuantity> all(std::begin(kRows), std::end(kRows));
  return all;
}

std::vector<long> match_trials_rows(const StudyResults& r, const std::vector<TrialsCase>& trials) {
  const std::size_t cd = column_ending(r, {"towfish.control.depth_setpoint_m"});
  const std::size_t cs = column_ending(r, {"cable.length_m"});
  const std::size_t ct = column_ending(r, {"vehicle.guidance.figure8.turn_diameter_m", "vehicle.guidance.turn.diameter_m"});
  const std::size_t cr = column_ending(r, {"vehicle.propulsion.governor.rpm_setpoint"});
  std::vector<long> row_of(trials.size(), -1);
  for (std::size_t k = 0; k < trials.size(); ++k)
    for (std::size_t i = 0; i < r.cases(); ++i)
      if (r.factors[cd][i] == trials[k].depth && r.factors[cs][i] == trials[k].scope &&
          r.factors[ct][i] == trials[k].turn_diameter && r.factors[cr][i] == trials[k].rpm)
        row_of[k] = static_cast<long>(i);
  if (std::all_of(row_of.begin(), row_of.end(), [](long i) { return i < 0; }))
    throw std::runtime_error("study " + r.name + " has none of the " + std::to_string(trials.size()) +
                             " trials cases: no case has the towfish depth, cable scope, turn diameter and rpm set "
                             "point of a row of the trials inputs (data/trials-table1-inputs.csv)");
  return row_of;
}

std::vector<TrialsCase> read_trials(const std::string& inputs_csv, const std::string& calibration_csv) {
  std::vector<std::string> hi, hc;
  const auto inputs = read_csv(inputs_csv, hi);
  const auto published = read_csv(calibration_csv, hc);
  if (hi != std::vector<std::string>{"case", "vdt_depth_m", "scope_m", "turn_dia_m", "rpm_setpoint"})
    throw std::runtime_error(inputs_csv + ": expected the header case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint");
  std::vector<TrialsCase> out;
  for (const auto& row : inputs) {
    TrialsCase c;
    const double id = number(inputs_csv, row[0]);
    if (!(id >= 1 && id <= 1e6 && id == std::floor(id)))
      throw std::runtime_error(inputs_csv + ": case '" + row[0] + "' is not a whole number from 1 to 1000000");
    c.number = static_cast<int>(id);
    c.depth = number(inputs_csv, row[1]);
    c.scope = number(inputs_csv, row[2]);
    c.turn_diameter = number(inputs_csv, row[3]);
    c.rpm = number(inputs_csv, row[4]);
    for (const auto& p : published)
      if (number(calibration_csv, p[0]) == static_cast<double>(c.number))
        for (std::size_t k = 5; k < hc.size(); ++k) c.published[hc[k]] = number(calibration_csv, p[k]);
    out.push_back(c);
  }
  return out;
}

namespace {

// "case 6 (lost_control)", "cases 6, 7 and 9 (lost_control)", "case 6 (lost_control), case 7 (diverged)".
std::string case_list(const std::vector<std::pair<int, std::string>>& cases) {
  const bool one_reason = std::all_of(cases.begin(), cases.end(), [&](const auto& c) { return c.second == cases[0].second; });
  std::string s;
  for (std::size_t j = 0; j < cases.size(); ++j) {
    const std::string sep = j == 0 ? "" : !one_reason ? ", " : j + 1 == cases.size() ? " and " : ", ";
    s += sep + (one_reason ? "" : "case ") + std::to_string(cases[j].first) + (one_reason ? "" : " (" + cases[j].second + ")");
  }
  return one_reason ? (cases.size() > 1 ? "cases " : "case ") + s + " (" + cases[0].second + ")" : s;
}


// One quantity of one table over the trials cases: each case's figures and the quantity's summary.
struct QuantityColumn {
  const TrialsQuantity* q = nullptr;
  std::vector<double> trial, towsim, cmp, simrms;  // per trials case; simrms as published (ratio, or deg)
  std::vector<bool> published;
  // SIMRMS's figures are over every published case in the study; towsim's error over those that have a
  // value, and a published case without one (it failed first) is a miss of the target, named.
  double err_t = 0, err_s = 0;
  int n = 0, n_t = 0, in_t = 0, in_s = 0;
  std::vector<std::pair<int, std::string>> missing;  // published cases without a towsim value, and why
};

QuantityColumn quantity_column(const StudyResults& r, const TrialsQuantity& q, const std::vector<TrialsCase>& trials,
                               const std::vector<long>& row_of) {
  QuantityColumn c;
  c.q = &q;
  const auto within = [&](double cmp) { return q.difference ? std::abs(cmp) <= q.target : std::abs(cmp - 1.0) <= q.target; };
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const long i = row_of[k];
    const double towsim = towsim_value(r, q, i) * q.scale;
    const auto tv = trials[k].published.find(q.trials);
    const bool published = tv != trials[k].published.end();
    const double trial = published ? tv->second : NAN, sv = published_or_nan(trials[k], q.simrms);
    const double simrms = q.simrms_is_ratio ? sv * trial : sv;
    c.published.push_back(published);
    c.trial.push_back(trial);
    c.towsim.push_back(towsim);
    c.cmp.push_back(q.difference ? towsim - trial : towsim / trial);
    c.simrms.push_back(sv);
    if (!published || i < 0) continue;  // a study of some of the cases is compared on those
    ++c.n;
    c.err_s += std::abs(simrms - trial);
    c.in_s += within(q.difference ? simrms - trial : simrms / trial);
    if (std::isnan(towsim)) {
      c.missing.emplace_back(trials[k].number, r.status[i]);
      continue;
    }
    c.err_t += std::abs(towsim - trial);
    ++c.n_t;
    c.in_t += within(c.cmp.back());
  }
  return c;
}

// A value in a cell of `width` at `decimals`; "-" for none; a value that rounds to zero shows no sign.
std::string cell(double v, int decimals, int width) {
  char b[64];
  if (std::isnan(v)) std::snprintf(b, sizeof b, "%*s", width, "-");
  else std::snprintf(b, sizeof b, "%*.*f", width, decimals, std::abs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
  return b;
}

std::string cell_text(const std::string& t, int width) {
  char b[64];
  std::snprintf(b, sizeof b, "%*s", width, t.c_str());
  return b;
}

int decimals_of(const TrialsQuantity& q) {
  const std::string u = q.unit;
  return u == "rpm" || u == "lbf" ? 0 : 2;
}

// The columns of a quantity: trials, towsim, ratio or difference, SIMRMS as published; 35 wide with its gap.
constexpr int kValueWidth = 8, kCompareWidth = 7;
constexpr int kGroupWidth = 3 + kValueWidth + 1 + kValueWidth + 1 + kCompareWidth + 1 + kValueWidth;
// The inputs: case, towfish depth, scope, turn diameter, rpm set point.
constexpr int kInputsWidth = 4 + 7 + 7 + 7 + 8;

}  // namespace

void print_trials_tables(const StudyResults& r, const std::vector<TrialsCase>& trials, std::ostream& os) {
  const std::vector<long> row_of = match_trials_rows(r, trials);
  char buf[1024];
  os << "Sea-trials comparison (Table 1 of Seto, Watt and Hopkin), study " << r.name << "\n"
     << "One row per trials case: its inputs, then for each quantity the trials value, towsim's, their ratio\n"
     << "(towsim / trials; for angles the difference towsim - trials) and SIMRMS's figure as published (its ratio\n"
     << "to the trials; for angles its value). '-': no value (a withheld case has towsim's prediction alone).\n";
  std::string targets;  // the summary of the targets, printed after the tables
  int mae_level = 0, mae_turn = 0, n_level = 0, n_turn = 0;  // quantities whose towsim MAE is below SIMRMS's
  bool any_missing = false;
  for (const char* table : {"1a", "1b", "1c"}) {
    std::vector<QuantityColumn> cols;
    for (const TrialsQuantity& q : kRows)
      if (std::string(q.label).substr(0, 2) == table) cols.push_back(quantity_column(r, q, trials, row_of));
    std::string head1(kInputsWidth, ' '), head2, head3;
    std::snprintf(buf, sizeof buf, "%4s %6s %6s %6s %7s", "case", "depth", "scope", "turn", "rpm set");
    head2 = buf;
    std::snprintf(buf, sizeof buf, "%4s %6s %6s %6s %7s", "", "[m]", "[m]", "[m]", "[rpm]");
    head3 = buf;
    for (const QuantityColumn& c : cols) {
      const std::string name = std::string(c.q->label).substr(3) + " [" + c.q->unit + "]";
      const int pad = std::max(0, kGroupWidth - 3 - static_cast<int>(name.size()));
      head1 += "   " + std::string(static_cast<std::size_t>(pad / 2), ' ') + name + std::string(static_cast<std::size_t>(pad - pad / 2), ' ');
      std::snprintf(buf, sizeof buf, "   %*s %*s %*s %*s", kValueWidth, "trials", kValueWidth, "towsim", kCompareWidth,
                    c.q->difference ? "diff" : "ratio", kValueWidth, c.q->simrms_is_ratio ? "SIMRMS r" : "SIMRMS");
      head2 += buf;
    }
    while (!head1.empty() && head1.back() == ' ') head1.pop_back();
    os << "\nTable " << table << "\n" << head1 << "\n" << head2 << "\n" << head3 << "\n";
    for (std::size_t k = 0; k < trials.size(); ++k) {
      const long i = row_of[k];
      std::snprintf(buf, sizeof buf, "%4d %6g %6g %6g %7g", trials[k].number, trials[k].depth, trials[k].scope,
                    trials[k].turn_diameter, trials[k].rpm);
      std::string line = buf;
      for (const QuantityColumn& c : cols) {
        const int d = decimals_of(*c.q);
        line += "   " + cell(c.trial[k], d, kValueWidth) + " " + cell(c.towsim[k], d, kValueWidth) + " " +
                cell(c.cmp[k], c.q->difference ? 2 : 3, kCompareWidth) + " " +
                cell(c.simrms[k], c.q->simrms_is_ratio ? 3 : 2, kValueWidth);
      }
      if (i < 0) line += "  (not in the study)";
      else if (r.status[i] != "ok") line += "  (" + r.status[i] + ")";
      os << line << "\n";
    }
    // The summary rows: towsim's MAE under its column, SIMRMS's under its; the targets' counts likewise.
    std::string mae = "mean absolute error" + std::string(kInputsWidth - 19, ' '), within = "within the target";
    within += std::string(kInputsWidth - within.size(), ' ');
    bool any_target = false;
    std::string notes;
    for (const QuantityColumn& c : cols) {
      mae += "   " + cell_text("", kValueWidth) + " " + cell(c.n_t ? c.err_t / c.n_t : NAN, 3, kValueWidth) + " " +
             cell_text("", kCompareWidth) + " " + cell(c.n ? c.err_s / c.n : NAN, 3, kValueWidth);
      if (c.q->target > 0) {
        any_target = true;
        within += "   " + cell_text(band_text(*c.q, c.q->target), kValueWidth) + " " +
                  cell_text(std::to_string(c.in_t) + " of " + std::to_string(c.n), kValueWidth) + " " +
                  cell_text("", kCompareWidth) + " " + cell_text(std::to_string(c.in_s) + " of " + std::to_string(c.n), kValueWidth);
      } else {
        within += "   " + std::string(static_cast<std::size_t>(kGroupWidth - 3), ' ');
      }
      const std::string label = std::string(c.q->label).substr(3);
      if (!c.missing.empty()) {
        std::snprintf(buf, sizeof buf, "  %s: towsim's error over %d of %d published cases, SIMRMS's over all %d; no towsim value in %s\n",
                      label.c_str(), c.n_t, c.n, c.n, case_list(c.missing).c_str());
        notes += buf;
      }
      any_missing = any_missing || !c.missing.empty();
      const bool level = is_level(*c.q);
      (level ? n_level : n_turn) += 1;
      // Below as printed (3 decimals): a difference the table cannot show does not count, nor an error over
      // fewer cases than SIMRMS's.
      if (c.n && c.n_t == c.n && std::round(1e3 * c.err_t / c.n) < std::round(1e3 * c.err_s / c.n))
        (level ? mae_level : mae_turn) += 1;
      if (c.q->target > 0) {
        const std::string without = c.missing.empty() ? "" : "; no towsim value in " + case_list(c.missing);
        std::snprintf(buf, sizeof buf, "\n  %-32s within %-8s towsim %d of %d, SIMRMS %d of %d%s", label.c_str(),
                      band_text(*c.q, c.q->target).c_str(), c.in_t, c.n, c.in_s, c.n, without.c_str());
        targets += buf;
      }
    }
    os << mae << "\n";
    if (any_target) {
      while (!within.empty() && within.back() == ' ') within.pop_back();
      os << within << "\n";
    }
    os << notes;
  }
  if (!targets.empty()) os << "\nTargets on the published cases (every case within the band):" << targets << "\n";
  os << "Mean absolute error below SIMRMS's: level " << mae_level << " of " << n_level << " quantities, turn " << mae_turn
     << " of " << n_turn << (any_missing ? " (a quantity with published cases that have no towsim value does not count)" : "")
     << "\n";
  // What the errors measure: some columns are held by a controller, others may be fitted to these cases.
  os << "  (level rpm, RMV pitch and RMV roll are held at their set points by the governor and the attitude loops:\n"
        "   their errors measure the set points against what the trials flew, not a prediction, but for the rpm of\n"
        "   a power-limited case (below), which is predicted; a calibrated base fits some quantities to these\n"
        "   same cases, which `towsim calibrate` names, with its leave-one-out)\n";
  os << "\nPower limited (largest fraction of the run with the rack saturated below the set point):";
  const auto pl = r.q.find("power_limited_fraction");
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const long i = row_of[k];
    // A case that failed later still tells whether the engine ran out of power before it failed.
    if (i < 0 || pl == r.q.end() || !std::isfinite(pl->second[i]))
      std::snprintf(buf, sizeof buf, " case %d - (%s)", trials[k].number, i < 0 ? "not in the study" : r.status[i].c_str());
    else
      std::snprintf(buf, sizeof buf, " case %d %.2f%s%s", trials[k].number, pl->second[i], pl->second[i] > 0 ? " LIMITED" : "",
                    r.status[i] != "ok" ? (" (then " + r.status[i] + ")").c_str() : "");
    os << (k ? ";" : "") << buf;
  }
  os << "\n";
  // Table 1 has no column for it; a towfish whose wing ran out of lift shows here.
  char agreement[16];
  std::snprintf(agreement, sizeof agreement, "%.1f %%", 100.0 * kTowfishDepthAgreement);
  os << "Towfish depth in the turns (largest departure from its level depth, m and %; the paper has SIMRMS within "
     << agreement << " of the trials):";
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const long i = row_of[k];
    const double d = towfish_depth_departure(r, i);
    if (!std::isfinite(d)) {
      std::snprintf(buf, sizeof buf, " case %d - (%s)", trials[k].number, i < 0 ? "not in the study" : r.status[i].c_str());
    } else {
      const double f = d / r.q.at("depth_level")[i];
      const std::string beyond = beyond_depth_agreement(f) ? std::string(" BEYOND ") + agreement : "";
      const std::string status = r.status[i] != "ok" ? " (" + r.status[i] + ")" : "";
      std::snprintf(buf, sizeof buf, " case %d %.1f (%.1f %%)%s%s", trials[k].number, d, 100.0 * f, beyond.c_str(),
                    status.c_str());
    }
    os << (k ? ";" : "") << buf;
  }
  os << "\n";
}

double towfish_depth_departure(const StudyResults& r, long i) {
  const auto lv = r.q.find("depth_level"), lo = r.q.find("depth_turn_min"), hi = r.q.find("depth_turn_max");
  if (i < 0 || lv == r.q.end() || lo == r.q.end() || hi == r.q.end()) return NAN;
  const auto k = static_cast<std::size_t>(i);
  // Depth is positive down: the turn's minimum is where the towfish rose most, its maximum where it sank most.
  const double level = lv->second[k], rise = level - lo->second[k], sink = hi->second[k] - level;
  return std::isfinite(rise) && std::isfinite(sink) && level > 0 ? std::max(rise, sink) : NAN;
}

void write_trials_csv(const StudyResults& r, const std::vector<TrialsCase>& trials, UnitSystem u, std::ostream& os) {
  const std::vector<long> row_of = match_trials_rows(r, trials);
  os << "quantity,label,table,compare,units,case,study_case,status,trials,towsim,simrms,target\n";
  for (const TrialsQuantity& q : kRows) {
    const DisplayUnit d = display(si_units(q), u);
    const std::string label = q.label;
    // The target's half width: a fraction for a ratio, in the row's units for a difference; empty: none.
    const std::string target = q.target <= 0 ? "" : q.difference ? csv_number(d.show(q.target / q.scale)) : csv_number(q.target);
    for (std::size_t k = 0; k < trials.size(); ++k) {
      const long i = row_of[k];
      const double towsim = towsim_value(r, q, i);
      double trial = NAN, simrms = NAN;
      if (const auto tv = trials[k].published.find(q.trials); tv != trials[k].published.end()) {
        const double sv = published_or_nan(trials[k], q.simrms);
        trial = tv->second / q.scale;  // the table's unit -> SI
        simrms = q.simrms_is_ratio ? sv * trial : sv / q.scale;
      }
      os << q.quantity << ",\"" << label.substr(3) << "\"," << label.substr(0, 2) << ","
         << (q.difference ? "difference" : "ratio") << "," << d.units << "," << trials[k].number << ","
         << (i < 0 ? "" : std::to_string(r.case_id[i])) << "," << (i < 0 ? "not_in_study" : r.status[i]) << ","
         << csv_number(d.show(trial)) << "," << csv_number(d.show(towsim)) << "," << csv_number(d.show(simrms)) << "," << target << "\n";
    }
  }
}

}  // namespace towsim::study
