#include "towsim/study/distribution.hpp"

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "towsim/study/rng.hpp"

namespace towsim::study {
namespace {

// Boost.Math with errors as values: the parameters are validated before any quantile is asked for.
using Policy = boost::math::policies::policy<boost::math::policies::domain_error<boost::math::policies::ignore_error>,
                                             boost::math::policies::overflow_error<boost::math::policies::ignore_error>>;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

constexpr double kMinTruncatedMass = 1e-10;

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

// Standardised truncation a = (lo - mean)/sd, b = (hi - mean)/sd with Phi(a), Q(b) and the mass
// Z = Phi(b) - Phi(a), Z formed from the tail on the interval's side so it keeps its digits.
struct Truncation {
  double a, b, phi_a, q_b, mass;
};

Truncation truncation(const Distribution::TruncatedNormal& t) {
  Truncation r{};
  r.a = (t.lo - t.mean) / t.sd;
  r.b = (t.hi - t.mean) / t.sd;
  r.phi_a = normal_cdf(r.a);
  r.q_b = normal_upper_tail(r.b);
  if (r.a > 0.0)
    r.mass = normal_upper_tail(r.a) - r.q_b;
  else if (r.b < 0.0)
    r.mass = normal_cdf(r.b) - r.phi_a;
  else
    r.mass = 1.0 - r.phi_a - r.q_b;
  return r;
}

void require(bool ok, const Distribution& d, const std::string& what) {
  if (!ok) throw std::invalid_argument(d.describe() + ": " + what);
}

}  // namespace

Distribution Distribution::uniform(double lo, double hi) { return Distribution(Uniform{lo, hi}); }

Distribution Distribution::normal(double mean, double sd) { return Distribution(Normal{mean, sd}); }

Distribution Distribution::truncated_normal(double mean, double sd, double lo, double hi) {
  return Distribution(TruncatedNormal{mean, sd, lo, hi});
}

Distribution Distribution::lognormal(double median, double sigma) {
  return Distribution(LogNormal{median, sigma});
}

Distribution Distribution::discrete(std::vector<double> values, std::vector<double> weights) {
  if (weights.empty()) weights.assign(values.size(), 1.0);
  // Sort by value (weights follow) when that is well defined; validate() reports the rest.
  const bool sortable =
      weights.size() == values.size() &&
      std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  if (sortable) {
    std::vector<std::size_t> order(values.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return values[i] < values[j]; });
    Discrete d;
    for (std::size_t i : order) {
      d.values.push_back(values[i]);
      d.weights.push_back(weights[i]);
    }
    return Distribution(std::move(d));
  }
  return Distribution(Discrete{std::move(values), std::move(weights)});
}

std::string Distribution::describe() const {
  return std::visit(
      Overloaded{
          [](const Uniform& p) { return "uniform(lo=" + num(p.lo) + ", hi=" + num(p.hi) + ")"; },
          [](const Normal& p) { return "normal(mean=" + num(p.mean) + ", sd=" + num(p.sd) + ")"; },
          [](const TruncatedNormal& p) {
            return "truncated_normal(mean=" + num(p.mean) + ", sd=" + num(p.sd) +
                   ", lo=" + num(p.lo) + ", hi=" + num(p.hi) + ")";
          },
          [](const LogNormal& p) {
            return "lognormal(median=" + num(p.median) + ", sigma=" + num(p.sigma) + ")";
          },
          [](const Discrete& p) {
            return "discrete(values=" + list(p.values) + ", weights=" + list(p.weights) + ")";
          },
      },
      params_);
}

void Distribution::validate() const {
  const Distribution& d = *this;
  std::visit(
      Overloaded{
          [&](const Uniform& p) {
            require(std::isfinite(p.lo) && std::isfinite(p.hi), d, "lo and hi must be finite");
            require(p.lo < p.hi, d, "lo must be < hi");
          },
          [&](const Normal& p) {
            require(std::isfinite(p.mean), d, "mean must be finite");
            require(std::isfinite(p.sd) && p.sd > 0.0, d, "sd must be finite and > 0");
          },
          [&](const TruncatedNormal& p) {
            require(std::isfinite(p.mean), d, "mean must be finite");
            require(std::isfinite(p.sd) && p.sd > 0.0, d, "sd must be finite and > 0");
            require(!std::isnan(p.lo) && !std::isnan(p.hi), d, "lo and hi must be numbers");
            require(p.lo < p.hi, d, "lo must be < hi");
            const double mass = truncation(p).mass;
            require(mass >= kMinTruncatedMass, d,
                    "[lo, hi] holds " + num(mass) + " of the normal's probability (less than " +
                        num(kMinTruncatedMass) + "): check the bounds and units");
          },
          [&](const LogNormal& p) {
            require(std::isfinite(p.median) && p.median > 0.0, d, "median must be finite and > 0");
            require(std::isfinite(p.sigma) && p.sigma > 0.0, d, "sigma must be finite and > 0");
          },
          [&](const Discrete& p) {
            require(!p.values.empty(), d, "needs at least one value");
            require(p.weights.size() == p.values.size(), d,
                    "has " + std::to_string(p.values.size()) + " values but " +
                        std::to_string(p.weights.size()) + " weights");
            for (double v : p.values) require(std::isfinite(v), d, "values must be finite");
            double total = 0.0;
            for (double w : p.weights) {
              require(std::isfinite(w) && w >= 0.0, d, "weights must be finite and >= 0");
              total += w;
            }
            require(total > 0.0 && std::isfinite(total), d,
                    "weights must have a positive finite sum");
          },
      },
      params_);
}

