#include "towsim/study/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "towsim/study/rng.hpp"

namespace towsim::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Outputs split by role: a[r], b[r], ab[i][r] for base row r.
struct Blocks {
  std::size_t n = 0;
  std::vector<double> a, b;
  std::vector<std::vector<double>> ab;
};

Blocks split(const CaseTable& design, std::span<const double> y) {
  const std::string name = "Sobol indices";
  const std::size_t d = design.keys.size();
  const std::size_t rows = design.rows.size();
  if (d == 0 || rows == 0 || rows % (d + 2) != 0 || design.role.size() != rows)
    throw std::invalid_argument(name + ": the case table is not a saltelli_design (" +
                                std::to_string(rows) + " rows for " + std::to_string(d) +
                                " factors)");
  if (y.size() != rows)
    throw std::invalid_argument(name + ": " + std::to_string(y.size()) + " outputs for " +
                                std::to_string(rows) + " cases");

  // Failed cases: count them and name the first few.
  std::size_t bad = 0;
  std::string first_ids;
  for (std::size_t k = 0; k < rows; ++k)
    if (!std::isfinite(y[k])) {
      if (++bad <= 5) {
        const std::uint64_t id = k < design.case_id.size() ? design.case_id[k] : k;
        first_ids += (bad > 1 ? ", " : "") + std::to_string(id);
      }
    }
  if (bad > 0)
    throw std::invalid_argument(name + ": " + std::to_string(bad) + " of " + std::to_string(rows) +
                                " outputs are NaN or infinite (failed cases; case ids " +
                                first_ids + (bad > 5 ? ", ..." : "") +
                                "); the Saltelli estimators need every case");

  Blocks blocks;
  blocks.n = rows / (d + 2);
  if (blocks.n < 2) throw std::invalid_argument(name + ": needs at least 2 base rows");
  auto expect = [&](std::size_t block, const std::string& role) {
    for (std::size_t r = 0; r < blocks.n; ++r)
      if (design.role[block * blocks.n + r] != role)
        throw std::invalid_argument(name + ": case " + std::to_string(block * blocks.n + r) +
                                    " has role '" + design.role[block * blocks.n + r] +
                                    "' where a saltelli_design has '" + role + "'");
  };
  const auto block_of = [&](std::size_t block) {
    return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(block * blocks.n),
                               y.begin() + static_cast<std::ptrdiff_t>((block + 1) * blocks.n));
  };
  expect(0, "A");
  expect(1, "B");
  blocks.a = block_of(0);
  blocks.b = block_of(1);
  for (std::size_t i = 0; i < d; ++i) {
    expect(2 + i, "AB:" + std::to_string(i));
    blocks.ab.push_back(block_of(2 + i));
  }
  return blocks;
}

struct Estimate {
  double mean = 0.0, variance = 0.0;
  std::vector<double> first, total;
};

// The estimators over the base rows rows[0..n-1] (the identity, or a bootstrap resample).
Estimate estimate(const Blocks& blocks, const std::vector<std::size_t>& rows) {
  const std::size_t n = rows.size();
  const std::size_t d = blocks.ab.size();
  Estimate e;
  double sum = 0.0;
  for (std::size_t r : rows) sum += blocks.a[r] + blocks.b[r];
  e.mean = sum / static_cast<double>(2 * n);
  double squares = 0.0;
  for (std::size_t r : rows) {
    const double da = blocks.a[r] - e.mean, db = blocks.b[r] - e.mean;
    squares += da * da + db * db;
  }
  e.variance = squares / static_cast<double>(2 * n);
  e.first.assign(d, kNaN);
  e.total.assign(d, kNaN);
  if (!(e.variance > 0.0)) return e;
  for (std::size_t i = 0; i < d; ++i) {
    double first = 0.0, total = 0.0;
    for (std::size_t r : rows) {
      const double diff = blocks.ab[i][r] - blocks.a[r];
      first += (blocks.b[r] - e.mean) * diff;
      total += diff * diff;
    }
    e.first[i] = first / static_cast<double>(n) / e.variance;
    e.total[i] = total / static_cast<double>(2 * n) / e.variance;
  }
  return e;
}

