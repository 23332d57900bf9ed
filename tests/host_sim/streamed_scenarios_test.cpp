#include "scenarios/streamed_scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/profile.hpp"
#include "runtime/command_check.hpp"
#include "trajectory/trajectory.hpp"

namespace {

using stewart::model::Vec6;
using stewart::scenarios::random_trajectory;
using stewart::scenarios::RandomTrajectory;
using stewart::scenarios::RandomTrajectorySpec;
using stewart::scenarios::Trajectory;
using stewart::scenarios::TrajectoryError;
namespace params = stewart::params;
namespace model = stewart::model;

// What the firmware judges too_fast against.
double loaded_speed_m_s(const params::Profile& p) { return stewart::runtime::make_command_limits(p).max_leg_speed_m_s; }

// The figures of the trajectory as the firmware receives it: the spline through the rows,
// sampled at the slow loop's period.
struct Figures {
  double peak_leg_speed_m_s = 0.0;
  double min_margin_m = 1e9;
  Vec6 range = Vec6::Zero();
};

Figures figures_of(const params::Profile& p, const Trajectory& tr) {
  Figures f;
  const model::JointGeometry g = model::make_geometry(p.geometry);
  Vec6 lo = Vec6::Constant(1e9), hi = Vec6::Constant(-1e9);
  model::Legs legs;
  Vec6 last = Vec6::Zero();
  for (double t = tr.start_s(); t <= tr.end_s(); t += 0.01) {
    const Vec6 q = tr.sample(t).q;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    model::inverse_kinematics(g, q, legs);
    for (int i = 0; i < 6; ++i) {
      const double s = legs.length_m(i);
      f.min_margin_m = std::fmin(f.min_margin_m, std::fmin(s - g.leg_min_m, g.leg_max_m - s));
      if (t > tr.start_s()) f.peak_leg_speed_m_s = std::fmax(f.peak_leg_speed_m_s, std::fabs(s - last(i)) / 0.01);
    }
    last = legs.length_m;
  }
  f.range = hi - lo;
  return f;
}

TEST(RandomTrajectory, StartsAtHomeAtRestMovesEveryAxisAndStaysInsideTheStrokeAndSpeed) {
  const params::Profile& p = params::kDefault;
  const RandomTrajectorySpec spec;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const RandomTrajectory rt = random_trajectory(p, seed, spec);
    ASSERT_FALSE(rt.csv.empty());
    Trajectory tr;
    TrajectoryError err;
    ASSERT_TRUE(tr.parse(rt.csv, 0.0, err)) << err.message;
    EXPECT_NEAR(tr.end_s(), spec.duration_s, 1e-9);
    // Where a calibration leaves the platform, at rest: a stream from it needs no lead-in.
    const auto start = tr.sample(0.0);
    EXPECT_LT((start.q - model::home_pose(p.geometry)).cwiseAbs().maxCoeff(), 1e-12) << seed;
    EXPECT_LT(start.qdot.cwiseAbs().maxCoeff(), 1e-3) << seed;
    const Figures f = figures_of(p, tr);
    // The spline between the 50 ms rows may exceed the rows' bounds by a hair: 2 %.
    EXPECT_LE(f.peak_leg_speed_m_s, 1.02 * spec.speed_fraction * loaded_speed_m_s(p)) << seed;
    EXPECT_GE(f.min_margin_m, 0.98 * spec.stroke_margin_m) << seed;
    // Every axis moves: at least a tenth of its largest excursion, peak to peak.
    for (int a = 0; a < 6; ++a) EXPECT_GT(f.range(a), 0.1 * spec.amplitude_max(a)) << "seed " << seed << " axis " << a;
    EXPECT_GT(rt.scale, 0.0);
    EXPECT_LE(rt.scale, 1.0);
  }
}

TEST(RandomTrajectory, IsTheSameForASeedAndDiffersBetweenSeeds) {
  const RandomTrajectorySpec spec;
  EXPECT_EQ(random_trajectory(params::kDefault, 7, spec).csv, random_trajectory(params::kDefault, 7, spec).csv);
  EXPECT_NE(random_trajectory(params::kDefault, 7, spec).csv, random_trajectory(params::kDefault, 8, spec).csv);
}

