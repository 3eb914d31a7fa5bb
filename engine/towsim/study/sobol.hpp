// Sobol low-discrepancy points, plain and with hash-based Owen (nested uniform) scrambling.
//
// Direction numbers: S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
// two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635-2654, file
// new-joe-kuo-6.21201, as tabulated in Boost.Random (boost/random/detail/sobol_table.hpp, first
// 3667 dimensions; the table is reached through the public boost::random::default_sobol_table).
// Dimension 0 is the van der Corput sequence (all m_k = 1); dimension d >= 1 uses the d-th
// primitive polynomial of the file. 32-bit direction numbers v_k = m_k 2^(32-k), k = 1..32.
//
// Point order is the Gray-code order of Antonov and Saleev (USSR Comput. Maths. Math. Phys. 19
// (1979) 252-256), as in Joe and Kuo's generator: x_i = XOR of v_k over the set bits k of
// i ^ (i >> 1). Index 0 is the point 0 and is NOT skipped: the first 2^m points (i < 2^m) are a
// (t, m, s)-net, each coordinate hitting each of the 2^m intervals [j 2^-m, (j+1) 2^-m) once.
// Indices are limited to i < 2^32.
//
// Scrambling: B. Burley, "Practical hash-based Owen scrambling", J. Computer Graphics Techniques
// 9(4) (2020) 1-20, after S. Laine and T. Karras, "Stratified sampling for stochastic
// transparency", EGSR 2011: reverse the 32 bits, apply the Laine-Karras hash (each bit flipped by
// a function of the less significant bits only = of the more significant digits of the point),
// reverse back. The per-dimension hash seed comes from Stream(seed, kDesignCase,
// kSobolScrambleStreams + d), so a scrambled point depends only on (seed, index, dimension) and
// keeps the net stratification above. Owen scrambling randomises the digits beyond bit 32 too:
// 20 more bits are drawn by hashing (seed, dimension, the 32 scrambled bits), and the value is the
// centre of the resulting 2^-52 cell, (2k + 1) 2^-53, so it lies in (0, 1) exactly.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace towsim::study {

class SobolSequence {
 public:
  /// std::invalid_argument if dimensions is 0 or above max_dimensions().
  explicit SobolSequence(std::size_t dimensions);
  static std::size_t max_dimensions();
  std::size_t dimensions() const { return dimensions_; }

  /// Coordinate `dim` of point `index` as a 32-bit fraction (value = bits * 2^-32).
  std::uint32_t bits(std::uint64_t index, std::size_t dim) const;
  /// Coordinate in [0, 1).
  double value(std::uint64_t index, std::size_t dim) const;
  std::vector<double> point(std::uint64_t index) const;

 private:
  std::size_t dimensions_;
  std::vector<std::uint32_t> directions_;  // directions_[32 * dim + k] = v_(k+1)
};

class ScrambledSobol {
 public:
  ScrambledSobol(std::size_t dimensions, std::uint64_t seed);
  std::size_t dimensions() const { return sequence_.dimensions(); }

  /// Owen-scrambled coordinate in (0, 1).
  double value(std::uint64_t index, std::size_t dim) const;
  std::vector<double> point(std::uint64_t index) const;

 private:
  SobolSequence sequence_;
  std::vector<std::uint32_t> scramble_seed_;  // Laine-Karras seed per dimension
  std::vector<std::uint64_t> tail_key_;       // key for the bits beyond 32, per dimension
};

/// Burley's nested uniform scramble of a 32-bit fraction with the given seed (a bijection that
/// maps each dyadic interval of [0, 2^32) onto one of the same length).
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed);

}  // namespace towsim::study
