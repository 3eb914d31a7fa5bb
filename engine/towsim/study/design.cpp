#include "towsim/study/design.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "towsim/study/rng.hpp"
#include "towsim/study/sobol.hpp"

namespace towsim::study {
namespace {

[[noreturn]] void fail(const std::string& design, const std::string& what) {
  throw std::invalid_argument(design + ": " + what);
}

// Keys present, non-empty and distinct; the table's key row.
CaseTable start(const std::string& design, const std::vector<Factor>& factors) {
  if (factors.empty()) fail(design, "needs at least one factor");
  CaseTable t;
  std::set<std::string> seen;
  for (const Factor& f : factors) {
    if (f.key.empty()) fail(design, "a factor has an empty key");
    if (!seen.insert(f.key).second) fail(design, "factor '" + f.key + "' appears twice");
    t.keys.push_back(f.key);
  }
  return t;
}

void check_levels(const std::string& design, const std::vector<Factor>& factors) {
  for (const Factor& f : factors) {
    if (f.levels.empty()) fail(design, "factor '" + f.key + "' has no levels");
    for (double v : f.levels)
      if (!std::isfinite(v)) fail(design, "factor '" + f.key + "' has a non-finite level");
  }
}

void check_dists(const std::string& design, const std::vector<Factor>& factors) {
  for (const Factor& f : factors) {
    if (!f.dist) fail(design, "factor '" + f.key + "' has no distribution");
    try {
      f.dist->validate();
    } catch (const std::invalid_argument& e) {
      fail(design, "factor '" + f.key + "': " + e.what());
    }
  }
}

void check_size(const std::string& design, std::size_t n, std::size_t per_n) {
  if (n == 0) fail(design, "needs n > 0 cases");
  if (n > kMaxCases / per_n)
    fail(design, std::to_string(n) + " x " + std::to_string(per_n) + " cases exceed the limit of " +
                     std::to_string(kMaxCases));
}

// Case ids 0..rows-1 and roles ("" unless the design set them).
CaseTable finish(CaseTable t) {
  t.case_id.resize(t.rows.size());
  std::iota(t.case_id.begin(), t.case_id.end(), std::uint64_t{0});
  if (t.role.empty()) t.role.assign(t.rows.size(), "");
  return t;
}

// Quantiles of one point of a scrambled Sobol sequence, coordinates first..first+d-1.
std::vector<double> sobol_row(const std::vector<Factor>& factors, const ScrambledSobol& sobol,
                              std::uint64_t index, std::size_t first) {
  std::vector<double> row(factors.size());
  for (std::size_t j = 0; j < factors.size(); ++j)
    row[j] = factors[j].dist->quantile(sobol.value(index, first + j));
  return row;
}

void check_sobol_dimensions(const std::string& design, std::size_t dims) {
  if (dims > SobolSequence::max_dimensions())
    fail(design, "needs " + std::to_string(dims) + " Sobol dimensions, at most " +
                     std::to_string(SobolSequence::max_dimensions()) + " are available");
}

}  // namespace

CaseTable list_design(const std::vector<Factor>& factors) {
  const std::string name = "list design";
  CaseTable t = start(name, factors);
  check_levels(name, factors);
  const std::size_t n = factors.front().levels.size();
  for (const Factor& f : factors)
    if (f.levels.size() != n)
      fail(name, "factor '" + f.key + "' has " + std::to_string(f.levels.size()) +
                     " levels but factor '" + factors.front().key + "' has " + std::to_string(n) +
                     " (a list design zips levels and needs equal counts)");
  check_size(name, n, 1);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> row;
    for (const Factor& f : factors) row.push_back(f.levels[k]);
    t.rows.push_back(std::move(row));
  }
  return finish(std::move(t));
}

CaseTable full_grid(const std::vector<Factor>& factors) {
  const std::string name = "full grid";
  CaseTable t = start(name, factors);
  check_levels(name, factors);
  std::size_t total = 1;
  for (const Factor& f : factors) {
    if (total > kMaxCases / f.levels.size())
      fail(name, "the product of the level counts exceeds the limit of " +
                     std::to_string(kMaxCases) + " cases");
    total *= f.levels.size();
  }
  // Mixed-radix decomposition of the case index, last factor the fastest digit.
  t.rows.reserve(total);
  for (std::size_t r = 0; r < total; ++r) {
    std::vector<double> row(factors.size());
    std::size_t rest = r;
    for (std::size_t j = factors.size(); j-- > 0;) {
      row[j] = factors[j].levels[rest % factors[j].levels.size()];
      rest /= factors[j].levels.size();
    }
    t.rows.push_back(std::move(row));
  }
  return finish(std::move(t));
}

