#include "towsim/study/table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "towsim/model/number_text.hpp"
#include "towsim/study/sensitivity.hpp"

namespace towsim::study {

namespace {

// The shortest trailing part of each key path that no other key ends with ("depth_setpoint_m").
std::vector<std::string> short_keys(const std::vector<std::string>& keys) {
  auto tail = [](const std::string& key, std::size_t parts) {
    std::size_t at = key.size();
    for (std::size_t p = 0; p < parts && at != std::string::npos && at > 0; ++p) at = key.rfind('.', at - 1);
    return at == std::string::npos ? key : key.substr(at + 1);
  };
  std::vector<std::string> out;
  for (const auto& key : keys) {
    std::size_t parts = 1;
    while (true) {
      const std::string t = tail(key, parts);
      bool unique = true;
      for (const auto& other : keys)
        if (&other != &key && (other == t || (other.size() > t.size() &&
                                              other.compare(other.size() - t.size() - 1, t.size() + 1, "." + t) == 0)))
          unique = false;
      const bool index = !t.empty() && std::isdigit(static_cast<unsigned char>(t[0]));  // "tanks.0.fill", not "0.fill"
      if ((unique && !index) || t == key) {
        out.push_back(t);
        break;
      }
      ++parts;
    }
  }
  return out;
}

// Column labels of the quantities: the name, with "tension" shortened to "T".
std::string label(const std::string& quantity) {
  if (quantity.rfind("tension_", 0) == 0) return "T_" + quantity.substr(8);
  return quantity;
}

struct Column {
  std::string head, units;
  std::vector<std::string> cells;
  bool left = false;
};

void print_columns(const std::vector<Column>& cols, std::size_t rows, std::ostream& os) {
  std::vector<std::size_t> width;
  for (const Column& c : cols) {
    std::size_t w = std::max(c.head.size(), c.units.size());
    for (const auto& s : c.cells) w = std::max(w, s.size());
    width.push_back(w);
  }
  auto line = [&](auto cell) {
    std::string out;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::string s = cell(cols[k]);
      const std::string pad(width[k] - s.size(), ' ');
      out += (k ? "  " : "") + (cols[k].left ? s + pad : pad + s);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    os << out << "\n";
  };
  line([](const Column& c) { return c.head; });
  if (std::any_of(cols.begin(), cols.end(), [](const Column& c) { return !c.units.empty(); }))
    line([](const Column& c) { return c.units; });
  for (std::size_t i = 0; i < rows; ++i) line([i](const Column& c) { return c.cells[i]; });
}

std::vector<double> ok_values(const StudyResults& r, const std::vector<double>& v) {
  std::vector<double> x;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (r.status[i] == "ok" && std::isfinite(v[i])) x.push_back(v[i]);
  return x;
}

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

std::vector<std::string> table1_quantities(const StudyResults& r) {
  std::vector<std::string> q = {"tension_top_level", "tension_top_turn_min", "tension_top_turn_max",
                                "depth_level",       "depth_turn_min",       "depth_turn_max",       "speed_level",
                                "speed_turn_min",    "roll_turn_max_abs",    "pitch_turn_max_abs"};
  const auto rpm = r.q.find("rpm_level");
  if (rpm != r.q.end() && any_finite(rpm->second))
    q.insert(q.end(), {"rpm_level", "rmv_depth_level", "rmv_roll_turn_extreme", "power_limited_fraction"});
  // A study whose cases start from unstable trims says so (run/stability.hpp).
  const auto growth = r.q.find("unstable_growth_rate");
  if (growth != r.q.end() && std::any_of(growth->second.begin(), growth->second.end(), [](double g) { return g > 0.0; }))
    q.push_back("unstable_growth_rate");
  q.erase(std::remove_if(q.begin(), q.end(), [&](const std::string& n) { return r.q.count(n) == 0; }), q.end());
  return q;
}

std::vector<std::string> parse_quantities(const StudyResults& r, const std::string& list) {
  std::vector<std::string> out;
  if (list == "all") {
    for (const auto& [name, v] : r.q) out.push_back(name);
    return out;
  }
  std::stringstream ss(list);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto b = name.find_first_not_of(" \t"), e = name.find_last_not_of(" \t");
    name = b == std::string::npos ? std::string() : name.substr(b, e - b + 1);  // "a, b" as the docs' lists read
    (void)r.quantity(name);  // throws naming the quantities there are
    out.push_back(name);
  }
  if (out.empty()) throw QueryError("--quantities wants 'all' or a comma-separated list of quantities");
  return out;
}

void print_table(const StudyResults& r, const std::vector<std::string>& quantities, UnitSystem u, std::ostream& os) {
  const std::size_t n = r.cases();
  os << "Study " << r.name << " (" << r.design << ", " << n << " cases; units " << unit_system_name(u)
     << "): level flight and turn values\n";
  const std::vector<std::string> shorts = short_keys(r.keys);
  std::string legend;
  for (std::size_t c = 0; c < r.keys.size(); ++c)
    if (shorts[c] != r.keys[c]) legend += (legend.empty() ? "" : ", ") + shorts[c] + " = " + r.keys[c];
  if (!legend.empty()) os << "factors: " << legend << "\n";
  std::vector<Column> cols;
  Column id{"case", "", {}, false};
  for (long long c : r.case_id) id.cells.push_back(std::to_string(c));
  cols.push_back(id);
  for (std::size_t c = 0; c < r.keys.size(); ++c) {
    Column f{shorts[c], "[" + shown_units(r.key_units[c]) + "]", {}, false};
    for (double v : r.factors[c]) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%g", v);
      f.cells.push_back(buf);
    }
    cols.push_back(f);
  }
  cols.push_back({"status", "", r.status, true});
  for (const auto& name : quantities) {
    const DisplayUnit d = display(r.units.at(name), u);
    Column q{label(name), "[" + d.units + "]", {}, false};
    for (double v : r.q.at(name)) q.cells.push_back(format_quantity(name, d.show(v), d.decimals));
    cols.push_back(q);
  }
  print_columns(cols, n, os);
}

