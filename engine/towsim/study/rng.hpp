// Counter-based random streams for studies, and the standard normal CDF and its inverse.
//
// A Stream is keyed by (study seed, case id, stream id) and is a pure function of that key and of
// the position in the stream: the same numbers come out on every machine, whatever the thread or
// the order in which cases are generated. It is built on Philox4x64-10 from Random123:
//   J. K. Salmon, M. A. Moraes, R. O. Dror, D. E. Shaw, "Parallel random numbers: as easy as
//   1, 2, 3", SC'11 (2011), doi:10.1145/2063384.2063405.
// Key and counter layout: key = {seed, case id}, counter = {stream id, block, 0, 0}; block b gives
// the four 64-bit words at positions 4b..4b+3, returned in order.
//
// The normal CDF, its upper tail, density and inverse come from Boost.Math (boost::math::normal:
// erfc and erfc_inv, a few ulp), the same on every machine, unlike std::normal_distribution whose output
// is implementation-defined. The inverse agrees with Wichura's AS 241 ("The percentage points of the
// normal distribution", Applied Statistics 37 (1988) 477-484), which towsim used before, to 1e-15.
//
// Stream-id namespaces used by the study engine (case id kDesignCase never names a real case):
//   Stream(seed, k, j)                                     factor j of case k (MC, LHS)
//   Stream(seed, kDesignCase, kLhsPermutationStreams + j)  LHS stratum permutation of factor j
//   Stream(seed, kDesignCase, kSobolScrambleStreams + d)   Owen scrambling of Sobol dimension d
//   Stream(seed, kDesignCase, kBootstrapStreams + b)       rows of bootstrap resample b
#pragma once
#include <array>
#include <cstdint>

namespace towsim::study {

inline constexpr std::uint64_t kDesignCase = ~std::uint64_t{0};
inline constexpr std::uint64_t kLhsPermutationStreams = std::uint64_t{1} << 40;
inline constexpr std::uint64_t kSobolScrambleStreams = std::uint64_t{2} << 40;
inline constexpr std::uint64_t kBootstrapStreams = std::uint64_t{3} << 40;

/// One Philox4x64-10 block: the raw bijection of Random123 (for known-answer tests and hashing).
std::array<std::uint64_t, 4> philox4x64_block(const std::array<std::uint64_t, 4>& counter,
                                              const std::array<std::uint64_t, 2>& key);

class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t case_id, std::uint64_t stream_id);

  /// The next 64 random bits.
  std::uint64_t next_u64();
  /// Uniform on the open interval (0, 1): k * 2^-53 with k the top 53 bits of next_u64(); k = 0 is
  /// rejected and redrawn, so the values are the 2^53 - 1 grid points 2^-53 .. 1 - 2^-53.
  double uniform();
  /// Uniform integer in [0, bound), unbiased (rejection of the incomplete top range); bound > 0.
  std::uint64_t below(std::uint64_t bound);
  /// Standard normal variate: inverse_normal_cdf(uniform()).
  double normal();

 private:
  std::array<std::uint64_t, 2> key_;
  std::uint64_t stream_id_;
  std::uint64_t position_ = 0;
  std::array<std::uint64_t, 4> block_{};
};

/// Standard normal CDF Phi(x) (accurate in the lower tail); 0 and 1 at -inf and +inf.
double normal_cdf(double x);
/// Q(x) = 1 - Phi(x), accurate in the upper tail.
double normal_upper_tail(double x);
/// Standard normal density (0 at +-inf).
double normal_pdf(double x);
/// Phi^-1(p); -inf at p = 0, +inf at p = 1; std::invalid_argument outside [0, 1] or NaN.
double inverse_normal_cdf(double p);

}  // namespace towsim::study
