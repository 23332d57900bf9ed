#include "trajectory/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "control/reference.hpp"

namespace {

using stewart::scenarios::Trajectory;
using stewart::scenarios::TrajectoryError;

std::string csv_of(double (*f)(double), double dt, int rows) {
  std::ostringstream s;
  s.precision(17);
  s << "t,x,y,z,roll,pitch,yaw\n";
  for (int i = 0; i < rows; ++i) {
    const double t = i * dt;
    s << t << "," << f(t) << ",0,0.35,0,0,0\n";
  }
  return s.str();
}

TEST(Trajectory, InterpolatingSplineReproducesASmoothSignal) {
  Trajectory tr;
  TrajectoryError err;
  ASSERT_TRUE(tr.parse(csv_of([](double t) { return 0.05 * std::sin(t); }, 0.05, 201), 0.0, err)) << err.message;
  EXPECT_EQ(tr.rows(), 201U);
  // Natural-spline error on sin with h = 0.05: ~h^4/384 |f''''| in the value, h^2 in the
  // second derivative away from the free ends; check the middle of the record.
  for (double t = 1.0; t < 9.0; t += 0.0173) {
    const auto r = tr.sample(t);
    EXPECT_NEAR(r.q(0), 0.05 * std::sin(t), 1e-8);
    EXPECT_NEAR(r.qdot(0), 0.05 * std::cos(t), 1e-6);
    EXPECT_NEAR(r.qddot(0), -0.05 * std::sin(t), 1e-4);
    EXPECT_DOUBLE_EQ(r.q(2), 0.35);
  }
}

TEST(Trajectory, SmoothingRemovesNoiseFromTheDerivatives) {
  // A ramp with +-1 mm of alternating noise: interpolation differentiates the noise, the
  // smoothing spline recovers the slope.
  std::ostringstream s;
  s << "t,x,y,z,roll,pitch,yaw\n";
  for (int i = 0; i < 200; ++i) {
    const double t = i * 0.01;
    s << t << "," << 0.02 * t + ((i % 2) != 0 ? 1e-3 : -1e-3) << ",0,0.35,0,0,0\n";
  }
  Trajectory raw, smooth;
  TrajectoryError err;
  ASSERT_TRUE(raw.parse(s.str(), 0.0, err));
  ASSERT_TRUE(smooth.parse(s.str(), 1e-4, err));
  double raw_dev = 0.0, smooth_dev = 0.0;
  for (double t = 0.3; t < 1.7; t += 0.005) {
    raw_dev = std::fmax(raw_dev, std::fabs(raw.sample(t).qdot(0) - 0.02));
    smooth_dev = std::fmax(smooth_dev, std::fabs(smooth.sample(t).qdot(0) - 0.02));
  }
  EXPECT_GT(raw_dev, 0.1);
  EXPECT_LT(smooth_dev, 0.01);
}

TEST(Trajectory, OutsideTheRecordItHoldsAtRest) {
  Trajectory tr;
  TrajectoryError err;
  ASSERT_TRUE(tr.parse(csv_of([](double t) { return t; }, 0.1, 10), 0.0, err));
  const auto before = tr.sample(-1.0), after = tr.sample(99.0);
  EXPECT_NEAR(before.q(0), 0.0, 1e-12);
  EXPECT_NEAR(after.q(0), 0.9, 1e-12);
  EXPECT_EQ(after.qdot, stewart::model::Vec6::Zero());
}

struct Bad {
  const char* csv;
  int line;
  const char* fragment;
};

TEST(Trajectory, MalformedFilesAreRejectedWithTheLineNumber) {
  const Bad cases[] = {
      {"", 0, "empty file"},
      {"t,x,y,z\n0,0,0,0\n", 1, "header"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,0,0.3,0,0\n", 3, "7 fields"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,abc,0.3,0,0,0\n", 3, "'abc'"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,nan,0.3,0,0,0\n", 3, "finite"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,1e999,0.3,0,0,0\n", 3, "finite"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0,0,0,0.3,0,0,0\n", 3, "increase"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,0,0.3,0,0,0,\n", 3, "found 8"},
      {"t,x,y,z,roll,pitch,yaw\n0,0,0,0.3,0,0,0\n0.1,0,0,0.3,0,0,0\n", 3, "at least 4"},
  };
  for (const Bad& b : cases) {
    Trajectory tr;
    TrajectoryError err;
    EXPECT_FALSE(tr.parse(b.csv, 0.0, err)) << b.csv;
    EXPECT_EQ(err.line, b.line) << b.csv << " -> " << err.message;
    EXPECT_NE(err.message.find(b.fragment), std::string::npos) << err.message;
    EXPECT_EQ(tr.rows(), 0U) << "a rejected file leaves nothing behind";
  }
  Trajectory tr;
  TrajectoryError err;
  EXPECT_FALSE(tr.parse(csv_of([](double t) { return t; }, 0.1, 10), -1.0, err));
  EXPECT_FALSE(tr.load("/nonexistent/file.csv", 0.0, err));
  EXPECT_NE(err.message.find("cannot open"), std::string::npos);
}

TEST(Trajectory, CommentsBlankLinesAndSpacesAreAccepted) {
  Trajectory tr;
  TrajectoryError err;
  EXPECT_TRUE(
      tr.parse("# made by hand\nt, x, y, z, roll, pitch, yaw\n\n0, 0, 0, 0.3, 0, 0, 0\r\n"
               "1,0,0,0.3,0,0,0\n2,0,0,0.3,0,0,0\n# end\n3,0,0,0.3,0,0,0\n",
               0.0, err))
      << err.line << ": " << err.message;
  EXPECT_EQ(tr.rows(), 4U);
}

}  // namespace