CaseTable one_at_a_time(const std::vector<Factor>& factors, const std::vector<double>& base) {
  const std::string name = "one-at-a-time design";
  CaseTable t = start(name, factors);
  check_levels(name, factors);
  if (base.size() != factors.size())
    fail(name, "base point has " + std::to_string(base.size()) + " values for " +
                   std::to_string(factors.size()) + " factors");
  for (std::size_t j = 0; j < factors.size(); ++j)
    if (!std::isfinite(base[j]))
      fail(name, "base value of factor '" + factors[j].key + "' is not finite");
  t.rows.push_back(base);
  for (std::size_t j = 0; j < factors.size(); ++j)
    for (double level : factors[j].levels) {
      if (level == base[j]) continue;
      std::vector<double> row = base;
      row[j] = level;
      t.rows.push_back(std::move(row));
    }
  return finish(std::move(t));
}

CaseTable monte_carlo(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed) {
  const std::string name = "Monte Carlo design";
  CaseTable t = start(name, factors);
  check_dists(name, factors);
  check_size(name, n, 1);
  t.rows.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> row(factors.size());
    for (std::size_t j = 0; j < factors.size(); ++j)
      row[j] = factors[j].dist->quantile(Stream(seed, k, j).uniform());
    t.rows.push_back(std::move(row));
  }
  return finish(std::move(t));
}

CaseTable latin_hypercube(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed) {
  const std::string name = "Latin hypercube design";
  CaseTable t = start(name, factors);
  check_dists(name, factors);
  check_size(name, n, 1);
  t.rows.assign(n, std::vector<double>(factors.size()));
  const double largest_below_one = std::nextafter(1.0, 0.0);
  for (std::size_t j = 0; j < factors.size(); ++j) {
    // Fisher-Yates shuffle: stratum[k] is the stratum of case k for this factor.
    std::vector<std::size_t> stratum(n);
    std::iota(stratum.begin(), stratum.end(), std::size_t{0});
    Stream shuffle(seed, kDesignCase, kLhsPermutationStreams + j);
    for (std::size_t i = n; i-- > 1;) std::swap(stratum[i], stratum[shuffle.below(i + 1)]);
    // Uniform position inside the stratum; rounding of (n - 1 + u) / n can reach 1, kept below it.
    for (std::size_t k = 0; k < n; ++k) {
      const double u =
          (static_cast<double>(stratum[k]) + Stream(seed, k, j).uniform()) / static_cast<double>(n);
      t.rows[k][j] = factors[j].dist->quantile(std::min(u, largest_below_one));
    }
  }
  return finish(std::move(t));
}

CaseTable sobol_design(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed) {
  const std::string name = "Sobol design";
  CaseTable t = start(name, factors);
  check_dists(name, factors);
  check_size(name, n, 1);
  check_sobol_dimensions(name, factors.size());
  const ScrambledSobol sobol(factors.size(), seed);
  t.rows.reserve(n);
  for (std::size_t k = 0; k < n; ++k) t.rows.push_back(sobol_row(factors, sobol, k, 0));
  return finish(std::move(t));
}

CaseTable saltelli_design(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed) {
  const std::string name = "Saltelli design";
  CaseTable t = start(name, factors);
  check_dists(name, factors);
  const std::size_t d = factors.size();
  check_size(name, n, d + 2);
  check_sobol_dimensions(name, 2 * d);
  const ScrambledSobol sobol(2 * d, seed);
  std::vector<std::vector<double>> a(n), b(n);
  for (std::size_t k = 0; k < n; ++k) {
    a[k] = sobol_row(factors, sobol, k, 0);
    b[k] = sobol_row(factors, sobol, k, d);
  }
  t.rows.reserve(n * (d + 2));
  t.role.reserve(n * (d + 2));
  for (std::size_t k = 0; k < n; ++k) {
    t.rows.push_back(a[k]);
    t.role.push_back("A");
  }
  for (std::size_t k = 0; k < n; ++k) {
    t.rows.push_back(b[k]);
    t.role.push_back("B");
  }
  for (std::size_t i = 0; i < d; ++i) {
    const std::string role = "AB:" + std::to_string(i);
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<double> row = a[k];
      row[i] = b[k][i];
      t.rows.push_back(std::move(row));
      t.role.push_back(role);
    }
  }
  return finish(std::move(t));
}

}  // namespace towsim::study
