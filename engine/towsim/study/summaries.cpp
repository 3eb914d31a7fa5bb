#include "towsim/study/summaries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "towsim/io/h5_file.hpp"
#include "towsim/run/summary.hpp"

namespace towsim::study {

namespace {
constexpr double kNewtonToLb = 1.0 / 4.4482216152605, kRadToDeg = 180.0 / 3.14159265358979323846;

std::size_t column_of(const StudyResults& r, const std::string& key) {
  for (std::size_t c = 0; c < r.keys.size(); ++c)
    if (r.keys[c] == key) return c;
  std::string all;
  for (const auto& k : r.keys) all += " " + k;
  throw std::runtime_error("no factor '" + key + "' in this study (factors:" + all + ")");
}

const std::vector<double>& quantity(const StudyResults& r, const std::string& z) {
  auto it = r.q.find(z);
  if (it == r.q.end()) {
    std::string all;
    for (const auto& [k, v] : r.q) all += " " + k;
    throw std::runtime_error("no quantity '" + z + "' (quantities:" + all + ")");
  }
  return it->second;
}
}  // namespace

StudyResults read_study_results(const std::string& path) {
  const io::H5File f = io::H5File::open_read(path);
  StudyResults r;
  r.name = f.attr_string("/", "study");
  r.design = f.attr_string("/", "design");
  r.design_factors = static_cast<std::size_t>(f.attr_int("/", "design_factors"));
  r.keys = f.read_strings("/factor_keys");
  r.case_id = f.read_ints("/case");
  for (const auto& k : r.keys) r.factors.push_back(f.read_doubles("/factors/" + k));
  r.status = f.read_strings("/results/status");
  r.reason = f.read_strings("/results/reason");
  r.role = f.read_strings("/role");
  for (const auto& qd : summary_quantities()) {
    if (!f.exists("/results/" + qd.name)) continue;  // a study file of an earlier version
    r.q[qd.name] = f.read_doubles("/results/" + qd.name);
    r.units[qd.name] = qd.units;
  }
  return r;
}

void print_table(const StudyResults& r, bool csv, std::ostream& os) {
  const auto& Tl = r.q.at("tension_top_level");
  const auto& Tmin = r.q.at("tension_top_turn_min");
  const auto& Tmax = r.q.at("tension_top_turn_max");
  const auto& zl = r.q.at("depth_level");
  const auto& vl = r.q.at("speed_level");
  const auto& vmin = r.q.at("speed_turn_min");
  const auto& roll = r.q.at("roll_turn_max_abs");
  const auto& pitch = r.q.at("pitch_turn_max_abs");
  // Tow vehicle quantities (NaN for a prescribed tow point, or a study file written before the vehicle).
  const std::vector<double> none(r.cases(), std::numeric_limits<double>::quiet_NaN());
  auto q = [&](const char* n) -> const std::vector<double>& {
    const auto it = r.q.find(n);
    return it == r.q.end() ? none : it->second;
  };
  const auto &rpm_l = q("rpm_level"), &rpm_t = q("rpm_turn_max"), &rz_l = q("rmv_depth_level"),
             &rz_t = q("rmv_depth_turn_min"), &rp_l = q("rmv_pitch_level"), &rp_t = q("rmv_pitch_turn_max"),
             &rr_l = q("rmv_roll_level"), &rr_t = q("rmv_roll_turn_extreme"), &plim = q("power_limited_fraction");
  bool vehicle = false;
  for (double v : rpm_l) vehicle = vehicle || std::isfinite(v);
  char buf[512];
  if (csv) {
    os << "case";
    for (const auto& k : r.keys) os << "," << k;
    os << ",status,tension_level_N,tension_turnmin_N,tension_turnmax_N,tension_level_lb,tension_turnmin_lb,"
          "vdt_depth_level_m,vdt_speed_level_mps,vdt_speed_turnmin_mps,vdt_roll_turnmax_deg,vdt_pitch_turnmax_deg,"
          "rpm_level,rpm_turnmax,rmv_depth_level_m,rmv_depth_turnmin_m,rmv_pitch_level_deg,rmv_pitch_turnmax_deg,"
          "rmv_roll_level_deg,rmv_roll_turnext_deg,power_limited_fraction\n";
    for (std::size_t i = 0; i < r.cases(); ++i) {
      os << r.case_id[i];
      for (const auto& col : r.factors) {
        std::snprintf(buf, sizeof buf, ",%.17g", col[i]);
        os << buf;
      }
      std::snprintf(buf, sizeof buf, ",%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                    r.status[i].c_str(), Tl[i], Tmin[i], Tmax[i], Tl[i] * kNewtonToLb, Tmin[i] * kNewtonToLb, zl[i],
                    vl[i], vmin[i], roll[i] * kRadToDeg, pitch[i] * kRadToDeg);
      os << buf;
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", rpm_l[i], rpm_t[i],
                    rz_l[i], rz_t[i], rp_l[i] * kRadToDeg, rp_t[i] * kRadToDeg, rr_l[i] * kRadToDeg,
                    rr_t[i] * kRadToDeg, plim[i]);
      os << buf;
    }
    return;
  }
  os << "Study " << r.name << " (" << r.design << ", " << r.cases() << " cases): level flight and turn values\n";
  os << "  case";
  for (const auto& k : r.keys) os << "  " << k;
  os << "\n        status    T level [lb]  T turn min [lb]  T turn max [lb]  VDT depth [m]  VDT speed [m/s]"
        "  speed turn min  roll max [deg]  pitch max [deg]\n";
  if (vehicle)
    os << "        RMV: rpm level  rpm turn max  depth level [m]  depth turn min [m]  pitch level [deg]"
          "  pitch turn max [deg]  roll level [deg]  roll turn ext [deg]  power limited [%]\n";
  for (std::size_t i = 0; i < r.cases(); ++i) {
    std::snprintf(buf, sizeof buf, "%6lld", r.case_id[i]);
    os << buf;
    for (const auto& col : r.factors) {
      std::snprintf(buf, sizeof buf, "  %g", col[i]);
      os << buf;
    }
    std::snprintf(buf, sizeof buf, "\n        %-8s  %12.0f  %15.0f  %15.0f  %13.2f  %15.2f  %14.2f  %14.2f  %15.2f\n",
                  r.status[i].c_str(), Tl[i] * kNewtonToLb, Tmin[i] * kNewtonToLb, Tmax[i] * kNewtonToLb, zl[i], vl[i],
                  vmin[i], roll[i] * kRadToDeg, pitch[i] * kRadToDeg);
    os << buf;
    if (vehicle) {
      std::snprintf(buf, sizeof buf, "             %9.0f  %12.0f  %15.2f  %18.2f  %17.2f  %20.2f  %16.2f  %19.2f  %17.0f\n",
                    rpm_l[i], rpm_t[i], rz_l[i], rz_t[i], rp_l[i] * kRadToDeg, rp_t[i] * kRadToDeg,
                    rr_l[i] * kRadToDeg, rr_t[i] * kRadToDeg, 100.0 * plim[i]);
      os << buf;
    }
    if (r.status[i] != "ok") os << "        reason: " << r.reason[i] << "\n";
  }
}