void print_table_csv(const StudyResults& r, const std::vector<std::string>& quantities, UnitSystem u,
                     std::ostream& os) {
  std::vector<DisplayUnit> shown;
  os << "case";
  for (const auto& k : r.keys) os << "," << k;
  os << ",status";
  for (const auto& name : quantities) {
    shown.push_back(display(r.units.at(name), u));
    os << "," << name << (shown.back().suffix().empty() ? "" : "_" + shown.back().suffix());
  }
  os << ",reason\n";
  for (std::size_t i = 0; i < r.cases(); ++i) {
    os << r.case_id[i];
    for (const auto& col : r.factors) os << "," << exact_number_text(col[i]);
    os << "," << r.status[i];
    for (std::size_t k = 0; k < quantities.size(); ++k) os << "," << exact_number_text(shown[k].show(r.q.at(quantities[k])[i]));
    std::string reason = r.reason[i];
    std::replace(reason.begin(), reason.end(), '"', '\'');
    os << ",\"" << reason << "\"\n";
  }
}

std::pair<double, double> wilson_interval(std::size_t k, std::size_t n) {
  if (n == 0) return {NAN, NAN};
  constexpr double z = 1.959963984540054;  // two-sided 95 %
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

// The statistics of one quantity over the successful cases, in the display units; n = 0 when it has none.
struct QuantityStatistics {
  std::string units;
  std::size_t n = 0;
  double mean = NAN, sd = NAN, p5 = NAN, p50 = NAN, p95 = NAN, min = NAN, max = NAN;
};

QuantityStatistics statistics_of(const StudyResults& r, const std::string& name, UnitSystem u) {
  const DisplayUnit d = display(r.units.at(name), u);
  QuantityStatistics st;
  st.units = d.units;
  std::vector<double> x = ok_values(r, r.q.at(name));
  st.n = x.size();
  if (x.empty()) return st;
  for (double& a : x) a = d.show(a);
  double mean = 0.0, ss = 0.0;
  for (double a : x) mean += a / static_cast<double>(x.size());
  for (double a : x) ss += (a - mean) * (a - mean);
  st.mean = mean;
  st.sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : NAN;
  st.p5 = percentile(x, 5);
  st.p50 = percentile(x, 50);
  st.p95 = percentile(x, 95);
  st.min = *std::min_element(x.begin(), x.end());
  st.max = *std::max_element(x.begin(), x.end());
  if (st.min == st.max) st.sd = x.size() > 1 ? 0.0 : NAN;  // equal values: no rounding residue of the mean
  if (st.min == st.max) st.mean = st.min;
  return st;
}

// The cases that ended other than ok: they have no values for the statistics.
std::size_t failed_cases(const StudyResults& r) {
  return static_cast<std::size_t>(std::count_if(r.status.begin(), r.status.end(), [](const std::string& s) { return s != "ok"; }));
}

// P(quantity > threshold) over the successful cases, with its Wilson interval; and over all cases, the
// range the failed ones (no value) leave it in: none of them above, or all.
struct Exceedance {
  std::size_t above = 0, n = 0, failed = 0;
  double p = NAN, lo = NAN, hi = NAN, all_min = NAN, all_max = NAN;
};

Exceedance exceedance_of(const StudyResults& r, const Threshold& th, UnitSystem u) {
  const std::vector<double> x = ok_values(r, r.quantity(th.quantity));
  const DisplayUnit d = display(r.units.at(th.quantity), u);
  Exceedance e;
  e.n = x.size();
  e.above = static_cast<std::size_t>(std::count_if(x.begin(), x.end(), [&](double a) { return d.show(a) > th.value; }));
  e.p = x.empty() ? NAN : double(e.above) / double(x.size());
  std::tie(e.lo, e.hi) = wilson_interval(e.above, e.n);
  e.failed = failed_cases(r);
  const double all = static_cast<double>(r.cases());
  e.all_min = double(e.above) / all;
  e.all_max = double(e.above + e.failed) / all;
  return e;
}

// A threshold on a quantity no successful case has is a mistake of the query, unless no case succeeded:
// then every P is unknown, and the output says so (exceedance_of's range over all cases is 0 to 1).
void check_thresholds(const StudyResults& r, const std::vector<Threshold>& thresholds) {
  const bool any_ok = failed_cases(r) < r.cases();
  for (const Threshold& th : thresholds)
    if (ok_values(r, r.quantity(th.quantity)).empty() && any_ok)
      throw QueryError("--exceed " + th.quantity + ": no successful case has a value of it (a quantity of a part "
                       "this study's model lacks, or of a turn it never flew)");
}

}  // namespace

