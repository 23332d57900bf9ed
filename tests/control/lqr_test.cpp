#include "control/lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

#include "support/alloc_guard.hpp"

namespace {

using namespace stewart::control;
using stewart::params::kDefault;
using stewart::params::kPaper;

// Each axis of the double integrator with weights (n_p, n_v, o) has the closed-form
// continuous gain k_p = sqrt(n_p / o), k_v = sqrt(n_v / o + 2 k_p).
TEST(Lqr, ContinuousGainMatchesTheClosedFormPerAxis) {
  const LqrDesign d = design_lqr(kPaper, LqrKind::continuous);
  ASSERT_TRUE(d.ok()) << "iterations " << d.iterations;
  EXPECT_LT(d.residual, 1e-9);
  std::printf("care: %d iterations, residual %.3g\n", d.iterations, d.residual);
  for (int i = 0; i < 6; ++i) {
    const double o = kPaper.control.input_weight[i];
    const double kp = std::sqrt(kPaper.control.state_weight[i] / o);
    const double kv = std::sqrt(kPaper.control.state_weight[i + 6] / o + 2 * kp);
    EXPECT_NEAR(d.K(i, i), kp, 1e-9 * kp) << "axis " << i;
    EXPECT_NEAR(d.K(i, i + 6), kv, 1e-9 * kv) << "axis " << i;
    for (int j = 0; j < 12; ++j) {
      if (j != i && j != i + 6) {
        EXPECT_NEAR(d.K(i, j), 0.0, 1e-10) << "coupling " << i << "," << j;
      }
    }
  }
}

TEST(Lqr, DiscreteSolutionSatisfiesTheDare) {
  const LqrDesign d = design_lqr(kDefault, LqrKind::discrete);
  ASSERT_TRUE(d.ok());
  std::printf("dare: %d iterations, residual %.3g\n", d.iterations, d.residual);
  // X is O(10^2) here; its entries are recovered to ~1e-13 relative.
  EXPECT_LT(d.residual, 1e-9);
  // The sampled closed loop A_d - B_d K is stable.
  stewart::model::Mat12 a = stewart::model::Mat12::Identity();
  a.topRightCorner<6, 6>() = kDefault.dt_s * stewart::model::Mat6::Identity();
  Eigen::Matrix<double, 12, 6> b = Eigen::Matrix<double, 12, 6>::Zero();
  b.bottomRows<6>() = kDefault.dt_s * stewart::model::Mat6::Identity();
  const Eigen::EigenSolver<stewart::model::Mat12> eig(a - b * d.K);
  EXPECT_LT(eig.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(Lqr, DiscreteGainTendsToTheContinuousOneAsDtShrinks) {
  const auto& n = kDefault.control.state_weight;
  const auto& o = kDefault.control.input_weight;
  const LqrDesign c = design_lqr(n, o, 0.01, false);
  double previous = INFINITY;
  for (double dt : {0.04, 0.01, 0.0025, 0.000625}) {
    const LqrDesign d = design_lqr(n, o, dt, true);
    ASSERT_TRUE(d.ok()) << "dt " << dt;
    const double gap = (d.K - c.K).cwiseAbs().maxCoeff();
    std::printf("dt %.6f: |K_d - K_c| = %.3g\n", dt, gap);
    // First-order convergence: a quarter of the period, about a quarter of the gap.
    EXPECT_LT(gap, 0.4 * previous);
    previous = gap;
  }
  EXPECT_LT(previous, 0.02);
}

TEST(Riccati, RejectsBadInput) {
  Eigen::Matrix<double, 2, 2> a, q;
  a << 0, 1, 0, 0;
  q << 1, 0, 0, 1;
  Eigen::Matrix<double, 2, 1> b(0, 1);
  Eigen::Matrix<double, 1, 1> r;
  r << -1.0;  // not positive definite
  EXPECT_EQ((solve_care<2, 1>(a, b, q, r).status), RiccatiStatus::invalid_input);
  EXPECT_EQ((solve_dare<2, 1>(a, b, q, r).status), RiccatiStatus::invalid_input);
  r << 1.0;
  q(0, 1) = NAN;
  EXPECT_EQ((solve_care<2, 1>(a, b, q, r).status), RiccatiStatus::invalid_input);
  q(0, 1) = 0.5;  // not symmetric
  EXPECT_EQ((solve_dare<2, 1>(a, b, q, r).status), RiccatiStatus::invalid_input);
}

TEST(Riccati, UncontrollableUnstableSystemIsNotReportedAsSolved) {
  // x1' = x1 (unstable) is not reachable from u: no stabilising solution exists.
  Eigen::Matrix<double, 2, 2> a, q;
  a << 1, 0, 0, 0;
  q << 1, 0, 0, 1;
  Eigen::Matrix<double, 2, 1> b(0, 1);
  Eigen::Matrix<double, 1, 1> r;
  r << 1.0;
  const auto c = solve_care<2, 1>(a, b, q, r);
  EXPECT_FALSE(c.ok() && c.residual < 1e-6);
  Eigen::Matrix<double, 2, 2> ad;
  ad << 1.5, 0, 0, 0.5;
  const auto d = solve_dare<2, 1>(ad, b, q, r);
  EXPECT_FALSE(d.ok() && d.residual < 1e-6);
}

TEST(Lqr, DesignAllocatesNothing) {
  stewart::test::AllocGuard guard;
  const LqrDesign d = design_lqr(kDefault);
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace

namespace {
TEST(Lqr, ContinuousDesignAllocatesNothing) {
  stewart::test::AllocGuard guard;
  const LqrDesign d = design_lqr(kPaper, LqrKind::continuous);
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(guard.count(), 0U);
}
}  // namespace