namespace {

// The host streams a trajectory file into the firmware's bounded queue a few points ahead
// of the time being tracked; what the controller sees must match the spline.
TEST(Trajectory, StreamedIntoTheFirmwareGeneratorItMatchesTheSpline) {
  std::ostringstream s;
  s.precision(17);
  s << "t,x,y,z,roll,pitch,yaw\n";
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.25 * i;
    s << t << "," << 0.03 * std::sin(0.8 * t) << "," << 0.02 * std::cos(0.5 * t) << ",0.38," << 0.1 * std::sin(t)
      << ",0," << 0.05 * t << "\n";
  }
  Trajectory tr;
  TrajectoryError err;
  ASSERT_TRUE(tr.parse(s.str(), 0.0, err)) << err.message;
  stewart::control::ReferenceGenerator gen;
  gen.start(stewart::control::Scenario::stream, tr.sample(0.0).q);
  constexpr double kPointDt = 0.02;  // points every 20 ms, up to 16 ahead
  double next_point = 0.0;
  double worst_q = 0.0, worst_qdot = 0.0;
  for (int k = 0; k <= 990; ++k) {  // to 9.9 s: the record ends at 10 s
    const double t = 0.01 * k;
    while (next_point <= tr.end_s() && next_point < t + 16 * kPointDt &&
           gen.queued() < stewart::control::ReferenceGenerator::kStreamCapacity) {
      ASSERT_TRUE(gen.push(tr.sample(next_point)));
      next_point += kPointDt;
    }
    const auto got = gen.sample(t);
    const auto want = tr.sample(t);
    worst_q = std::fmax(worst_q, (got.q - want.q).cwiseAbs().maxCoeff());
    worst_qdot = std::fmax(worst_qdot, (got.qdot - want.qdot).cwiseAbs().maxCoeff());
    EXPECT_FALSE(gen.starved()) << "t " << t;
  }
  // Hermite between exact samples of a smooth spline: error ~ h^4 |q''''| / 384 with
  // h = 20 ms, far below a micrometre; rates ~ h^3.
  EXPECT_LT(worst_q, 1e-7);
  EXPECT_LT(worst_qdot, 1e-5);
}

}  // namespace