void print_statistics(const StudyResults& r, const std::vector<std::pair<std::string, double>>& thresholds,
                      std::ostream& os) {
  std::size_t ok = 0;
  for (const auto& s : r.status) ok += s == "ok";
  os << "Statistics over " << ok << " successful of " << r.cases() << " cases\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-26s %-5s %12s %12s %12s %12s %12s %12s\n", "quantity", "units", "mean", "p5", "p50",
                "p95", "min", "max");
  os << buf;
  for (const auto& [name, v] : r.q) {
    std::vector<double> x;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (r.status[i] == "ok" && std::isfinite(v[i])) x.push_back(v[i]);
    if (x.empty()) continue;
    double mean = 0.0;
    for (double a : x) mean += a / static_cast<double>(x.size());
    std::snprintf(buf, sizeof buf, "%-26s %-5s %12.5g %12.5g %12.5g %12.5g %12.5g %12.5g\n", name.c_str(),
                  r.units.at(name).c_str(), mean, percentile(x, 5), percentile(x, 50), percentile(x, 95),
                  *std::min_element(x.begin(), x.end()), *std::max_element(x.begin(), x.end()));
    os << buf;
  }
  for (const auto& [name, th] : thresholds) {
    const auto& v = quantity(r, name);
    std::vector<double> x;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (r.status[i] == "ok" && std::isfinite(v[i])) x.push_back(v[i]);
    std::snprintf(buf, sizeof buf, "P(%s > %g %s) = %.4f\n", name.c_str(), th, r.units.at(name).c_str(),
                  x.empty() ? NAN : exceedance(x, th));
    os << buf;
  }
}

