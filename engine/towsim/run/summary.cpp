#include "towsim/run/summary.hpp"

#include <cmath>
#include <limits>

#include "towsim/model/number_text.hpp"

namespace towsim {

const std::vector<Quantity>& summary_quantities() {
  static const std::vector<Quantity> q = {
      {"tension_top_level", "N"},   {"tension_top_turn_min", "N"}, {"tension_top_turn_max", "N"},
      {"tension_bottom_turn_max", "N"}, {"depth_level", "m"},      {"depth_turn_min", "m"},
      {"depth_turn_max", "m"},      {"speed_level", "m/s"},        {"speed_turn_min", "m/s"},
      {"roll_turn_max_abs", "rad"}, {"pitch_turn_max_abs", "rad"}, {"layback_level", "m"},
      {"rpm_level", "rpm"},         {"rpm_turn_max", "rpm"},       {"rmv_depth_level", "m"},
      {"rmv_depth_turn_min", "m"},  {"rmv_pitch_level", "rad"},    {"rmv_pitch_turn_max", "rad"},
      {"rmv_roll_level", "rad"},    {"rmv_roll_turn_extreme", "rad"}, {"power_limited_fraction", "1"},
      {"rmv_speed_level", "m/s"},
      // The integrator's step statistics (StepStats, integrate/ode.hpp).
      {"steps_accepted", "1"},      {"steps_rejected", "1"},       {"newton_failures", "1"},
      {"step_min", "s"},            {"step_max", "s"},
      // The initial state's largest growth rate, 0 when no unstable mode was found (run/stability.hpp).
      {"unstable_growth_rate", "1/s"}};
  return q;
}

const std::vector<Quantity>& summary_channels() {
  static const std::vector<Quantity> c = {{"tension_top", "N"}, {"tension_bottom", "N"}, {"depth", "m"},
                                          {"roll", "rad"},      {"pitch", "rad"},        {"speed_through_water", "m/s"},
                                          {"layback", "m"},     {"rmv_engine_rpm", "rpm"}, {"rmv_depth", "m"},
                                          {"rmv_pitch", "rad"}, {"rmv_roll", "rad"},     {"rmv_speed", "m/s"},
                                          {"rmv_power", "W"},   {"rmv_power_limited", "1"}, {"phase", "1"},
                                          {"tension_link_min", "N"}};
  return c;
}

double configured_turn_start(const Model& m) {
  if (m.top.type == CableEnd::Type::vehicle) return m.top.vehicle.guidance.turn ? m.top.vehicle.guidance.turn_start : -1.0;
  return m.tow.kind == TowPointMotion::Kind::turn ? m.tow.turn_start : -1.0;
}

std::string turn_after_end(const Model& m) {
  const double start = configured_turn_start(m);
  if (start < m.sim.duration) return "";  // (none: -1)
  const std::string key = m.top.type == CableEnd::Type::vehicle ? "vehicle.guidance.turn.start_s" : "tow_point.turn.start_s";
  return "the turn begins at " + exact_number_text(start) + " s (" + key + "), not before the run's end at " +
         exact_number_text(m.sim.duration) + " s (simulation.duration_s): the run flies straight and has no turn values";
}

CaseSummary summarize(const Model& m, const RunResult& r) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  CaseSummary s;
  if (r.status.code != RunStatus::Code::ok) {
    s.status = r.status.name();
    s.reason = r.status.component + ": " + r.status.reason;
    s.failure_time = r.status.time;
  }
  const TimeHistory& h = r.history;
  const std::vector<double>& t = h.columns[0];
  const bool vehicle = m.top.type == CableEnd::Type::vehicle;
  const std::vector<double> absent(t.size(), nan);  // a channel of a part this model lacks
  auto col = [&](const char* n) -> const std::vector<double>& {
    const int k = h.column(n);
    return k < 0 ? absent : h.columns[k];
  };
  // Windows from the samples' phases: level flight over the level window before the first turn (the end
  // of the run without one; none for a run that failed before its first turn), the turn over the turn and
  // transition samples from the first turn on (none in a run that never turned: its turn values are NaN; the
  // whole run's extremes are the channels' extrema).
  const std::vector<double>& phase = col("phase");
  std::size_t first_turn = t.size();
  for (std::size_t i = 0; i < t.size() && first_turn == t.size(); ++i)
    if (phase[i] == static_cast<double>(Phase::turn)) first_turn = i;
  const bool turned = first_turn < t.size();
  const double t_ref = turned ? t[first_turn] : t.empty() ? 0.0 : t.back();
  std::vector<std::size_t> level, turn;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i < first_turn && phase[i] == static_cast<double>(Phase::level) && t[i] >= t_ref - m.phases.level_window - 1e-9)
      level.push_back(i);
    if (turned && i >= first_turn && phase[i] != static_cast<double>(Phase::level)) turn.push_back(i);
  }
  if (!turned && r.status.code != RunStatus::Code::ok) level.clear();
  auto at_level = [&](const char* n) {
    double sum = 0.0;
    for (std::size_t i : level) sum += col(n)[i];
    return level.empty() ? nan : sum / static_cast<double>(level.size());
  };
  auto turn_reduce = [&](const char* n, int mode) {
    double v = nan;
    for (std::size_t i : turn) {
      const double x = mode == 2 ? std::abs(col(n)[i]) : col(n)[i];
      if (std::isnan(v) || (mode == 0 ? x < v : x > v)) v = x;
    }
    return v;
  };
  s.values = {at_level("tension_top"),       turn_reduce("tension_top", 0), turn_reduce("tension_top", 1),
              turn_reduce("tension_bottom", 1), at_level("depth"),         turn_reduce("depth", 0),
              turn_reduce("depth", 1),       at_level("speed_through_water"), turn_reduce("speed_through_water", 0),
              turn_reduce("roll", 2),        turn_reduce("pitch", 2),       at_level("layback")};
  // Signed extreme: the value of largest magnitude in the turn.
  auto turn_extreme = [&](const char* n) {
    double v = nan;
    for (std::size_t i : turn)
      if (std::isnan(v) || std::abs(col(n)[i]) > std::abs(v)) v = col(n)[i];
    return v;
  };
  double limited = 0.0;
  if (vehicle)
    for (double f : col("rmv_power_limited")) limited += f;
  s.values.insert(s.values.end(),
                  {at_level("rmv_engine_rpm"), turn_reduce("rmv_engine_rpm", 1), at_level("rmv_depth"),
                   turn_reduce("rmv_depth", 0), at_level("rmv_pitch"), turn_reduce("rmv_pitch", 1),
                   at_level("rmv_roll"), turn_extreme("rmv_roll"),
                   vehicle && !t.empty() ? limited / static_cast<double>(t.size()) : nan, at_level("rmv_speed")});
  const StepStats& st = r.stats;
  s.values.insert(s.values.end(), {static_cast<double>(st.accepted), static_cast<double>(st.rejected),
                                   static_cast<double>(st.newton_failures), st.accepted ? st.min_step : nan,
                                   st.accepted ? st.max_step : nan,
                                   r.stability.growth_rate()});
  for (const Quantity& c : summary_channels()) {
    const std::vector<double>& v = col(c.name.c_str());
    double lo = nan, hi = nan, tlo = nan, thi = nan;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::isnan(lo) || v[i] < lo) {
        lo = v[i];
        tlo = t[i];
      }
      if (std::isnan(hi) || v[i] > hi) {
        hi = v[i];
        thi = t[i];
      }
    }
    s.extrema.insert(s.extrema.end(), {lo, tlo, hi, thi});
  }
  return s;
}

}  // namespace towsim
