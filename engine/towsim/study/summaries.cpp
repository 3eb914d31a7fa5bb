#include "towsim/study/summaries.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace towsim::study {

SobolIndices study_sobol(const StudyResults& r, const std::string& z, std::size_t bootstrap) {
  if (r.design != "saltelli") throw std::runtime_error("Sobol indices need a study with design: saltelli");
  const auto& Z = r.quantity(z);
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

void print_sobol(const SobolIndices& idx, const std::string& z, double max_width, std::ostream& os) {
  char buf[256];
  if (idx.bootstrap == 0) {
    // No resamples, no intervals (they would be NaN): the indices alone.
    std::snprintf(buf, sizeof buf, "Sobol indices of %s over %zu base samples (no bootstrap: no intervals)\n",
                  z.c_str(), idx.n);
    os << buf;
    std::snprintf(buf, sizeof buf, "%-40s %8s %8s\n", "factor", "S1", "ST");
    os << buf;
    for (const auto& f : idx.factors) {
      std::snprintf(buf, sizeof buf, "%-40s %8.4f %8.4f\n", f.key.c_str(), f.first, f.total);
      os << buf;
    }
    return;
  }
  std::snprintf(buf, sizeof buf, "Sobol indices of %s over %zu base samples (%zu bootstrap resamples, %.0f %% intervals)\n",
                z.c_str(), idx.n, idx.bootstrap, idx.level * 100);
  os << buf;
  std::snprintf(buf, sizeof buf, "%-40s %8s %20s %8s %20s\n", "factor", "S1", "interval", "ST", "interval");
  os << buf;
  double widest = 0.0;
  for (const auto& f : idx.factors) {
    const double w = std::max(f.first_ci.hi - f.first_ci.lo, f.total_ci.hi - f.total_ci.lo);
    const bool wide = w > max_width;
    if (wide) widest = std::max(widest, w);
    std::snprintf(buf, sizeof buf, "%-40s %8.4f [%8.4f, %8.4f] %8.4f [%8.4f, %8.4f]%s\n", f.key.c_str(), f.first,
                  f.first_ci.lo, f.first_ci.hi, f.total, f.total_ci.lo, f.total_ci.hi, wide ? "  WIDE" : "");
    os << buf;
  }
  if (widest > 0.0) {
    const double factor = std::pow(widest / max_width, 2.0);
    std::snprintf(buf, sizeof buf,
                  "WIDE: an interval is wider than %g (widest %.3g): raise the study's samples from %zu to about %.0f "
                  "(the width shrinks as 1/sqrt(N))\n",
                  max_width, widest, idx.n, std::ceil(static_cast<double>(idx.n) * factor));
    os << buf;
  }
}

}  // namespace towsim::study