void print_statistics(const StudyResults& r, const std::vector<Threshold>& thresholds, UnitSystem u,
                      std::ostream& os) {
  check_thresholds(r, thresholds);
  std::size_t ok = 0;
  for (const auto& s : r.status) ok += s == "ok";
  os << "Statistics of study " << r.name << " (" << r.design << ") over the " << ok << " successful of " << r.cases()
     << " cases; units " << unit_system_name(u) << "\n";
  std::vector<Column> cols{{"quantity", "", {}, true}, {"units", "", {}, true}, {"n", "", {}, false},
                           {"mean", "", {}, false},   {"sd", "", {}, false},   {"p5", "", {}, false},
                           {"p50", "", {}, false},    {"p95", "", {}, false},  {"min", "", {}, false},
                           {"max", "", {}, false}};
  std::size_t rows = 0;
  for (const auto& entry : r.q) {
    const std::string& name = entry.first;
    const QuantityStatistics st = statistics_of(r, name, u);
    if (st.n == 0) continue;
    const int dec = display(r.units.at(name), u).decimals + 1;
    const auto f = [&](double v) { return format_quantity(name, v, dec); };
    const std::vector<std::string> cells = {name,      st.units,  std::to_string(st.n), f(st.mean), f(st.sd),
                                            f(st.p5),  f(st.p50), f(st.p95),            f(st.min),  f(st.max)};
    for (std::size_t k = 0; k < cols.size(); ++k) cols[k].cells.push_back(cells[k]);
    ++rows;
  }
  print_columns(cols, rows, os);
  if (ok == 0) os << "no case ended ok: nothing to take statistics of (towsim table lists the cases' statuses)\n";
  for (const Threshold& th : thresholds) {
    const Exceedance e = exceedance_of(r, th, u);
    char buf[640];
    if (e.n == 0) {
      std::snprintf(buf, sizeof buf, "P(%s > %g %s) unknown: none of the %zu cases ended ok, so over all it is between 0 and 1\n",
                    th.quantity.c_str(), th.value, display(r.units.at(th.quantity), u).units.c_str(), r.cases());
      os << buf;
      continue;
    }
    std::snprintf(buf, sizeof buf, "P(%s > %g %s) = %.4f (%zu of %zu cases; 95 %% interval [%.4f, %.4f])",
                  th.quantity.c_str(), th.value, display(r.units.at(th.quantity), u).units.c_str(), e.p, e.above, e.n,
                  e.lo, e.hi);
    os << buf;
    // A risk over the successful cases alone reads too well when many failed: say what they leave open.
    if (e.failed > 0) {
      std::snprintf(buf, sizeof buf, "; %zu of %zu cases failed and are not counted: over all %zu, between %.4f (none of "
                    "them above) and %.4f (all)", e.failed, r.cases(), r.cases(), e.all_min, e.all_max);
      os << buf;
    }
    os << "\n";
  }
}

