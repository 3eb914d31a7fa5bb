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
  profile_valid_ = false;
}

void BandLu::clear() {
  if (!profile_valid_) {
    std::fill(ab_.begin(), ab_.end(), 0.0);
    return;
  }
  // Only the last factors' profile can hold nonzeros: rows top_[j] .. low_[j] of each column j.
  for (int j = 0; j < n_; ++j) {
    double* col = ab_.data() + static_cast<std::size_t>(j) * ld_ + kl_ + ku_ - j;
    std::fill(col + top_[j], col + low_[j] + 1, 0.0);
  }
  profile_valid_ = false;
}

bool BandLu::factor() {
  profile_valid_ = false;  // until top_ is known again (a singular matrix leaves it stale)
  for (int j = 0; j < n_; ++j) {
    int low = j;
    for (int i = std::min(n_ - 1, j + kl_); i > j; --i)
      if (at(i, j) != 0.0) {
        low = i;
        break;
      }
    low_[j] = low;
  }
  // U gets kl + ku super-diagonals from the interchanges; those rows of the storage start at zero.
  int ju = 0;
  for (int j = 0; j < n_; ++j) {
    const int km = low_[j] - j;
    int p = j;
    double big = std::abs(at(j, j));
    for (int i = j + 1; i <= j + km; ++i)
      if (std::abs(at(i, j)) > big) {
        big = std::abs(at(i, j));
        p = i;
      }
    piv_[j] = p;
    if (big == 0.0) return false;
    ju = std::max(ju, std::min(j + ku_ + (p - j), n_ - 1));
    if (p != j)
      for (int c = j; c <= ju; ++c) {
        std::swap(at(p, c), at(j, c));
        if (at(p, c) != 0.0) low_[c] = std::max(low_[c], p);
      }
    const double inv = 1.0 / at(j, j);
    for (int i = j + 1; i <= j + km; ++i) at(i, j) *= inv;
    for (int c = j + 1; c <= ju; ++c) {
      const double u = at(j, c);
      if (u == 0.0) continue;
      for (int i = j + 1; i <= j + km; ++i) at(i, c) -= at(i, j) * u;
      low_[c] = std::max(low_[c], j + km);
    }
  }
  for (int j = 0; j < n_; ++j) {
    int top = j;
    for (int i = std::max(0, j - kl_ - ku_); i < j; ++i)
      if (get(i, j) != 0.0) {
        top = i;
        break;
      }
    top_[j] = top;
  }
  profile_valid_ = true;
  return true;
}

void BandLu::solve(Eigen::Ref<Eigen::VectorXd> b) const {
  for (int j = 0; j < n_; ++j) {
    if (piv_[j] != j) std::swap(b[piv_[j]], b[j]);
    const double bj = b[j];
    for (int i = j + 1; i <= low_[j]; ++i) b[i] -= get(i, j) * bj;
  }
  for (int j = n_ - 1; j >= 0; --j) {
    b[j] /= get(j, j);
    const double bj = b[j];
    for (int i = top_[j]; i < j; ++i) b[i] -= get(i, j) * bj;
  }
}

}  // namespace towsim
