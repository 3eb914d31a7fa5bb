#include "towsim/run/summary.hpp"

#include <cmath>
#include <limits>

namespace towsim {

const std::vector<Quantity>& summary_quantities() {
  static const std::vector<Quantity> q = {
      {"tension_top_level", "N"},   {"tension_top_turn_min", "N"}, {"tension_top_turn_max", "N"},
      {"tension_bottom_turn_max", "N"}, {"depth_level", "m"},      {"depth_turn_min", "m"},
      {"depth_turn_max", "m"},      {"speed_level", "m/s"},        {"speed_turn_min", "m/s"},
      {"roll_turn_max_abs", "rad"}, {"pitch_turn_max_abs", "rad"}, {"layback_level", "m"}};
  return q;
}

const std::vector<Quantity>& summary_channels() {
  static const std::vector<Quantity> c = {{"tension_top", "N"}, {"tension_bottom", "N"}, {"depth", "m"},
                                          {"roll", "rad"},      {"pitch", "rad"},        {"speed_through_water", "m/s"},
                                          {"layback", "m"}};
  return c;
}

CaseSummary summarize(const Model& m, const RunResult& r) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  CaseSummary s;
  if (r.status.code != RunStatus::Code::ok) {
    s.status = "diverged";
    s.reason = r.status.component + ": " + r.status.reason;
    s.failure_time = r.status.time;
  }
  const TimeHistory& h = r.history;
  const std::vector<double>& t = h.columns[0];
  const double t_turn = m.tow.kind == TowPointMotion::Kind::turn ? m.tow.turn_start : 0.0;
  // Index of the level-flight sample: the last sample at or before the turn start (the last sample for a
  // straight tow).
  std::size_t level = t.empty() ? 0 : t.size() - 1;
  if (m.tow.kind == TowPointMotion::Kind::turn)
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] <= t_turn + 1e-9) level = i;
  auto col = [&](const char* n) -> const std::vector<double>& { return h.columns[h.column(n)]; };
  auto at_level = [&](const char* n) { return t.empty() ? nan : col(n)[level]; };
  auto turn_reduce = [&](const char* n, int mode) {
    double v = nan;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < t_turn - 1e-9) continue;
      const double x = mode == 2 ? std::abs(col(n)[i]) : col(n)[i];
      if (std::isnan(v) || (mode == 0 ? x < v : x > v)) v = x;
    }
    return v;
  };
  s.values = {at_level("tension_top"),       turn_reduce("tension_top", 0), turn_reduce("tension_top", 1),
              turn_reduce("tension_bottom", 1), at_level("depth"),         turn_reduce("depth", 0),
              turn_reduce("depth", 1),       at_level("speed_through_water"), turn_reduce("speed_through_water", 0),
              turn_reduce("roll", 2),        turn_reduce("pitch", 2),       at_level("layback")};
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
