// Study designs: tables of cases (one value per factor) for parametric and uncertainty studies.
//
//   list_design     zip of the factors' level lists (all the same length)
//   full_grid       Cartesian product of the levels, the LAST factor varying fastest
//   one_at_a_time   the base point, then each factor in turn through those of its levels that
//                   differ from its base value, the other factors at base: 1 + sum(levels - 1)
//                   cases when each base value is one of its factor's levels
//   monte_carlo     case k, factor j: quantile_j(Stream(seed, k, j).uniform()), so a case's values
//                   do not depend on n, nor on factors after j
//   latin_hypercube McKay, Beckman and Conover, "A comparison of three methods for selecting values
//                   of input variables...", Technometrics 21 (1979) 239-245: factor j's n strata of
//                   probability 1/n are each hit once, stratum pi_j(k) for case k, pi_j a
//                   Fisher-Yates permutation from Stream(seed, kDesignCase,
//                   kLhsPermutationStreams + j), position in the stratum from Stream(seed, k, j)
//   sobol_design    Owen-scrambled Sobol point k (sobol.hpp) through the quantiles; n a power of
//                   two keeps the net property
//   saltelli_design A. Saltelli et al., "Variance based sensitivity analysis of model output.
//                   Design and estimator for the total sensitivity index", Comput. Phys. Commun.
//                   181 (2010) 259-270: a 2d-dimensional scrambled Sobol sequence gives A (its
//                   first d coordinates) and B (the last d); A_B^(i) is A with column i taken from
//                   B. Rows: n of A (role "A"), n of B ("B"), then for i = 0..d-1 n of A_B^(i)
//                   ("AB:i", i the 0-based factor index): n (d + 2) cases.
//
// Level designs use Factor::levels, sampled designs Factor::dist (validated first). Case ids are
// 0..rows-1 in table order; a design is a pure function of its inputs (bit-identical tables). Keys
// must be non-empty and distinct, values finite; a design may hold at most kMaxCases cases.
// Errors are std::invalid_argument naming the design and the factor.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "towsim/study/distribution.hpp"

namespace towsim::study {

inline constexpr std::size_t kMaxCases = 100'000'000;

struct Factor {
  std::string key;
  std::vector<double> levels;        ///< list, grid, one-at-a-time
  std::optional<Distribution> dist;  ///< Monte Carlo, LHS, Sobol, Saltelli
};

struct CaseTable {
  std::vector<std::string> keys;          ///< one per factor, in factor order
  std::vector<std::vector<double>> rows;  ///< rows[case][factor]
  std::vector<std::uint64_t> case_id;     ///< 0..rows-1
  std::vector<std::string> role;          ///< "" or, for Saltelli, "A", "B", "AB:<i>"
};

CaseTable list_design(const std::vector<Factor>& factors);
CaseTable full_grid(const std::vector<Factor>& factors);
/// base[j] is factor j's base value (base.size() == factors.size()).
CaseTable one_at_a_time(const std::vector<Factor>& factors, const std::vector<double>& base);
CaseTable monte_carlo(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed);
CaseTable latin_hypercube(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed);
CaseTable sobol_design(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed);
CaseTable saltelli_design(const std::vector<Factor>& factors, std::size_t n, std::uint64_t seed);

}  // namespace towsim::study