Interval percentile_interval(std::vector<double> values, double level) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return {kNaN, kNaN};
  const double tail = 50.0 * (1.0 - level);
  return {percentile(values, tail), percentile(values, 100.0 - tail)};
}

void reject_nan(const std::string& name, std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument(name + ": no values");
  const auto nan =
      std::count_if(values.begin(), values.end(), [](double v) { return std::isnan(v); });
  if (nan > 0)
    throw std::invalid_argument(name + ": " + std::to_string(nan) + " of " +
                                std::to_string(values.size()) + " values are NaN (failed cases)");
}

}  // namespace

SobolIndices sobol_indices(const CaseTable& design, std::span<const double> y,
                           const SensitivityOptions& options) {
  if (!(options.level > 0.0 && options.level < 1.0))
    throw std::invalid_argument("Sobol indices: confidence level must be in (0, 1)");
  const Blocks blocks = split(design, y);
  const std::size_t n = blocks.n, d = blocks.ab.size();

  std::vector<std::size_t> identity(n);
  for (std::size_t r = 0; r < n; ++r) identity[r] = r;
  const Estimate point = estimate(blocks, identity);
  if (!(point.variance > 0.0))
    throw std::invalid_argument(
        "Sobol indices: the A and B outputs are all equal (zero variance); "
        "sensitivity indices are undefined");
  // An output that the factors do not move varies only by rounding (a constant speed of the prescribed
  // tow point: a standard deviation of 4e-13 on 5.1 m/s); indices of that noise would mean nothing.
  const double sd = std::sqrt(point.variance);
  if (sd <= 1e-10 * std::abs(point.mean)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3g around a mean of %.6g", sd, point.mean);
    throw std::invalid_argument(std::string("Sobol indices: the outputs vary only by rounding (standard deviation ") +
                                buf + "): the factors do not move this output, and its indices are undefined");
  }

  // Bootstrap: the estimators on resampled base rows, resample b from its own stream.
  std::vector<std::vector<double>> first_boot(d), total_boot(d);
  std::vector<std::size_t> rows(n);
  for (std::size_t b = 0; b < options.bootstrap; ++b) {
    Stream s(options.seed, kDesignCase, kBootstrapStreams + b);
    for (std::size_t r = 0; r < n; ++r) rows[r] = static_cast<std::size_t>(s.below(n));
    const Estimate e = estimate(blocks, rows);
    for (std::size_t i = 0; i < d; ++i) {
      first_boot[i].push_back(e.first[i]);
      total_boot[i].push_back(e.total[i]);
    }
  }

  SobolIndices out;
  out.n = n;
  out.mean = point.mean;
  out.variance = point.variance;
  out.bootstrap = options.bootstrap;
  out.level = options.level;
  for (std::size_t i = 0; i < d; ++i) {
    FactorSensitivity f;
    f.key = design.keys[i];
    f.first = point.first[i];
    f.total = point.total[i];
    f.first_ci = percentile_interval(first_boot[i], options.level);
    f.total_ci = percentile_interval(total_boot[i], options.level);
    out.factors.push_back(std::move(f));
  }
  return out;
}

double percentile(std::span<const double> values, double p) {
  reject_nan("percentile", values);
  if (!(p >= 0.0 && p <= 100.0))
    throw std::invalid_argument("percentile: p = " + std::to_string(p) + " is outside [0, 100]");
  std::vector<double> x(values.begin(), values.end());
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * p / 100.0;
  const std::size_t i = std::min(static_cast<std::size_t>(h), x.size() - 1);
  if (i + 1 >= x.size() || x[i] == x[i + 1]) return x[i];
  return x[i] + (h - static_cast<double>(i)) * (x[i + 1] - x[i]);
}

double exceedance(std::span<const double> values, double threshold) {
  reject_nan("exceedance", values);
  if (std::isnan(threshold)) throw std::invalid_argument("exceedance: threshold is NaN");
  const auto above =
      std::count_if(values.begin(), values.end(), [&](double v) { return v > threshold; });
  return static_cast<double>(above) / static_cast<double>(values.size());
}

}  // namespace towsim::study
