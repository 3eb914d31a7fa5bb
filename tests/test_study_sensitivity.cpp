// Study engine: Sobol sensitivity indices from Saltelli designs, percentiles and exceedance.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "towsim/study/design.hpp"
#include "towsim/study/sensitivity.hpp"

using namespace towsim::study;
using Catch::Matchers::Contains;

namespace {

std::vector<double> evaluate(const CaseTable& t, double (*f)(const std::vector<double>&)) {
  std::vector<double> y;
  for (const auto& row : t.rows) y.push_back(f(row));
  return y;
}

double ishigami(const std::vector<double>& x) {
  const double s2 = std::sin(x[1]);
  return std::sin(x[0]) + 7.0 * s2 * s2 + 0.1 * std::pow(x[2], 4) * std::sin(x[0]);
}

double linear(const std::vector<double>& x) { return 2.0 * x[0] + x[1]; }

std::vector<Factor> uniform_factors(std::size_t d, double lo, double hi) {
  std::vector<Factor> f;
  for (std::size_t i = 0; i < d; ++i)
    f.push_back({"x" + std::to_string(i + 1), {}, Distribution::uniform(lo, hi)});
  return f;
}

bool contains(const Interval& ci, double v) { return ci.lo <= v && v <= ci.hi; }

}  // namespace

TEST_CASE("Sobol indices of the Ishigami function", "[study]") {
  // Analytic values for a = 7, b = 0.1 (Ishigami and Homma 1990; Saltelli et al. 2010).
  const double pi = std::numbers::pi, a = 7.0, b = 0.1;
  const double v1 = 0.5 * std::pow(1.0 + b * std::pow(pi, 4) / 5.0, 2);
  const double v2 = a * a / 8.0;
  const double v13 = b * b * std::pow(pi, 8) * (1.0 / 18.0 - 1.0 / 50.0);
  const double v = a * a / 8.0 + b * std::pow(pi, 4) / 5.0 + b * b * std::pow(pi, 8) / 18.0 + 0.5;
  const std::vector<double> first = {v1 / v, v2 / v, 0.0};
  const std::vector<double> total = {(v1 + v13) / v, v2 / v, v13 / v};
  REQUIRE(first[0] == Approx(0.3139).margin(1e-4));
  REQUIRE(total[2] == Approx(0.2437).margin(1e-4));

  const CaseTable t = saltelli_design(uniform_factors(3, -pi, pi), 4096, 20240601);
  const std::vector<double> y = evaluate(t, ishigami);
  const SobolIndices s = sobol_indices(t, y, {500, 0.95, 1});
  REQUIRE(s.factors.size() == 3);
  CHECK(s.n == 4096);
  CHECK(s.variance == Approx(v).epsilon(0.03));
  int covered = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const FactorSensitivity& f = s.factors[i];
    INFO(f.key << ": S = " << f.first << " [" << f.first_ci.lo << ", " << f.first_ci.hi
               << "], ST = " << f.total << " [" << f.total_ci.lo << ", " << f.total_ci.hi << "]");
    CHECK(f.key == "x" + std::to_string(i + 1));
    CHECK(std::fabs(f.first - first[i]) < 0.02);
    CHECK(std::fabs(f.total - total[i]) < 0.02);
    CHECK(f.first_ci.lo < f.first_ci.hi);
    CHECK(f.total_ci.lo < f.total_ci.hi);
    covered += contains(f.first_ci, first[i]) + contains(f.total_ci, total[i]);
  }
  CHECK(covered >= 5);
}

TEST_CASE("Sobol indices of an additive model, their shift invariance and a reproducible bootstrap",
          "[study]") {
  // y = 2 x1 + x2, x ~ U(0, 1): S1 = ST1 = 4/5, S2 = ST2 = 1/5.
  const CaseTable t = saltelli_design(uniform_factors(2, 0.0, 1.0), 1024, 9);
  const std::vector<double> y = evaluate(t, linear);
  const SobolIndices s = sobol_indices(t, y, {200, 0.9, 4});
  CHECK(s.factors[0].first == Approx(0.8).margin(0.02));
  CHECK(s.factors[0].total == Approx(0.8).margin(0.02));
  CHECK(s.factors[1].first == Approx(0.2).margin(0.02));
  CHECK(s.factors[1].total == Approx(0.2).margin(0.02));
  CHECK(s.level == 0.9);
  CHECK(s.bootstrap == 200);

  std::vector<double> shifted = y;
  for (double& v : shifted) v += 1e6;
  const SobolIndices s2 = sobol_indices(t, shifted, {0, 0.9, 4});
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(s2.factors[i].first == Approx(s.factors[i].first).margin(1e-8));
    CHECK(s2.factors[i].total == Approx(s.factors[i].total).margin(1e-8));
    CHECK(std::isnan(s2.factors[i].first_ci.lo));
  }

  const SobolIndices same = sobol_indices(t, y, {200, 0.9, 4});
  const SobolIndices other = sobol_indices(t, y, {200, 0.9, 5});
  CHECK(same.factors[0].first_ci.lo == s.factors[0].first_ci.lo);
  CHECK(same.factors[1].total_ci.hi == s.factors[1].total_ci.hi);
  CHECK(other.factors[0].first_ci.lo != s.factors[0].first_ci.lo);
}