double Distribution::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0))
    throw std::invalid_argument(describe() + ": quantile needs u in (0, 1), got " + num(u));
  return std::visit(
      Overloaded{
          [&](const Uniform& p) { return std::clamp(p.lo + u * (p.hi - p.lo), p.lo, p.hi); },
          [&](const Normal& p) {
            return boost::math::quantile(boost::math::normal_distribution<double, Policy>(p.mean, p.sd), u);
          },
          [&](const TruncatedNormal& p) {
            // Phi(z) = Phi(a) + u Z, or equivalently Q(z) = Q(b) + (1 - u) Z: use the one whose
            // probability is below 1/2 so the inverse sees a well-resolved tail probability.
            const Truncation t = truncation(p);
            const double lower = t.phi_a + u * t.mass;
            const double z = lower <= 0.5 ? inverse_normal_cdf(lower)
                                          : -inverse_normal_cdf(t.q_b + (1.0 - u) * t.mass);
            return std::clamp(p.mean + p.sd * z, p.lo, p.hi);
          },
          [&](const LogNormal& p) {
            return boost::math::quantile(boost::math::lognormal_distribution<double, Policy>(std::log(p.median), p.sigma), u);
          },
          [&](const Discrete& p) {
            const double total = std::accumulate(p.weights.begin(), p.weights.end(), 0.0);
            const double target = u * total;
            double cumulative = 0.0;
            std::size_t last_positive = 0;
            for (std::size_t i = 0; i < p.values.size(); ++i) {
              if (p.weights[i] <= 0.0) continue;
              cumulative += p.weights[i];
              last_positive = i;
              if (target < cumulative) return p.values[i];
            }
            return p.values[last_positive];
          },
      },
      params_);
}

double Distribution::cdf(double x) const {
  return std::visit(
      Overloaded{
          [&](const Uniform& p) { return std::clamp((x - p.lo) / (p.hi - p.lo), 0.0, 1.0); },
          [&](const Normal& p) { return normal_cdf((x - p.mean) / p.sd); },
          [&](const TruncatedNormal& p) {
            if (x <= p.lo) return 0.0;
            if (x >= p.hi) return 1.0;
            const Truncation t = truncation(p);
            const double s = (x - p.mean) / p.sd;
            const double f = s <= 0.0 ? (normal_cdf(s) - t.phi_a) / t.mass
                                      : 1.0 - (normal_upper_tail(s) - t.q_b) / t.mass;
            return std::clamp(f, 0.0, 1.0);
          },
          [&](const LogNormal& p) {
            return x <= 0.0 ? 0.0 : normal_cdf(std::log(x / p.median) / p.sigma);
          },
          [&](const Discrete& p) {
            double below = 0.0, total = 0.0;
            for (std::size_t i = 0; i < p.values.size(); ++i) {
              total += p.weights[i];
              if (p.values[i] <= x) below += p.weights[i];
            }
            return below / total;
          },
      },
      params_);
}

double Distribution::mean() const {
  return std::visit(
      Overloaded{
          [](const Uniform& p) { return 0.5 * (p.lo + p.hi); },
          [](const Normal& p) { return p.mean; },
          [](const TruncatedNormal& p) {
            const Truncation t = truncation(p);
            return p.mean + p.sd * (normal_pdf(t.a) - normal_pdf(t.b)) / t.mass;
          },
          [](const LogNormal& p) { return p.median * std::exp(0.5 * p.sigma * p.sigma); },
          [](const Discrete& p) {
            double sum = 0.0, total = 0.0;
            for (std::size_t i = 0; i < p.values.size(); ++i) {
              sum += p.weights[i] * p.values[i];
              total += p.weights[i];
            }
            return sum / total;
          },
      },
      params_);
}

}  // namespace towsim::study
