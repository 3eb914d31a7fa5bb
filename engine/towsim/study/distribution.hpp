// Input distributions of uncertainty studies, sampled by inverse transform: every design maps its
// uniforms u in (0, 1) through quantile(u) (Devroye, "Non-Uniform Random Variate Generation",
// Springer 1986, ch. II.2), so stratification of the uniforms (LHS, Sobol) carries over. The normal and
// lognormal quantiles are Boost.Math's (boost::math::normal, boost::math::lognormal); the truncated normal
// inverts Boost's normal CDF on the side of its interval where the tail probability keeps its digits.
//
//   uniform(lo, hi)                       lo < hi
//   normal(mean, sd)                      sd > 0
//   truncated_normal(mean, sd, lo, hi)    normal(mean, sd) conditioned on [lo, hi]; lo or hi may be
//                                         infinite; the interval must hold >= 1e-10 of the mass
//   lognormal(median, sigma)              X = median * exp(sigma Z), Z standard normal: sigma is
//                                         the sd of log X and median = exp(mean of log X). Its
//                                         mean is median * exp(sigma^2 / 2).
//   discrete(values, weights)             values with probabilities weights / sum(weights); no
//                                         weights = equally likely. Stored sorted by value, so
//                                         quantile is monotone.
//
// Factories do not check parameters; validate() does, throwing std::invalid_argument naming the
// distribution and the bad parameter. quantile, cdf and mean require a valid distribution.
#pragma once
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace towsim::study {

class Distribution {
 public:
  struct Uniform {
    double lo, hi;
  };
  struct Normal {
    double mean, sd;
  };
  struct TruncatedNormal {
    double mean, sd, lo, hi;
  };
  struct LogNormal {
    double median, sigma;
  };
  struct Discrete {
    std::vector<double> values, weights;  // same size, sorted by value
  };
  using Params = std::variant<Uniform, Normal, TruncatedNormal, LogNormal, Discrete>;

  static Distribution uniform(double lo, double hi);
  static Distribution normal(double mean, double sd);
  static Distribution truncated_normal(double mean, double sd, double lo, double hi);
  static Distribution lognormal(double median, double sigma);
  static Distribution discrete(std::vector<double> values, std::vector<double> weights = {});

  /// Throws std::invalid_argument with a message such as "normal(mean=1, sd=-2): sd must be > 0".
  void validate() const;
  /// Inverse CDF at u in (0, 1) (std::invalid_argument otherwise). For discrete: the smallest value
  /// whose cumulative probability exceeds u.
  double quantile(double u) const;
  /// P(X <= x).
  double cdf(double x) const;
  double mean() const;
  /// E.g. "truncated_normal(mean=0, sd=1, lo=-2, hi=3)".
  std::string describe() const;

  const Params& params() const { return params_; }

 private:
  template <class Alternative>
  explicit Distribution(Alternative a) : params_(std::in_place_type<Alternative>, std::move(a)) {}
  Params params_;
};

}  // namespace towsim::study
