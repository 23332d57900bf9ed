#include "control/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart::control;
using stewart::model::Vec6;

using stewart::test::make_pose;

TEST(Reference, StepScenarioFollowsThePaper) {
  ReferenceGenerator g;
  g.start(Scenario::step, Vec6::Zero());
  EXPECT_EQ(g.duration_s(), 60.0);
  EXPECT_EQ(g.sample(5).q, make_pose(0, 0, 0.4, 0, 0, 0));
  EXPECT_EQ(g.sample(10).q, make_pose(0.075, 0, 0.4, 0, 0, 0));
  EXPECT_EQ(g.sample(25).q, make_pose(0, 0.075, 0.4, 0, 0, 0));
  EXPECT_EQ(g.sample(35).q, make_pose(0, 0, 0.4, 0.15, 0, 0));
  EXPECT_EQ(g.sample(45).q, make_pose(0, 0, 0.4, 0, 0.15, 0));
  EXPECT_EQ(g.sample(60).q, make_pose(0, 0, 0.4, 0, 0, 0.15));
  EXPECT_EQ(g.sample(33).qdot, Vec6::Zero());
}

TEST(Reference, SineHasConsistentDerivatives) {
  ReferenceGenerator g;
  g.start(Scenario::sine, Vec6::Zero());
  EXPECT_EQ(g.duration_s(), 20.0);
  for (double t = 0.0; t < 20.0; t += 0.37) {
    const Reference a = g.sample(t - 1e-5), b = g.sample(t + 1e-5), r = g.sample(t);
    EXPECT_LT(((b.q - a.q) / 2e-5 - r.qdot).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(((b.qdot - a.qdot) / 2e-5 - r.qddot).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_DOUBLE_EQ(r.q(2), 0.4);
    EXPECT_DOUBLE_EQ(r.qdot(2), 0.0);
  }
  g.start(Scenario::sine_paper, Vec6::Zero());
  EXPECT_DOUBLE_EQ(g.sample(3.0).qdot(2), 0.4);  // eq. 17 as printed
  EXPECT_DOUBLE_EQ(g.sample(3.0).q(2), 0.4);
}

TEST(Reference, HoldStaysAtRest) {
  ReferenceGenerator g;
  const Vec6 home = make_pose(0.01, 0, 0.33, 0, 0.02, 0);
  g.start(Scenario::hold, home);
  EXPECT_EQ(g.sample(123.0).q, home);
  EXPECT_EQ(g.sample(123.0).qdot, Vec6::Zero());
  EXPECT_TRUE(std::isinf(g.duration_s()));
}

TEST(Reference, ParsesScenarioNames) {
  Scenario s = Scenario::hold;
  EXPECT_TRUE(parse_scenario("sine-paper", s));
  EXPECT_EQ(s, Scenario::sine_paper);
  EXPECT_TRUE(parse_scenario("step", s));
  EXPECT_EQ(s, Scenario::step);
  EXPECT_FALSE(parse_scenario("sine_paper", s));
  EXPECT_FALSE(parse_scenario(nullptr, s));
  EXPECT_EQ(s, Scenario::step) << "a failed parse leaves the output alone";
}

Reference point(double t, double x, double xdot) {
  Reference r{t, Vec6::Zero(), Vec6::Zero(), Vec6::Zero()};
  r.q(0) = x;
  r.q(2) = 0.35;
  r.qdot(0) = xdot;
  return r;
}

TEST(Reference, StreamInterpolatesWithHermiteAndHoldsWhenStarved) {
  ReferenceGenerator g;
  const Vec6 home = make_pose(0, 0, 0.32, 0, 0, 0);
  g.start(Scenario::stream, home);
  EXPECT_EQ(g.sample(0.0).q, home);
  EXPECT_TRUE(g.starved());
  // x(t) = t^2 sampled with exact derivatives: a cubic Hermite reproduces it exactly.
  for (int k = 0; k <= 10; ++k) ASSERT_TRUE(g.push(point(0.1 * k, 0.01 * k * k, 0.2 * k)));
  for (double t = 0.0; t <= 0.95; t += 0.013) {
    const Reference r = g.sample(t);
    EXPECT_NEAR(r.q(0), t * t, 1e-12);
    EXPECT_NEAR(r.qdot(0), 2 * t, 1e-10);
    EXPECT_FALSE(g.starved());
  }
  EXPECT_LE(g.queued(), 2);  // consumed points are dropped
  const Reference end = g.sample(5.0);
  EXPECT_TRUE(g.starved());
  EXPECT_NEAR(end.q(0), 1.0, 1e-12);
  EXPECT_EQ(end.qdot, Vec6::Zero());
}

TEST(Reference, StreamRejectsBadPointsAndChangesNothing) {
  ReferenceGenerator g;
  g.start(Scenario::step, Vec6::Zero());
  EXPECT_FALSE(g.push(point(0, 0, 0))) << "only a stream takes points";
  g.start(Scenario::stream, Vec6::Zero());
  ASSERT_TRUE(g.push(point(1.0, 0, 0)));
  EXPECT_FALSE(g.push(point(1.0, 0, 0))) << "time must increase";
  EXPECT_FALSE(g.push(point(0.5, 0, 0)));
  Reference bad = point(2.0, 0, 0);
  bad.qddot(3) = NAN;
  EXPECT_FALSE(g.push(bad));
  bad = point(NAN, 0, 0);
  EXPECT_FALSE(g.push(bad));
  EXPECT_EQ(g.queued(), 1);
  for (int k = 0; k < ReferenceGenerator::kStreamCapacity - 1; ++k) ASSERT_TRUE(g.push(point(2.0 + k, 0, 0)));
  EXPECT_FALSE(g.push(point(1000.0, 0, 0))) << "full";
  EXPECT_EQ(g.queued(), ReferenceGenerator::kStreamCapacity);
}

TEST(Reference, SamplingAllocatesNothing) {
  ReferenceGenerator g;
  g.start(Scenario::stream, Vec6::Zero());
  stewart::test::AllocGuard guard;
  for (int k = 0; k < 10; ++k) g.push(point(0.1 * k, 0, 0));
  for (int k = 0; k < 10; ++k) g.sample(0.05 * k);
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
