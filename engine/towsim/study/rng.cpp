#include "towsim/study/rng.hpp"

#include <Random123/philox.h>
#include <boost/math/distributions/normal.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "towsim/model/number_text.hpp"

namespace towsim::study {

namespace {

// Boost.Math with errors as values (NaN, +-inf) instead of exceptions; the callers check their arguments.
using Policy = boost::math::policies::policy<boost::math::policies::domain_error<boost::math::policies::ignore_error>,
                                             boost::math::policies::overflow_error<boost::math::policies::ignore_error>>;
const boost::math::normal_distribution<double, Policy> kStandardNormal;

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

double normal_cdf(double x) {
  if (std::isnan(x)) return x;
  if (std::isinf(x)) return x < 0 ? 0.0 : 1.0;
  return boost::math::cdf(kStandardNormal, x);
}

double normal_upper_tail(double x) {
  if (std::isnan(x)) return x;
  if (std::isinf(x)) return x < 0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::complement(kStandardNormal, x));
}

double normal_pdf(double x) { return std::isinf(x) ? 0.0 : boost::math::pdf(kStandardNormal, x); }

double inverse_normal_cdf(double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("inverse_normal_cdf: probability " + number_text(p) +
                                " is outside [0, 1]");
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  return boost::math::quantile(kStandardNormal, p);
}

}  // namespace towsim::study
