#include "towsim/integrate/band_lu.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace towsim {

void BandLu::resize(int n, int kl, int ku) {
  n_ = n;
  kl_ = kl;
  ku_ = ku;
  ld_ = 2 * kl + ku + 1;
  ab_.assign(static_cast<std::size_t>(ld_) * static_cast<std::size_t>(std::max(n, 0)), 0.0);
  piv_.assign(static_cast<std::size_t>(std::max(n, 0)), 0);
  low_.assign(static_cast<std::size_t>(std::max(n, 0)), 0);
  top_.assign(static_cast<std::size_t>(std::max(n, 0)), 0);
  row_end_.assign(static_cast<std::size_t>(std::max(n, 0)), 0);
  profile_valid_ = false;
}

void BandLu::clear() {
  if (!profile_valid_) {
    std::fill(ab_.begin(), ab_.end(), 0.0);
    return;
  }
  // Only the last factors' profile can hold nonzeros: rows top_[j] .. low_[j] of each column j.
  for (int j = 0; j < n_; ++j) std::fill(column(j) + top_[j], column(j) + low_[j] + 1, 0.0);
  profile_valid_ = false;
}

bool BandLu::factor() {
  profile_valid_ = false;  // until top_ is known again (a singular matrix leaves it stale)
  for (int j = 0; j < n_; ++j) {
    const double* cj = column(j);
    int low = j;
    const int from = std::min(n_ - 1, j + kl_);
    for (int i = lowest_.empty() ? from : std::min(from, lowest_[j]); i > j; --i)
      if (cj[i] != 0.0) {
        low = i;
        break;
      }
    low_[j] = low;
    top_[j] = j;
  }
  // Each row's last possibly nonzero column: from the promise, or the band's edge. The elimination of
  // column j fills the rows of its L up to the pivot row's end; an interchange swaps two rows' ends.
  for (int i = 0; i < n_; ++i) row_end_[i] = last_.empty() ? std::min(n_ - 1, i + ku_) : last_[i];
  // U gets kl + ku super-diagonals from the interchanges (LAPACK's bound ju); those rows of the storage
  // start at zero. Row j of U is final after step j, so each column's first nonzero row of U is the first
  // step that finds it so. The loops over a row run to its end, not to ju: the rest of the row is zero.
  int ju = 0;
  for (int j = 0; j < n_; ++j) {
    double* cj = column(j);
    const int km = low_[j] - j;
    int p = j;
    double big = std::abs(cj[j]);
    for (int i = j + 1; i <= j + km; ++i)
      if (std::abs(cj[i]) > big) {
        big = std::abs(cj[i]);
        p = i;
      }
    piv_[j] = p;
    if (big == 0.0) return false;
    ju = std::max(ju, std::min(j + ku_ + (p - j), n_ - 1));
    if (p != j) {
      const int end = std::min(ju, std::max(row_end_[j], row_end_[p]));
      for (int c = j; c <= end; ++c) {
        double* cc = column(c);
        std::swap(cc[p], cc[j]);
        if (cc[p] != 0.0) low_[c] = std::max(low_[c], p);
      }
      std::swap(row_end_[j], row_end_[p]);
    }
    const int end = std::min(ju, row_end_[j]);
    const double inv = 1.0 / cj[j];
    for (int i = j + 1; i <= j + km; ++i) {
      cj[i] *= inv;
      row_end_[i] = std::max(row_end_[i], end);
    }
    for (int c = j + 1; c <= end; ++c) {
      double* cc = column(c);
      const double u = cc[j];
      if (u == 0.0) continue;
      if (top_[c] > j) top_[c] = j;
      for (int i = j + 1; i <= j + km; ++i) cc[i] -= cj[i] * u;
      low_[c] = std::max(low_[c], j + km);
    }
  }
  profile_valid_ = true;
  return true;
}

void BandLu::solve(Eigen::Ref<Eigen::VectorXd> b) const {
  double* x = b.data();
  for (int j = 0; j < n_; ++j) {
    if (piv_[j] != j) std::swap(x[piv_[j]], x[j]);
    const double* cj = column(j);
    const double bj = x[j];
    for (int i = j + 1; i <= low_[j]; ++i) x[i] -= cj[i] * bj;
  }
  for (int j = n_ - 1; j >= 0; --j) {
    const double* cj = column(j);
    x[j] /= cj[j];
    const double bj = x[j];
    for (int i = top_[j]; i < j; ++i) x[i] -= cj[i] * bj;
  }
}

}  // namespace towsim
