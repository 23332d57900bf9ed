#include "control/lqr.hpp"
#include "params/controllers/fl_lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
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

LqrWeights weights(const double (&n)[12], const double (&o)[6]) {
  LqrWeights w;
  for (int i = 0; i < 12; ++i) w.state[i] = n[i];
  for (int i = 0; i < 6; ++i) w.input[i] = o[i];
  return w;
}

// A design an axis per step is the design at once, bit for bit, for either kind, in six steps.
LqrDesign redesign(const double (&n)[12], const double (&o)[6], double dt_s, bool discrete, int& steps) {
  LqrRedesign r;
  r.start(weights(n, o), dt_s, discrete);
  steps = 0;
  while (r.busy() && steps < 200) {
    r.step();
    ++steps;
  }
  return r.result();
}

TEST(LqrRedesign, GivesTheDesignAtOnceBitForBit) {
  for (const stewart::params::Profile* p : {&kDefault, &kPaper}) {
    const LqrDesign once = design_lqr(*p);
    int steps = 0;
    const LqrDesign stepped =
        redesign(p->control.state_weight, p->control.input_weight, p->dt_s, p->control.discrete_lqr, steps);
    ASSERT_TRUE(stepped.ok()) << p->name;
    EXPECT_TRUE(stepped.K == once.K) << p->name;
    EXPECT_EQ(stepped.residual, once.residual) << p->name;
    EXPECT_EQ(stepped.iterations, once.iterations) << p->name;
    EXPECT_EQ(steps, 6) << p->name;
    std::printf("%s: %d steps\n", p->name, steps);
  }
}

// Every corner of the parameters' ranges (each of pose, rate and input weights at its least
// or its most, with the others at theirs) designs a stabilising gain in at most 40
// iterations, either kind: the bound params/controllers/fl_lqr.hpp states.
TEST(LqrRedesign, EveryCornerOfTheWeightsRangesConverges) {
  const double lo = stewart::params::kLqrWeightMin;
  const double hi = stewart::params::kLqrWeightMax;
  int worst = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double n[12];
    double o[6];
    for (int i = 0; i < 6; ++i) {
      n[i] = (corner & 1) != 0 ? hi : lo;
      n[i + 6] = (corner & 2) != 0 ? hi : lo;
      o[i] = (corner & 4) != 0 ? hi : lo;
    }
    for (bool discrete : {true, false}) {
      int steps = 0;
      const LqrDesign d = redesign(n, o, 0.01, discrete, steps);
      ASSERT_TRUE(d.ok()) << "corner " << corner << (discrete ? " dare" : " care");
      EXPECT_LE(d.iterations, 40) << "corner " << corner;
      worst = std::max(worst, d.iterations);
      if (discrete) {
        stewart::model::Mat12 a = stewart::model::Mat12::Identity();
        a.topRightCorner<6, 6>() = 0.01 * stewart::model::Mat6::Identity();
        Eigen::Matrix<double, 12, 6> b = Eigen::Matrix<double, 12, 6>::Zero();
        b.bottomRows<6>() = 0.01 * stewart::model::Mat6::Identity();
        const Eigen::EigenSolver<stewart::model::Mat12> eig(a - b * d.K);
        EXPECT_LT(eig.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << "corner " << corner;
      }
    }
  }
  std::printf("most iterations at a corner: %d\n", worst);
}

// Weights that are not a design (not finite, or O not positive) fail at their axis, with the
// reason.
TEST(LqrRedesign, UnfitWeightsFailWithTheirReason) {
  double n[12];
  double o[6];
  for (double& v : n) v = 1.0;
  for (double& v : o) v = 1.0;
  o[2] = -1.0;
  LqrRedesign r;
  r.start(weights(n, o), 0.01, true);
  EXPECT_EQ(r.step(), LqrRedesign::State::designing);
  EXPECT_EQ(r.step(), LqrRedesign::State::designing);
  EXPECT_EQ(r.step(), LqrRedesign::State::failed);  // axis 2
  EXPECT_EQ(r.result().status, RiccatiStatus::invalid_input);
  EXPECT_EQ(r.step(), LqrRedesign::State::failed);  // nothing more to do
  o[2] = 1.0;
  n[4 + 6] = NAN;
  r.start(weights(n, o), 0.01, false);
  int steps = 0;
  while (r.busy() && steps < 10) {
    r.step();
    ++steps;
  }
  EXPECT_EQ(r.state(), LqrRedesign::State::failed);
  EXPECT_EQ(steps, 5);  // axis 4's rate weight
}

// The 12-state equation's solution is the axes' blocks: the DARE and the CARE solved whole
// give the gain the axes give, to rounding.
TEST(Lqr, TheAxesAreTheWholeEquationsBlocks) {
  for (bool discrete : {true, false}) {
    using stewart::model::Mat12;
    const auto& w = kDefault.control;
    Mat12 a = Mat12::Zero();
    a.topRightCorner<6, 6>().setIdentity();
    Eigen::Matrix<double, 12, 6> b = Eigen::Matrix<double, 12, 6>::Zero();
    b.bottomRows<6>().setIdentity();
    Mat12 n = Mat12::Zero();
    stewart::model::Mat6 o = stewart::model::Mat6::Zero();
    for (int i = 0; i < 12; ++i) n(i, i) = w.state_weight[i];
    for (int i = 0; i < 6; ++i) o(i, i) = w.input_weight[i];
    const double dt = kDefault.dt_s;
    const RiccatiResult<12, 6> whole = discrete ? solve_dare<12, 6>(Mat12::Identity() + dt * a, dt * b, n * dt, o * dt)
                                                : solve_care<12, 6>(a, b, n, o);
    ASSERT_TRUE(whole.ok());
    const LqrDesign axes = design_lqr(w.state_weight, w.input_weight, dt, discrete);
    ASSERT_TRUE(axes.ok());
    const double gap = (whole.K - axes.K).cwiseAbs().maxCoeff();
    std::printf("%s: whole against axes %.3g\n", discrete ? "dare" : "care", gap);
    EXPECT_LT(gap, 1e-9 * axes.K.cwiseAbs().maxCoeff());
  }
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
