#include "towsim/study/rng.hpp"

#include <Random123/philox.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace towsim::study {

namespace {

// AS 241 (PPND16) coefficients, lowest degree first; the denominators' constant term is 1.
constexpr std::array<double, 8> kA = {
    3.3871328727963666080e+0, 1.3314166789178437745e+2, 1.9715909503065514427e+3,
    1.3731693765509461125e+4, 4.5921953931549871457e+4, 6.7265770927008700853e+4,
    3.3430575583588128105e+4, 2.5090809287301226727e+3};
constexpr std::array<double, 8> kB = {
    1.0,                      4.2313330701600911252e+1, 6.8718700749205790830e+2,
    5.3941960214247511077e+3, 2.1213794301586595867e+4, 3.9307895800092710610e+4,
    2.8729085735721942674e+4, 5.2264952788528545610e+3};
constexpr std::array<double, 8> kC = {
    1.42343711074968357734e+0, 4.63033784615654529590e+0, 5.76949722146069140550e+0,
    3.64784832476320460504e+0, 1.27045825245236838258e+0, 2.41780725177450611770e-1,
    2.27238449892691845833e-2, 7.74545014278341407640e-4};
constexpr std::array<double, 8> kD = {
    1.0,                       2.05319162663775882187e+0, 1.67638483018380384940e+0,
    6.89767334985100004550e-1, 1.48103976427480074590e-1, 1.51986665636164571966e-2,
    5.47593808499534494600e-4, 1.05075007164441684324e-9};
constexpr std::array<double, 8> kE = {
    6.65790464350110377720e+0, 5.46378491116411436990e+0, 1.78482653991729133580e+0,
    2.96560571828504891230e-1, 2.65321895265761230930e-2, 1.24266094738807843860e-3,
    2.71155556874348757815e-5, 2.01033439929228813265e-7};
constexpr std::array<double, 8> kF = {
    1.0,                       5.99832206555887937690e-1, 1.36929880922735805310e-1,
    1.48753612908506148525e-2, 7.86869131145613259100e-4, 1.84631831751005468180e-5,
    1.42151175831644588870e-7, 2.04426310338993978564e-15};

// c[7] r^7 + ... + c[0] by Horner's rule, highest degree first (the evaluation order of AS 241).
double horner(const std::array<double, 8>& c, double r) {
  double s = c[7];
  for (int i = 6; i >= 0; --i) s = s * r + c[i];
  return s;
}

}  // namespace

std::array<std::uint64_t, 4> philox4x64_block(const std::array<std::uint64_t, 4>& counter,
                                              const std::array<std::uint64_t, 2>& key) {
  const r123::Philox4x64 bijection;
  const r123::Philox4x64::ctr_type c = {{counter[0], counter[1], counter[2], counter[3]}};
  const r123::Philox4x64::key_type k = {{key[0], key[1]}};
  const r123::Philox4x64::ctr_type r = bijection(c, k);
  return {r[0], r[1], r[2], r[3]};
}

Stream::Stream(std::uint64_t seed, std::uint64_t case_id, std::uint64_t stream_id)
    : key_{seed, case_id}, stream_id_(stream_id) {}

std::uint64_t Stream::next_u64() {
  // A new Philox block every fourth word; the block index is the counter's second word.
  const unsigned lane = static_cast<unsigned>(position_ & 3u);
  if (lane == 0) block_ = philox4x64_block({stream_id_, position_ >> 2, 0, 0}, key_);
  ++position_;
  return block_[lane];
}

double Stream::uniform() {
  constexpr double kScale = 0x1.0p-53;
  for (;;) {
    const std::uint64_t k = next_u64() >> 11;
    if (k != 0) return static_cast<double>(k) * kScale;
  }
}

std::uint64_t Stream::below(std::uint64_t bound) {
  if (bound == 0) throw std::invalid_argument("Stream::below: bound must be > 0");
  // 2^64 mod bound: draws under it belong to an incomplete last copy of [0, bound) and are redrawn.
  const std::uint64_t reject_under = (0 - bound) % bound;
  for (;;) {
    const std::uint64_t x = next_u64();
    if (x >= reject_under) return x % bound;
  }
}

double Stream::normal() { return inverse_normal_cdf(uniform()); }

double normal_cdf(double x) { return 0.5 * std::erfc(-x * 0.70710678118654752440); }

double inverse_normal_cdf(double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("inverse_normal_cdf: probability " + std::to_string(p) +
                                " is outside [0, 1]");
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();

  // Central region |p - 0.5| <= 0.425: q times a rational function of r = 0.180625 - q^2.
  const double q = p - 0.5;
  if (std::fabs(q) <= 0.425) {
    const double r = 0.180625 - q * q;
    return q * horner(kA, r) / horner(kB, r);
  }

  // Tails: rational functions of r = sqrt(-log(min(p, 1 - p))), split at r = 5.
  const double r = std::sqrt(-std::log(q < 0.0 ? p : 1.0 - p));
  const double z = r <= 5.0 ? horner(kC, r - 1.6) / horner(kD, r - 1.6)
                            : horner(kE, r - 5.0) / horner(kF, r - 5.0);
  return q < 0.0 ? -z : z;
}

}  // namespace towsim::study