Envelope envelope(const StudyResults& r, const std::string& x, const std::string& y, const std::string& z,
                  const std::string& reduce) {
  if (reduce != "max" && reduce != "min") throw std::runtime_error("--reduce must be max or min");
  Envelope e{x, y, z, reduce, {}, {}, {}, {}};
  const auto& X = r.factors[column_of(r, x)];
  const auto& Y = r.factors[column_of(r, y)];
  const auto& Z = quantity(r, z);
  e.xs = X;
  e.ys = Y;
  for (auto* v : {&e.xs, &e.ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  e.value.assign(e.ys.size(), std::vector<double>(e.xs.size(), NAN));
  e.state.assign(e.ys.size(), std::vector<std::string>(e.xs.size(), "empty"));
  for (std::size_t i = 0; i < r.cases(); ++i) {
    const std::size_t ix = std::lower_bound(e.xs.begin(), e.xs.end(), X[i]) - e.xs.begin();
    const std::size_t iy = std::lower_bound(e.ys.begin(), e.ys.end(), Y[i]) - e.ys.begin();
    std::string& st = e.state[iy][ix];
    if (r.status[i] != "ok") {
      st = r.status[i];
      continue;
    }
    if (st == "empty") st = "ok";
    double& v = e.value[iy][ix];
    if (std::isnan(v) || (reduce == "max" ? Z[i] > v : Z[i] < v)) v = Z[i];
  }
  return e;
}

void write_envelope_csv(const Envelope& e, std::ostream& os) {
  os << e.x << "," << e.y << "," << e.reduce << "_" << e.z << ",state\n";
  char buf[128];
  for (std::size_t iy = 0; iy < e.ys.size(); ++iy)
    for (std::size_t ix = 0; ix < e.xs.size(); ++ix) {
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%s\n", e.xs[ix], e.ys[iy], e.value[iy][ix],
                    e.state[iy][ix].c_str());
      os << buf;
    }
}

SobolIndices study_sobol(const StudyResults& r, const std::string& z, std::size_t bootstrap) {
  if (r.design != "saltelli") throw std::runtime_error("Sobol indices need a study with design: saltelli");
  const auto& Z = quantity(r, z);
  CaseTable t;
  t.keys.assign(r.keys.begin(), r.keys.begin() + static_cast<long>(r.design_factors));
  for (std::size_t i = 0; i < r.cases(); ++i) {
    if (r.status[i] != "ok") throw std::runtime_error("case " + std::to_string(r.case_id[i]) + " failed (" + r.status[i] +
                                                      "): Sobol indices need every case of the design");
    std::vector<double> row;
    for (std::size_t c = 0; c < r.design_factors; ++c) row.push_back(r.factors[c][i]);
    t.rows.push_back(row);
    t.case_id.push_back(static_cast<std::uint64_t>(r.case_id[i]));
    t.role.push_back(r.role[i]);
  }
  SensitivityOptions o;
  o.bootstrap = bootstrap;
  return sobol_indices(t, Z, o);
}

}  // namespace towsim::study