TEST(RandomTrajectory, TooLargeAnExcursionIsScaledDownToTheLimits) {
  RandomTrajectorySpec spec;
  spec.amplitude_max *= 10.0;  // far beyond the stroke
  const RandomTrajectory rt = random_trajectory(params::kDefault, 3, spec);
  ASSERT_FALSE(rt.csv.empty());
  EXPECT_LT(rt.scale, 0.5);
  // One of the two limits is what stopped the scale.
  const double speed_left = spec.speed_fraction * loaded_speed_m_s(params::kDefault) - rt.peak_leg_speed_m_s;
  const double margin_left = rt.min_stroke_margin_m - spec.stroke_margin_m;
  EXPECT_GE(speed_left, 0.0);
  EXPECT_GE(margin_left, 0.0);
  EXPECT_LT(std::fmin(speed_left / loaded_speed_m_s(params::kDefault), margin_left / spec.stroke_margin_m), 1e-3);
}

TEST(RandomTrajectory, ASpecWithoutMeaningGivesNothing) {
  const auto empty = [](RandomTrajectorySpec s) { return random_trajectory(params::kDefault, 1, s).csv.empty(); };
  RandomTrajectorySpec s;
  s.duration_s = 0.0;
  EXPECT_TRUE(empty(s));
  s = RandomTrajectorySpec{};
  s.f_min_hz = 0.5;
  s.f_max_hz = 0.1;
  EXPECT_TRUE(empty(s));
  s = RandomTrajectorySpec{};
  s.components = 0;
  EXPECT_TRUE(empty(s));
  s = RandomTrajectorySpec{};
  s.amplitude_max(2) = std::nan("");
  EXPECT_TRUE(empty(s));
  s = RandomTrajectorySpec{};
  s.sample_s = -0.05;
  EXPECT_TRUE(empty(s));
  EXPECT_FALSE(empty(RandomTrajectorySpec{}));
}

}  // namespace

// The multisine: every line a harmonic of the period, no two axes sharing one, every axis
// with lines across the band; inside the stroke and the speed as the random scenario is; the
// same every time; nothing for a spec out of its ranges.
TEST(Multisine, ZipsHarmonicsOverTheAxesInsideTheStrokeAndSpeed) {
  using stewart::scenarios::Multisine;
  using stewart::scenarios::multisine_trajectory;
  using stewart::scenarios::MultisineSpec;
  const params::Profile& p = params::kDefault;
  const MultisineSpec spec;
  const Multisine ms = multisine_trajectory(p, spec);
  ASSERT_FALSE(ms.csv.empty());
  std::vector<double> all;
  for (int a = 0; a < 6; ++a) {
    ASSERT_GE(ms.lines_hz[a].size(), 8U) << a;
    EXPECT_LT(ms.lines_hz[a].front(), 0.5) << a;  // low lines and high ones on every axis
    EXPECT_GT(ms.lines_hz[a].back(), 4.0) << a;
    for (const double f : ms.lines_hz[a]) {
      const double k = f * spec.period_s;
      EXPECT_NEAR(k, std::round(k), 1e-9) << "axis " << a << " line " << f;
      all.push_back(f);
    }
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end()) << "a line on two axes";
  Trajectory tr;
  TrajectoryError err;
  ASSERT_TRUE(tr.parse(ms.csv, 0.0, err)) << err.message;
  EXPECT_NEAR(tr.end_s(), spec.period_s * spec.periods, 1e-9);
  EXPECT_LT((tr.sample(0.0).q - model::home_pose(p.geometry)).cwiseAbs().maxCoeff(), 1e-12);
  const Figures f = figures_of(p, tr);
  EXPECT_LE(f.peak_leg_speed_m_s, 1.02 * spec.speed_fraction * loaded_speed_m_s(p));
  EXPECT_GE(f.min_margin_m, 0.98 * spec.stroke_margin_m);
  EXPECT_GT(ms.scale, 0.0);
  EXPECT_LE(ms.scale, 1.0);
  EXPECT_EQ(multisine_trajectory(p, spec).csv, ms.csv);

  // One axis alone: all the lines are its own.
  MultisineSpec z = spec;
  z.axes = 1U << 2;
  const Multisine mz = multisine_trajectory(p, z);
  ASSERT_FALSE(mz.csv.empty());
  for (int a = 0; a < 6; ++a) EXPECT_EQ(mz.lines_hz[a].empty(), a != 2) << a;

  const auto empty = [&](MultisineSpec s) { return multisine_trajectory(p, s).csv.empty(); };
  MultisineSpec s = spec;
  s.periods = 1;  // nothing left after the fade
  EXPECT_TRUE(empty(s));
  s = spec;
  s.axes = 0;
  EXPECT_TRUE(empty(s));
  s = spec;
  s.f_max_hz = s.f_min_hz;
  EXPECT_TRUE(empty(s));
  s = spec;
  s.amplitude_max(4) = std::nan("");
  EXPECT_TRUE(empty(s));
}