TEST_CASE("Sobol indices reject failed cases and tables that are not Saltelli designs", "[study]") {
  const CaseTable t = saltelli_design(uniform_factors(2, 0.0, 1.0), 16, 1);
  std::vector<double> y = evaluate(t, linear);
  y[5] = std::numeric_limits<double>::quiet_NaN();
  y[40] = std::numeric_limits<double>::quiet_NaN();
  y[41] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(sobol_indices(t, y), Contains("3 of 64 outputs are NaN or infinite") &&
                                             Contains("case ids 5, 40, 41"));

  const std::vector<double> good = evaluate(t, linear);
  CHECK_THROWS_WITH(sobol_indices(t, std::vector<double>(good.begin(), good.end() - 1)),
                    Contains("63 outputs for 64 cases"));
  CHECK_THROWS_WITH(sobol_indices(t, std::vector<double>(64, 1.0)), Contains("zero variance"));
  // A constant output with rounding noise (a speed the factors do not move) is refused, not analysed; a
  // small but real variation (1e-6 of the mean) is analysed.
  std::vector<double> noisy(64), small(64);
  for (std::size_t k = 0; k < 64; ++k) {
    noisy[k] = 5.1 + 4e-13 * std::sin(1.7 * static_cast<double>(k));
    small[k] = 5.1 * (1.0 + 1e-6 * good[k] / good[0]);
  }
  CHECK_THROWS_WITH(sobol_indices(t, noisy), Contains("the outputs vary only by rounding"));
  CHECK_NOTHROW(sobol_indices(t, small));
  CHECK_THROWS_WITH(sobol_indices(t, good, {10, 1.5, 0}), Contains("level"));

  const CaseTable grid = full_grid({{"a", {1, 2, 3, 4}, {}}, {"b", {1, 2}, {}}});
  CHECK_THROWS_WITH(sobol_indices(grid, std::vector<double>(8, 1.0)),
                    Contains("where a saltelli_design has 'A'"));
  CaseTable shuffled = t;
  std::swap(shuffled.role[20], shuffled.role[40]);
  CHECK_THROWS_WITH(sobol_indices(shuffled, good), Contains("case 20 has role 'AB:0'"));
}

TEST_CASE("percentile: linear interpolation between order statistics", "[study]") {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  CHECK(percentile(v, 0.0) == 1.0);
  CHECK(percentile(v, 100.0) == 4.0);
  CHECK(percentile(v, 50.0) == 2.5);
  CHECK(percentile(v, 25.0) == 1.75);
  CHECK(percentile(v, 90.0) == Approx(3.7));
  CHECK(percentile(std::vector<double>{7.0}, 30.0) == 7.0);
  std::vector<double> ramp;
  for (int i = 0; i <= 100; ++i) ramp.push_back(i);
  CHECK(percentile(ramp, 37.5) == 37.5);
  CHECK_THROWS_WITH(percentile(std::vector<double>{1.0, std::nan(""), 2.0, std::nan("")}, 50.0),
                    Contains("2 of 4 values are NaN"));
  CHECK_THROWS_AS(percentile(v, 101.0), std::invalid_argument);
  CHECK_THROWS_AS(percentile(std::vector<double>{}, 50.0), std::invalid_argument);
}

TEST_CASE("exceedance: fraction strictly above the threshold", "[study]") {
  const std::vector<double> v = {1.0, 2.0, 3.0, 3.0, 4.0};
  CHECK(exceedance(v, 3.0) == 0.2);
  CHECK(exceedance(v, 2.5) == 0.6);
  CHECK(exceedance(v, 0.0) == 1.0);
  CHECK(exceedance(v, 4.0) == 0.0);
  CHECK_THROWS_WITH(exceedance(std::vector<double>{1.0, std::nan("")}, 0.5),
                    Contains("1 of 2 values are NaN"));
}
