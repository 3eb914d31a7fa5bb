#include "towsim/study/sobol.hpp"

#include <boost/random/sobol.hpp>

#include <stdexcept>
#include <string>

#include "towsim/study/rng.hpp"

namespace towsim::study {
namespace {

using Table = boost::random::default_sobol_table;
constexpr unsigned kBits = 32;
constexpr std::uint64_t kMaxIndex = std::uint64_t{1} << kBits;
// Second Philox key word for the digits beyond bit 32 ("OwenTail").
constexpr std::uint64_t kTailTag = 0x4f77656e5461696cull;

std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
  x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
  x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
  x = ((x & 0x00ff00ffu) << 8) | ((x >> 8) & 0x00ff00ffu);
  return (x << 16) | (x >> 16);
}

void check_index(std::uint64_t index) {
  if (index >= kMaxIndex)
    throw std::out_of_range("Sobol point index " + std::to_string(index) + " is beyond 2^32 - 1");
}

}  // namespace

std::size_t SobolSequence::max_dimensions() { return Table::max_dimension; }

SobolSequence::SobolSequence(std::size_t dimensions)
    : dimensions_(dimensions), directions_(kBits * dimensions) {
  if (dimensions == 0 || dimensions > max_dimensions())
    throw std::invalid_argument("Sobol sequence: " + std::to_string(dimensions) +
                                " dimensions requested, supported are 1.." +
                                std::to_string(max_dimensions()));
  // Dimension 0: m_k = 1, v_k = 2^(32-k).
  for (unsigned k = 0; k < kBits; ++k) directions_[k] = std::uint32_t{1} << (kBits - 1 - k);

  // Dimension d >= 1, polynomial x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1 stored as its bit pattern:
  // v_k = m_k 2^(32-k) for k <= s, then Bratley-Fox / Joe-Kuo recurrence
  // v_k = v_(k-s) ^ (v_(k-s) >> s) ^ XOR_(j=1..s-1) a_j v_(k-j).
  for (std::size_t d = 1; d < dimensions; ++d) {
    const unsigned poly = Table::polynomial(d - 1);
    unsigned s = 0;
    while ((poly >> (s + 1)) != 0) ++s;
    std::uint32_t* v = &directions_[kBits * d];
    for (unsigned k = 0; k < s && k < kBits; ++k)
      v[k] = static_cast<std::uint32_t>(Table::minit(d - 1, k)) << (kBits - 1 - k);
    for (unsigned k = s; k < kBits; ++k) {
      std::uint32_t w = v[k - s] ^ (v[k - s] >> s);
      for (unsigned j = 1; j < s; ++j)
        if ((poly >> (s - j)) & 1u) w ^= v[k - j];
      v[k] = w;
    }
  }
}

std::uint32_t SobolSequence::bits(std::uint64_t index, std::size_t dim) const {
  check_index(index);
  if (dim >= dimensions_)
    throw std::out_of_range("Sobol dimension " + std::to_string(dim) + " of " +
                            std::to_string(dimensions_));
  // Gray-code order: XOR the direction numbers of the set bits of i ^ (i >> 1).
  std::uint64_t gray = index ^ (index >> 1);
  const std::uint32_t* v = &directions_[kBits * dim];
  std::uint32_t x = 0;
  for (unsigned k = 0; gray != 0; ++k, gray >>= 1)
    if (gray & 1u) x ^= v[k];
  return x;
}

double SobolSequence::value(std::uint64_t index, std::size_t dim) const {
  return static_cast<double>(bits(index, dim)) * 0x1.0p-32;
}

std::vector<double> SobolSequence::point(std::uint64_t index) const {
  std::vector<double> p(dimensions_);
  for (std::size_t d = 0; d < dimensions_; ++d) p[d] = value(index, d);
  return p;
}

std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

ScrambledSobol::ScrambledSobol(std::size_t dimensions, std::uint64_t seed) : sequence_(dimensions) {
  scramble_seed_.reserve(dimensions);
  tail_key_.reserve(dimensions);
  for (std::size_t d = 0; d < dimensions; ++d) {
    Stream s(seed, kDesignCase, kSobolScrambleStreams + d);
    scramble_seed_.push_back(static_cast<std::uint32_t>(s.next_u64() >> 32));
    tail_key_.push_back(s.next_u64());
  }
}

double ScrambledSobol::value(std::uint64_t index, std::size_t dim) const {
  const std::uint32_t head = owen_scramble(sequence_.bits(index, dim), scramble_seed_[dim]);
  // 20 further random digits keyed by the 32 scrambled ones, then the centre of the 2^-52 cell.
  const std::uint64_t tail = philox4x64_block({head, 0, 0, 0}, {tail_key_[dim], kTailTag})[0] >> 44;
  const std::uint64_t k = (std::uint64_t{head} << 20) | tail;
  return static_cast<double>(2 * k + 1) * 0x1.0p-53;
}

std::vector<double> ScrambledSobol::point(std::uint64_t index) const {
  std::vector<double> p(dimensions());
  for (std::size_t d = 0; d < p.size(); ++d) p[d] = value(index, d);
  return p;
}

}  // namespace towsim::study
