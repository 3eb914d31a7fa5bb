// Variance-based sensitivity indices from a saltelli_design, and output statistics.
//
// With y_A, y_B, y_ABi the outputs of the A, B and A_B^(i) rows of the same base row r = 1..n,
// centred on the mean of the 2n A and B outputs (which makes the estimates invariant to a shift of
// y, as in SALib), and V the variance of those 2n outputs (divided by 2n):
//   first order  S_i  = mean_r(y_B (y_ABi - y_A)) / V     Saltelli et al., Comput. Phys. Commun.
//                                                         181 (2010) 259-270, table 2
//   total        ST_i = mean_r((y_A - y_ABi)^2) / (2 V)   Jansen, Comput. Phys. Commun. 117 (1999)
//                                                         35-43, as recommended in Saltelli 2010
// Confidence intervals: nonparametric bootstrap (Efron and Tibshirani, "An Introduction to the
// Bootstrap", 1993, ch. 13): resample b draws n base rows with replacement, keeping each row's A,
// B and A_B^(i) outputs together, from Stream(seed, kDesignCase, kBootstrapStreams + b), and the
// interval is the percentile interval [P((1-level)/2), P((1+level)/2)] of the resampled indices.
// Resamples whose A and B outputs are all equal (V = 0) are left out.
//
// Outputs must all be finite: failed cases (NaN) make the estimators meaningless, so they are
// rejected with std::invalid_argument giving their number and first case ids.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "towsim/study/design.hpp"

namespace towsim::study {

struct Interval {
  double lo, hi;  ///< NaN when no bootstrap was run
};

struct SensitivityOptions {
  std::size_t bootstrap = 1000;  ///< resamples; 0 = no intervals
  double level = 0.95;           ///< confidence level in (0, 1)
  std::uint64_t seed = 0;        ///< seed of the bootstrap streams
};

struct FactorSensitivity {
  std::string key;
  double first = 0.0;  ///< S_i
  double total = 0.0;  ///< ST_i
  Interval first_ci{}, total_ci{};
};

struct SobolIndices {
  std::vector<FactorSensitivity> factors;  ///< in design key order
  std::size_t n = 0;                       ///< base rows
  double mean = 0.0, variance = 0.0;       ///< of the A and B outputs
  std::size_t bootstrap = 0;               ///< resamples used for the intervals
  double level = 0.0;
};

/// y[k] is the output of case k of `design`, a saltelli_design table (roles checked).
SobolIndices sobol_indices(const CaseTable& design, std::span<const double> y,
                           const SensitivityOptions& options = {});

/// p-th percentile, p in [0, 100], by linear interpolation between order statistics (Hyndman and
/// Fan 1996 definition 7, numpy's default): with x_0 <= ... <= x_(m-1) and h = (m - 1) p / 100,
/// x_floor(h) + (h - floor(h)) (x_(floor(h)+1) - x_floor(h)). NaN values are rejected.
double percentile(std::span<const double> values, double p);

/// Fraction of values strictly above threshold. NaN values are rejected.
double exceedance(std::span<const double> values, double threshold);

}  // namespace towsim::study
