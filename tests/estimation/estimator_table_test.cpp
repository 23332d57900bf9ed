// The estimator table (estimation/estimator_table.hpp) and its bank: ids are rows, names
// parse back, the EKF behind the bank is the EKF bit for bit, and selecting one starts it
// from its init while the other keeps its own state.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "estimation/ekf.hpp"
#include "estimation/estimator_bank.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/param_table.hpp"

namespace {

using namespace stewart;
using namespace stewart::estimation;

TEST(EstimatorTable, IdsAreRowsAndNamesParseBack) {
  ASSERT_GE(kEstimatorCount, 2U);
  for (std::size_t i = 0; i < kEstimatorCount; ++i) {
    const EstimatorInfo& e = kEstimatorTable[i];
    EXPECT_EQ(static_cast<std::size_t>(e.id), i);
    EXPECT_GT(std::strlen(e.about), 20U) << e.name;
    EstimatorId back{};
    ASSERT_TRUE(parse_estimator(e.name, back)) << e.name;
    EXPECT_EQ(back, e.id);
    EXPECT_STREQ(estimator_name(e.id), e.name);
    EXPECT_EQ(estimator_info(static_cast<std::uint8_t>(i)), &e);
  }
  EstimatorId unchanged = EstimatorId::complementary;
  EXPECT_FALSE(parse_estimator("no-such-estimator", unchanged));
  EXPECT_FALSE(parse_estimator(nullptr, unchanged));
  EXPECT_EQ(unchanged, EstimatorId::complementary);
  EXPECT_FALSE(is_estimator(static_cast<std::uint8_t>(kEstimatorCount)));
  EXPECT_EQ(estimator_info(255), nullptr);
}

// Every estimator parameter is a row of the parameter table in its estimator's block, with
// its default, settable when not running.
TEST(EstimatorTable, ParametersAreRowsOfTheParameterTable) {
  const params::RuntimeParams v = params::default_runtime_params(params::kDefault);
  const params::ParamInfo* gain = params::find_param("cf_pose_gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->id, estimator_param_id(EstimatorId::complementary, 0));
  EXPECT_EQ(gain->modes, params::kNotRunning);
  EXPECT_DOUBLE_EQ(gain->get(v), v.estimators.complementary.pose_gain);
  const params::ParamInfo* gate = params::find_param("cf_tilt_gate_rad");
  ASSERT_NE(gate, nullptr);
  EXPECT_EQ(gate->id, estimator_param_id(EstimatorId::complementary, 4));
}

struct Inputs {
  model::JointGeometry g = model::make_geometry(params::kDefault.geometry);
  std::mt19937_64 rng{5};
  Measurements at(const model::Vec6& q) {
    model::Legs legs;
    model::inverse_kinematics(g, q, legs);
    Measurements z;
    std::normal_distribution<double> n(0.0, 1e-4);
    for (int i = 0; i < 6; ++i) z.legs_m(i) = legs.length_m(i) + n(rng);
    z.euler_rad = q.tail<3>();
    z.body_rate_rad_s = model::Vec3(n(rng), n(rng), n(rng));
    z.has_legs = z.has_euler = z.has_rates = true;
    return z;
  }
};

TEST(EstimatorBank, TheEkfBehindItIsTheEkfBitForBit) {
  const params::RuntimeParams v = params::default_runtime_params(params::kDefault);
  const EstimatorSetup s{params::kDefault, v.estimation, 0.0075, v.estimators};
  EstimatorBank bank(s);
  EkfConfig c = make_ekf_config(params::kDefault, v.estimation);
  c.leg_delay_s = 0.0075;
  Ekf bare(c);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  Inputs in;
  const Measurements z0 = in.at(home);
  ASSERT_EQ(bank.init(z0.legs_m, z0.euler_rad), EstimatorInit::ok);
  ASSERT_EQ(bare.init(z0.legs_m, z0.euler_rad), EstimatorInit::ok);
  model::Vec6 u;
  u << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2;
  for (int k = 0; k < 300; ++k) {
    const Measurements z = in.at(home);
    bank.predict(u);
    bare.predict(u);
    bank.update(z);
    bare.update(z);
  }
  EXPECT_EQ(bank.state(), bare.state());
  EXPECT_EQ(bank.covariance(), bare.covariance());
  EXPECT_EQ(bank.health().gated_legs, bare.legs().gated);
  EXPECT_EQ(bank.rate_bias_rad_s(), bare.rate_bias_rad_s());
}

TEST(EstimatorBank, SelectingOneStartsItFromInitAndLeavesTheOther) {
  const params::RuntimeParams v = params::default_runtime_params(params::kDefault);
  const EstimatorSetup s{params::kDefault, v.estimation, 0.0, v.estimators};
  EstimatorBank bank(s);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  Inputs in;
  const Measurements z = in.at(home);
  ASSERT_EQ(bank.init(z.legs_m, z.euler_rad), EstimatorInit::ok);
  EXPECT_TRUE(bank.ekf().initialised());
  bank.select(EstimatorId::complementary, s);
  EXPECT_EQ(bank.selected(), EstimatorId::complementary);
  EXPECT_FALSE(bank.initialised());  // the selected one, from its init
  EXPECT_TRUE(bank.ekf().initialised());
  ASSERT_EQ(bank.init(z.legs_m, z.euler_rad), EstimatorInit::ok);
  EXPECT_TRUE(bank.complementary().initialised());
  EXPECT_EQ(&bank.state(), &bank.complementary().state());
  bank.restart(s);
  EXPECT_FALSE(bank.complementary().initialised());
  EXPECT_TRUE(bank.ekf().initialised());
}

}  // namespace
