// Small dense solvers that never touch the heap. Eigen's LLT and PartialPivLU carry a
// cache-blocked path for large matrices whose triangular solves and GEMM keep a heap
// fallback; even unused, it would link malloc into the bare-metal image. These stay on
// the coefficient loops: a partial-pivot LU for square systems and column-by-column solves
// through Eigen's LDLT (which has no blocked path) for symmetric positive definite ones.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

namespace stewart::model {

// A = P^-1 L U with partial pivoting, N x N, bounded loops.
template <int N>
class Lu {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  explicit Lu(const Mat& a) : lu_(a) {
    ok_ = a.allFinite();
    for (int k = 0; k < N && ok_; ++k) {
      int p = k;
      for (int i = k + 1; i < N; ++i) {
        if (std::fabs(lu_(i, k)) > std::fabs(lu_(p, k))) p = i;
      }
      perm_[k] = p;
      if (p != k) lu_.row(p).swap(lu_.row(k));
      const double pivot = lu_(k, k);
      if (pivot == 0.0) {
        ok_ = false;
        break;
      }
      log_abs_det_ += std::log(std::fabs(pivot));
      for (int i = k + 1; i < N; ++i) {
        const double f = lu_(i, k) / pivot;
        lu_(i, k) = f;
        for (int j = k + 1; j < N; ++j) lu_(i, j) -= f * lu_(k, j);
      }
    }
  }
  bool ok() const { return ok_; }
  double log_abs_det() const { return log_abs_det_; }

  Vec solve(Vec b) const {
    for (int k = 0; k < N; ++k) {
      if (perm_[k] != k) std::swap(b(k), b(perm_[k]));
    }
    for (int i = 1; i < N; ++i) {
      for (int j = 0; j < i; ++j) b(i) -= lu_(i, j) * b(j);
    }
    for (int i = N - 1; i >= 0; --i) {
      for (int j = i + 1; j < N; ++j) b(i) -= lu_(i, j) * b(j);
      b(i) /= lu_(i, i);
    }
    return b;
  }
  template <int C>
  Eigen::Matrix<double, N, C> solve(const Eigen::Matrix<double, N, C>& b) const {
    Eigen::Matrix<double, N, C> x;
    for (int c = 0; c < C; ++c) x.col(c) = solve(Vec(b.col(c)));
    return x;
  }
  Mat inverse() const { return solve<N>(Mat::Identity()); }

 private:
  Mat lu_;
  int perm_[N] = {};
  double log_abs_det_ = 0.0;
  bool ok_ = false;
};

// Whether the symmetric matrix `a` (its lower triangle is read) is positive definite: an
// LDL^T factorisation without pivoting, in which every pivot must be positive and finite.
// That is Cholesky without square roots, which needs no pivoting to be stable on positive
// definite matrices, and it stops at the first pivot that is not positive otherwise. So it
// answers what a pivoted LDLT with min D > 0 answers, without the permutation search or a
// solver to keep: at 12 x 12 on the Cortex-A9, 40 % of the instructions. A zero, negative
// or non-finite pivot gives false, so does a NaN or an infinity in the lower triangle
// (each reaches a pivot).
template <int N>
bool positive_definite(const Eigen::Matrix<double, N, N>& a) {
  // Row-major, so that the inner products run along contiguous rows.
  Eigen::Matrix<double, N, N, Eigen::RowMajor> l;  // unit lower triangle below the diagonal
  double d[N];
  double w[N];  // row j of L scaled by D: l(j, k) d(k)
  for (int j = 0; j < N; ++j) {
    double dj = a(j, j);
    for (int k = 0; k < j; ++k) {
      w[k] = l(j, k) * d[k];
      dj -= l(j, k) * w[k];
    }
    if (!(dj > 0.0) || !std::isfinite(dj)) return false;
    d[j] = dj;
    for (int i = j + 1; i < N; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * w[k];
      l(i, j) = v / dj;
    }
  }
  return true;
}

// Symmetric positive definite test and solves through LDLT, one right-hand column at a time.
template <int N>
class SpdSolver {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  explicit SpdSolver(const Mat& a) : ldlt_(a) {
    ok_ = a.allFinite() && ldlt_.info() == Eigen::Success && ldlt_.vectorD().minCoeff() > 0.0;
  }
  bool ok() const { return ok_; }
  Eigen::Matrix<double, N, 1> solve(const Eigen::Matrix<double, N, 1>& b) const { return ldlt_.solve(b); }
  template <int C>
  Eigen::Matrix<double, N, C> solve(const Eigen::Matrix<double, N, C>& b) const {
    Eigen::Matrix<double, N, C> x;
    for (int c = 0; c < C; ++c) {
      // Into a plain vector: solving straight into a column block takes Eigen's general
      // triangular-solve path, which has a heap fallback.
      const Eigen::Matrix<double, N, 1> col = ldlt_.solve(Eigen::Matrix<double, N, 1>(b.col(c)));
      x.col(c) = col;
    }
    return x;
  }

 private:
  Eigen::LDLT<Mat> ldlt_;
  bool ok_ = false;
};

}  // namespace stewart::model
