// model::positive_definite against matrices whose definiteness is known by construction
// (their eigenvalues are chosen), and against Eigen's pivoted LDLT where both are sure.
#include "model/linalg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>

namespace {

using stewart::model::positive_definite;

// Q diag(eigenvalues) Q^T with a random orthogonal Q (QR of a Gaussian matrix).
template <int N>
Eigen::Matrix<double, N, N> with_eigenvalues(const Eigen::Matrix<double, N, 1>& eigenvalues, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, N, N> m;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) m(i, j) = g(rng);
  }
  const Eigen::Matrix<double, N, N> q = Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(m).householderQ();
  const Eigen::Matrix<double, N, N> a = q * eigenvalues.asDiagonal() * q.transpose();
  return 0.5 * (a + a.transpose());
}

template <int N>
void check_known_spectra(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> log_eig(-9.0, 2.0);  // 1e-9 .. 100: the EKF's P spans ~1e-9 .. 1
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, N, 1> eig;
    for (int i = 0; i < N; ++i) eig(i) = std::pow(10.0, log_eig(rng));
    const Eigen::Matrix<double, N, N> pd = with_eigenvalues<N>(eig, rng);
    EXPECT_TRUE(positive_definite<N>(pd)) << N << "x" << N << " trial " << trial;
    // The same test by Eigen's pivoted LDLT agrees.
    const Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt(pd);
    EXPECT_TRUE(ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 0.0);

    // One eigenvalue negative, by as little as a thousandth of the smallest positive one's
    // scale above rounding: indefinite, whatever the others are.
    Eigen::Matrix<double, N, 1> neg = eig;
    const int k = trial % N;
    neg(k) = -std::max(1e-3 * eig.maxCoeff(), 1e-6);
    EXPECT_FALSE(positive_definite<N>(with_eigenvalues<N>(neg, rng))) << N << "x" << N << " trial " << trial;

    // Singular: a zero eigenvalue (large enough that rounding cannot make it clearly positive).
    Eigen::Matrix<double, N, 1> zero = Eigen::Matrix<double, N, 1>::Ones();
    zero(k) = 0.0;
    Eigen::Matrix<double, N, N> singular = Eigen::Matrix<double, N, N>::Zero();
    singular.diagonal() = zero;
    EXPECT_FALSE(positive_definite<N>(singular));
  }
}

TEST(PositiveDefinite, KnownSpectraFromOneToTwelve) {
  check_known_spectra<1>(1);
  check_known_spectra<2>(2);
  check_known_spectra<3>(3);
  check_known_spectra<6>(6);
  check_known_spectra<12>(12);
}

TEST(PositiveDefinite, NonFiniteEntriesAreNotPositiveDefinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j <= i; ++j) {
      for (double bad : {nan, inf, -inf}) {
        Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Identity();
        a(i, j) = bad;
        a(j, i) = bad;
        EXPECT_FALSE(positive_definite<12>(a)) << i << "," << j << " " << bad;
      }
    }
  }
}

TEST(PositiveDefinite, ReadsTheLowerTriangleAndNeedsEveryPivot) {
  // A negative or zero diagonal anywhere, the first or the last pivot included.
  for (int k = 0; k < 12; ++k) {
    Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Identity();
    a(k, k) = -1e-12;
    EXPECT_FALSE(positive_definite<12>(a)) << k;
    a(k, k) = 0.0;
    EXPECT_FALSE(positive_definite<12>(a)) << k;
  }
  // [[1, 2], [2, 1]] has eigenvalues 3 and -1: the second pivot is 1 - 4 < 0.
  Eigen::Matrix2d b;
  b << 1.0, 2.0, 2.0, 1.0;
  EXPECT_FALSE(positive_definite<2>(b));
  // Only the lower triangle is read: the same matrix with garbage above the diagonal.
  b(0, 1) = 1e300;
  EXPECT_FALSE(positive_definite<2>(b));
  Eigen::Matrix2d c;
  c << 2.0, -1e300, 1.0, 2.0;  // lower triangle [[2, .], [1, 2]]: eigenvalues 1 and 3
  EXPECT_TRUE(positive_definite<2>(c));
}

}  // namespace
