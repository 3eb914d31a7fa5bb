#include "towsim/study/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "towsim/model/number_text.hpp"
#include "towsim/study/units.hpp"

namespace towsim::study {

namespace {

// Which failure a cell shows when its cases failed in different ways.
int severity(const std::string& status) {
  if (status == "error") return 4;
  if (status == "infeasible") return 3;
  if (status == "diverged") return 2;
  if (status == "lost_control") return 1;
  return 0;
}

std::size_t index_of(const std::vector<double>& levels, double v) {
  return static_cast<std::size_t>(std::lower_bound(levels.begin(), levels.end(), v) - levels.begin());
}

}  // namespace

std::string Envelope::title() const {
  // The units next to the quantity they belong to, before the factors it is reduced over.
  std::string t = (reduce.empty() ? z : reduce + " of " + z) + " [" + z_units.units + "]";
  if (!reduced_over.empty()) {
    t += " over";
    for (std::size_t k = 0; k < reduced_over.size(); ++k) t += (k ? ", " : " ") + reduced_over[k];
  }
  return t + ", study " + study;
}

Envelope envelope(const StudyResults& r, const std::string& x, const std::string& y, const std::string& z,
                  const std::string& reduce, UnitSystem u) {
  if (!reduce.empty() && reduce != "max" && reduce != "min")
    throw std::runtime_error("--reduce must be max or min, got '" + reduce + "'");
  if (r.design == "monte_carlo" || r.design == "latin_hypercube" || r.design == "sobol" || r.design == "saltelli")
    throw std::runtime_error("study " + r.name + " is a " + r.design +
                             " design: its cases are samples, not levels on a grid, so there is no map to draw; use "
                             "'towsim table " + r.path + " --stats' for its statistics");
  if (x == y) throw QueryError("--x and --y are both '" + x + "': a map needs two different factors");
  const std::size_t cx = r.column(x), cy = r.column(y);
  const auto& X = r.factors[cx];
  const auto& Y = r.factors[cy];
  const auto& Z = r.quantity(z);
  Envelope e;
  e.study = r.name;
  e.study_path = r.path;
  e.x = x;
  e.y = y;
  e.z = z;
  e.reduce = reduce;
  e.x_units = shown_units(r.key_units[cx]);
  e.y_units = shown_units(r.key_units[cy]);
  e.z_units = display(r.units.at(z), u);
  e.xs = X;
  e.ys = Y;
  for (auto* v : {&e.xs, &e.ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  // The other factors that vary within a cell: the map reduces over them, only when asked to.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> first_case;
  std::set<std::string> varying;
  for (std::size_t i = 0; i < r.cases(); ++i) {
    const auto cell = std::make_pair(index_of(e.ys, Y[i]), index_of(e.xs, X[i]));
    const auto [it, fresh] = first_case.emplace(cell, i);
    if (fresh) continue;
    for (std::size_t c = 0; c < r.keys.size(); ++c)
      if (c != cx && c != cy && r.factors[c][i] != r.factors[c][it->second]) varying.insert(r.keys[c]);
  }
  for (const auto& k : r.keys)
    if (varying.count(k)) e.reduced_over.push_back(k);
  if (!e.reduced_over.empty() && reduce.empty()) {
    std::string list;
    for (const auto& k : e.reduced_over) list += (list.empty() ? "" : ", ") + k;
    throw std::runtime_error("study " + r.name + " also varies " + list + ": each cell of a map over " + x + " and " +
                             y + " holds several cases. Pass --reduce max or --reduce min to map the envelope over " +
                             list + ", or map two other factors");
  }
  e.value.assign(e.ys.size(), std::vector<double>(e.xs.size(), NAN));
  e.state.assign(e.ys.size(), std::vector<std::string>(e.xs.size(), "empty"));
  e.power_limited.assign(e.ys.size(), std::vector<double>(e.xs.size(), NAN));
  e.cases.assign(e.ys.size(), std::vector<std::size_t>(e.xs.size(), 0));
  e.failed = e.cases;
  const auto pl = r.q.find("power_limited_fraction");  // absent from files of older versions
  const std::vector<double> P = pl != r.q.end() ? pl->second : std::vector<double>(r.cases(), NAN);
  for (std::size_t i = 0; i < r.cases(); ++i) {
    std::string& st = e.state[index_of(e.ys, Y[i])][index_of(e.xs, X[i])];
    double& v = e.value[index_of(e.ys, Y[i])][index_of(e.xs, X[i])];
    ++e.cases[index_of(e.ys, Y[i])][index_of(e.xs, X[i])];
    if (r.status[i] != "ok") {
      ++e.failed[index_of(e.ys, Y[i])][index_of(e.xs, X[i])];
      if (st == "empty" || st == "ok" || severity(r.status[i]) > severity(st)) st = r.status[i];
      continue;
    }
    if (st == "empty") st = "ok";
    const double shown = e.z_units.show(Z[i]);
    if (std::isnan(v) || (reduce == "min" ? shown < v : shown > v)) v = shown;
    double& p = e.power_limited[index_of(e.ys, Y[i])][index_of(e.xs, X[i])];
    if (!std::isnan(P[i]) && (std::isnan(p) || P[i] > p)) p = P[i];
  }
  return e;
}

void write_envelope_csv(const Envelope& e, std::ostream& os) {
  const std::string suffix = e.z_units.suffix();
  os << e.x << "," << e.y << "," << (e.reduce.empty() ? "" : e.reduce + "_") << e.z << (suffix.empty() ? "" : "_" + suffix)
     << ",state,power_limited_fraction,cases,failed\n";
  for (std::size_t iy = 0; iy < e.ys.size(); ++iy)
    for (std::size_t ix = 0; ix < e.xs.size(); ++ix)
      os << exact_number_text(e.xs[ix]) << "," << exact_number_text(e.ys[iy]) << "," << exact_number_text(e.value[iy][ix])
         << "," << e.state[iy][ix] << "," << exact_number_text(e.power_limited[iy][ix]) << "," << e.cases[iy][ix] << ","
         << e.failed[iy][ix] << "\n";
}

}  // namespace towsim::study
