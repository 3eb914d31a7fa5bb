// LU factorisation with partial pivoting of a banded matrix (kl sub-, ku super-diagonals) and the solve
// with it: O(n kl (kl + ku)) to factor, O(n (2 kl + ku)) to solve. The storage is LAPACK's band layout
// (dgbtrf/dgbtrs), column-major with 2 kl + ku + 1 rows so that row interchanges have room for the fill-in;
// the algorithm is LAPACK's unblocked dgbtf2, written out so that the result does not depend on which
// BLAS is installed, nor on its thread count. Within the band, the loops run only over the rows that can
// be nonzero (each column's lowest nonzero row, followed through the fill-in of the elimination, and the
// first nonzero row of each column of U): a coupled system whose bodies widen the band at its two ends,
// and a cable of narrow band between them, costs what its profile holds. The skipped entries are exact
// zeros, so the factors and solutions are those of the full band (up to the sign of an exact zero). The
// first nonzero row of each column of U is noted during the elimination (row j of U is final after step
// j), not found by a scan of the band afterwards; the loops run over column pointers.
#pragma once
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace towsim {

class BandLu {
 public:
  BandLu() = default;
  BandLu(int n, int kl, int ku) { resize(n, kl, ku); }
  void resize(int n, int kl, int ku);
  int size() const { return n_; }
  int lower() const { return kl_; }
  int upper() const { return ku_; }
  /// Sets every entry to zero (before filling in a new matrix): after a factorization, only its profile
  /// (the rest of the storage is zero already).
  void clear();
  /// Entry (i, j) of the matrix before factor(); |i - j| within the band (i - j <= kl, j - i <= ku).
  double& at(int i, int j) { return ab_[offset(i, j)]; }
  /// Where entry (i, j) is in data(), for a caller that fills the same pattern many times.
  std::size_t offset(int i, int j) const { return static_cast<std::size_t>(j) * ld_ + kl_ + ku_ + i - j; }
  double* data() { return ab_.data(); }
  /// Promises that every matrix filled from now on is zero below row lowest[j] in column j (a caller that
  /// fills the same pattern again and again): factor() then looks for each column's last nonzero from
  /// there, not from the band's edge. Empty: no promise.
  void set_lowest_rows(std::vector<int> lowest) { lowest_ = std::move(lowest); }
  /// Promises that every matrix filled from now on is zero right of column last[i] in row i: the
  /// elimination then swaps and updates each row only up to its last possibly nonzero column (followed
  /// through the fill-in), not up to the band's edge. Empty: no promise.
  void set_last_columns(std::vector<int> last) { last_ = std::move(last); }
  /// Factors in place; false if a pivot is exactly zero (singular).
  bool factor();
  /// b <- A^-1 b with the factors.
  void solve(Eigen::Ref<Eigen::VectorXd> b) const;

 private:
  int n_ = 0, kl_ = 0, ku_ = 0, ld_ = 1;
  std::vector<double> ab_;
  std::vector<int> piv_;
  std::vector<int> low_;  ///< per column: the last row of L that may be nonzero
  std::vector<int> top_;  ///< per column: the first row of U that is nonzero
  bool profile_valid_ = false;  ///< low_ and top_ bound every nonzero of the storage (after a factorization)
  std::vector<int> lowest_;     ///< per column: no nonzero below this row in any matrix filled (or empty)
  std::vector<int> last_;       ///< per row: no nonzero right of this column in any matrix filled (or empty)
  std::vector<int> row_end_;    ///< per row, during factor(): its last possibly nonzero column
  /// Column j of the storage, indexed by the row: column(j)[i] is entry (i, j), for i within the band.
  double* column(int j) { return ab_.data() + offset(0, j); }
  const double* column(int j) const { return ab_.data() + offset(0, j); }
};

}  // namespace towsim
