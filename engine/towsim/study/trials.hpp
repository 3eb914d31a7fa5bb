// The sea-trials comparison of the paper's Table 1 (Seto, Watt and Hopkin, "A Fully Interactive Dynamic
// Simulation of a Semi-Submersible Towing a Large Towfish"): for each case of a study over the trials
// inputs (towfish depth, scope, turn diameter, rpm set point), the trials value, towsim's prediction, their
// ratio (or difference, for angles) and SIMRMS's published figure, laid out as Tables 1a, 1b and 1c; then
// the mean absolute error of towsim and of SIMRMS per quantity over the published cases, which cases are
// power limited, and how far each towfish left its depth in the turns.
// Cases without published measurements show towsim's prediction alone.
#pragma once
#include <cmath>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "towsim/study/design.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/study_def.hpp"
#include "towsim/study/units.hpp"

namespace towsim::study {

struct TrialsCase {
  int number = 0;                          ///< the paper's case number
  double depth = 0, scope = 0, turn_diameter = 0, rpm = 0;  ///< inputs [m], [m], [m], [rpm]
  std::map<std::string, double> published;  ///< calibration columns (trials values, SIMRMS figures)
};

/// The inputs CSV (case,vdt_depth_m,scope_m,turn_dia_m,rpm_setpoint) joined with the calibration CSV's
/// published columns by case number. Throws std::runtime_error naming file and line.
std::vector<TrialsCase> read_trials(const std::string& inputs_csv, const std::string& calibration_csv);

/// One quantity of Tables 1a-c: a towsim summary quantity against a trials column. Magnitudes are compared
/// by ratio, angles by difference (the paper's convention); SIMRMS is published as a ratio to the trials
/// value or as its own value.
struct TrialsQuantity {
  const char* label;      ///< "1a engine rpm, level": table, then the quantity as the paper names it
  const char* quantity;   ///< towsim summary quantity (SI)
  const char* trials;     ///< calibration column of the trials value
  const char* simrms;     ///< calibration column of SIMRMS's figure
  bool simrms_is_ratio;   ///< SIMRMS published as ratio to trials
  bool difference;        ///< compare by difference (angles), else by ratio
  double scale;           ///< towsim SI value -> the table's unit
  const char* unit;       ///< the table's unit
  /// The trials-reproduction target (issue 8): every published case within this of the trials, relative
  /// for ratios, in the table's unit for differences; 0: none.
  double target = 0;
};

/// The twelve quantities of Tables 1a-c, in the paper's order.
const std::vector<TrialsQuantity>& trials_quantities();

/// The quantity of that name, nullptr if none.
const TrialsQuantity* find_trials_quantity(const std::string& name);

/// The SI units of a quantity (the tables show lb and deg).
std::string si_units(const TrialsQuantity& q);

/// A level value (the mean over the level window before the first turn), not a turn extreme.
bool is_level(const TrialsQuantity& q);

/// towsim's value (SI) of quantity q in study row i, NaN where there is none. A level value (stored only
/// when the level window was flown whole) stands even when the case failed later, in a turn; a turn extreme
/// needs a case that ended ok.
double towsim_value(const StudyResults& r, const TrialsQuantity& q, long i);

/// A tolerance of q as the tables print it: "5 %" (relative, for ratios) or "5 deg" (in the table's unit,
/// for differences).
std::string band_text(const TrialsQuantity& q, double v);

/// The row of a study's case table of each trials case, -1 where the table has no such case (as below).
std::vector<long> match_trials_rows(const StudyDef& s, const CaseTable& t, const std::vector<TrialsCase>& trials);

/// The study row of each trials case, -1 where the study has no such case. The study's factors must include
/// the towfish depth, the cable length, a turn diameter and the rpm set point; cases match by those values.
std::vector<long> match_trials_rows(const StudyResults& r, const std::vector<TrialsCase>& trials);

/// Section D of the paper: SIMRMS's towfish depth was within this fraction of the trials' in level flight
/// and in turns. Taken here as the threshold on towsim's towfish leaving its own level depth in the turns.
inline constexpr double kTowfishDepthAgreement = 0.023;

/// Whether a departure of `fraction` of the depth is beyond kTowfishDepthAgreement, judged at the 0.1 % that
/// the outputs print (so that "2.3 %" is never marked beyond 2.3 %).
inline bool beyond_depth_agreement(double fraction) {
  return std::round(1000.0 * fraction) > std::round(1000.0 * kTowfishDepthAgreement);
}

/// Study row i's largest departure of the towfish from its level depth in the turns,
/// max(depth_level - depth_turn_min, depth_turn_max - depth_level) [m]; NaN where a value is missing.
double towfish_depth_departure(const StudyResults& r, long i);

/// Tables 1a-c and the error summary. The study's factors must include the towfish depth, the cable length,
/// a turn diameter and the rpm set point; its cases are matched to the trials cases by those values.
void print_trials_tables(const StudyResults& r, const std::vector<TrialsCase>& trials, std::ostream& os);

/// The numbers of Tables 1a-c as CSV, one row per quantity and trials case, in the order of the tables:
/// quantity (towsim's), label, table (1a, 1b, 1c), compare (ratio or difference), units (`u`: SI as stored,
/// or the trials system), case (the paper's number), study_case (the study's case id; empty when not in
/// the study), status (the case's, or not_in_study), trials, towsim, simrms (SIMRMS's prediction as a
/// value, from the published ratio where the paper gives one), target (issue 8's per-case target, the
/// half width of its band: a fraction of the trials value for a ratio, in the row's units for a
/// difference; empty for a quantity without one). A cell without a value (withheld measurements, a failed
/// case, a case not in the study) is empty.
void write_trials_csv(const StudyResults& r, const std::vector<TrialsCase>& trials, UnitSystem u, std::ostream& os);

}  // namespace towsim::study