void print_statistics_csv(const StudyResults& r, const std::vector<Threshold>& thresholds, UnitSystem u,
                          std::ostream& os) {
  check_thresholds(r, thresholds);
  os << "quantity,units,n,mean,sd,p5,p50,p95,min,max,threshold,p_exceed,above,p_exceed_low95,p_exceed_high95,failed,"
        "p_exceed_all_min,p_exceed_all_max\n";
  const std::string failed = std::to_string(failed_cases(r));
  for (const auto& entry : r.q) {
    const std::string& name = entry.first;
    const QuantityStatistics st = statistics_of(r, name, u);
    if (st.n == 0) {  // (no case ended ok: a threshold's row says that over all cases P is anywhere in [0, 1])
      for (const Threshold& th : thresholds)
        if (th.quantity == name) {
          const Exceedance e = exceedance_of(r, th, u);
          os << name << "," << st.units << ",0,,,,,,,," << csv_number(th.value) << ",,0,,," << failed << ","
             << csv_number(e.all_min) << "," << csv_number(e.all_max) << "\n";
        }
      continue;
    }
    const std::string head = name + "," + st.units + "," + std::to_string(st.n) + "," + csv_number(st.mean) + "," +
                             csv_number(st.sd) + "," + csv_number(st.p5) + "," + csv_number(st.p50) + "," +
                             csv_number(st.p95) + "," + csv_number(st.min) + "," + csv_number(st.max);
    bool any = false;
    for (const Threshold& th : thresholds) {
      if (th.quantity != name) continue;
      const Exceedance e = exceedance_of(r, th, u);
      os << head << "," << csv_number(th.value) << "," << csv_number(e.p) << "," << e.above << "," << csv_number(e.lo)
         << "," << csv_number(e.hi) << "," << failed << "," << csv_number(e.all_min) << "," << csv_number(e.all_max) << "\n";
      any = true;
    }
    if (!any) os << head << ",,,,,," << failed << ",,\n";
  }
}

}  // namespace towsim::study
