// The calibrate command through the Firmware (runtime/calibration_routine.hpp): when it is
// accepted, what the tick drives meanwhile, what ends it early and what then stays as it
// was, and what a pass changes (the parameters, the fast loop's calibration, the save).
#include <gtest/gtest.h>

#include <cmath>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/calibration.hpp"
#include "support/fw_bench.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

// Pots the firmware does not know: the retracted ends moved by up to 130 codes, spans off by
// up to 3 % (every code still inside the converter's valid band).
void miscalibrate(FwBench& b) {
  const double offset[6] = {60, -90, 40, -130, 75, 10};
  const double span_error[6] = {0.02, -0.02, 0.01, 0.025, -0.03, 0.0};
  for (int i = 0; i < 6; ++i) {
    const double span = b.pot_extended[i] - b.pot_retracted[i];
    b.pot_retracted[i] += offset[i];
    b.pot_extended[i] = b.pot_retracted[i] + span * (1.0 + span_error[i]);
  }
}

protocol::Command calibrate_cmd(std::uint8_t flags = protocol::kCalibrateSave) {
  protocol::Command c = protocol::make_command(MsgType::calibrate);
  c.calibrate_flags = flags;
  return c;
}

// Runs while the firmware calibrates (at most `limit_ms`); the milliseconds it took.
int run_calibration(FwBench& b, int limit_ms = 70000) {
  int k = 0;
  while (k < limit_ms && b.fw.calibration_routine().running()) {
    b.tick();
    ++k;
  }
  return k;
}

double param(const FwBench& b, std::uint16_t id) { return params::find_param(id)->get(b.fw.params().values()); }

TEST(Calibrate, FindsThePotsAppliesAndSavesThem) {
  FwBench b;
  miscalibrate(b);
  ASSERT_TRUE(b.boot_to_idle());
  const std::uint32_t seq_before = b.telemetry.back().param_seq;
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  b.tick();
  EXPECT_EQ(b.fw.mode(), Mode::calibrate);
  b.run_ms(200);
  EXPECT_TRUE(b.last.drives_enabled);
  for (int i = 0; i < 6; ++i) EXPECT_LT(b.last.duty_q15[i], 0) << i;  // inwards first
  EXPECT_EQ(b.telemetry.back().mode, static_cast<std::uint8_t>(Mode::calibrate));
  EXPECT_EQ(b.telemetry.back().cal_phase, static_cast<std::uint8_t>(CalPhase::retracting));

  const int took = run_calibration(b);
  ASSERT_EQ(b.fw.calibration_routine().phase(), CalPhase::passed) << to_string(b.fw.calibration_routine().reason());
  // Both directions of the 200 mm stroke at the routine's speed, and the way back home.
  EXPECT_LT(took, 60000);
  // The legs were left at the home pose: within home_tolerance_codes (0.16 mm) of it by the
  // found calibration, which is within half a code (0.03 mm) of the truth. (The bench's legs
  // are not self-locking: undriven, they sink under the load afterwards.)
  model::Legs home;
  model::inverse_kinematics(b.geometry, model::home_pose(b.profile.geometry), home);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b.legs_m(i), home.length_m(i), 0.25e-3) << i;
  for (int i = 0; i < 6; ++i) {
    // The bench's pots have no noise: the found code is the true one rounded.
    EXPECT_NEAR(param(b, static_cast<std::uint16_t>(i)), b.pot_retracted[i], 0.5 + 1e-9) << i;
    EXPECT_NEAR(param(b, static_cast<std::uint16_t>(6 + i)), b.pot_extended[i], 0.5 + 1e-9) << i;
    EXPECT_EQ(b.fw.calibration_routine().result(i), CalLegResult::ok);
  }
  // Drives off, estimator restarting from the new meaning of the pots.
  b.tick();
  EXPECT_FALSE(b.last.drives_enabled);
  for (std::int16_t d : b.last.duty_q15) EXPECT_EQ(d, 0);
  EXPECT_EQ(b.fw.mode(), Mode::init);
  // The tick runs with the new calibration.
  EXPECT_EQ(b.fw.calibration().offset[3].raw(), static_cast<int>(param(b, 3)));
  // The save the shell is asked to write, answered like any other.
  std::size_t n = 0;
  ASSERT_NE(b.fw.save_request(n), nullptr);
  b.fw.save_done(true);
  ASSERT_TRUE(b.boot_to_idle(5000));
  b.run_ms(20);
  const protocol::Telemetry& t = b.telemetry.back();
  EXPECT_EQ(t.cal_phase, static_cast<std::uint8_t>(CalPhase::passed));
  EXPECT_EQ(t.cal_reason, static_cast<std::uint8_t>(CalReason::none));
  EXPECT_EQ(t.params_unsaved, 0);
  EXPECT_EQ(t.param_seq, seq_before + 1U);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t.cal_retracted[i], param(b, static_cast<std::uint16_t>(i)));
    EXPECT_EQ(t.cal_result[i], static_cast<std::uint8_t>(CalLegResult::ok));
  }
  // And now the legs read true: arm holds where the platform is.
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(1000);
  EXPECT_EQ(b.fw.faults(), 0U);
  EXPECT_NEAR(b.fw.estimate()(2), b.pose(2), 0.5e-3);
  EXPECT_EQ(b.fw_allocs, 0U);
}

TEST(Calibrate, WithoutTheSaveFlagItAppliesAndLeavesTheSaveToTheOperator) {
  FwBench b;
  miscalibrate(b);
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd(0)).type, MsgType::ack);
  run_calibration(b);
  ASSERT_EQ(b.fw.calibration_routine().phase(), CalPhase::passed);
  std::size_t n = 0;
  EXPECT_EQ(b.fw.save_request(n), nullptr);
  b.run_ms(20);
  EXPECT_EQ(b.telemetry.back().params_unsaved, 1);
  EXPECT_NEAR(param(b, 0), b.pot_retracted[0], 0.5 + 1e-9);
}

TEST(Calibrate, AFailedSaveIsReportedAndTheCodesStayApplied) {
  FwBench b;
  miscalibrate(b);
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  run_calibration(b);
  std::size_t n = 0;
  ASSERT_NE(b.fw.save_request(n), nullptr);
  b.fw.save_done(false);
  b.run_ms(20);
  EXPECT_EQ(b.fw.calibration_routine().phase(), CalPhase::passed);
  EXPECT_EQ(b.fw.calibration_routine().reason(), CalReason::storage_failed);
  EXPECT_EQ(b.telemetry.back().cal_reason, static_cast<std::uint8_t>(CalReason::storage_failed));
  EXPECT_EQ(b.telemetry.back().params_unsaved, 1);
  EXPECT_NEAR(param(b, 6), b.pot_extended[0], 0.5 + 1e-9);
}

TEST(Calibrate, IsRefusedOutsideIdleAndChangesNothing) {
  FwBench b;
  b.tick();
  EXPECT_EQ(b.command(calibrate_cmd()).reason, NackReason::wrong_mode);  // boot / init
  ASSERT_TRUE(b.boot_to_idle());
  protocol::Reply r = b.command(calibrate_cmd(0x02));
  EXPECT_EQ(r.type, MsgType::nack);
  EXPECT_EQ(r.reason, NackReason::bad_argument);
  r = b.unsigned_command(calibrate_cmd());
  EXPECT_EQ(r.reason, NackReason::unsigned_command);
  b.tick();
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(50);
  EXPECT_EQ(b.command(calibrate_cmd()).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.fw.mode(), Mode::run);
  b.adc_override[2] = 0;
  b.run_ms(20);
  ASSERT_EQ(b.fw.mode(), Mode::fault);
  EXPECT_EQ(b.command(calibrate_cmd()).reason, NackReason::faulted);
  EXPECT_EQ(b.fw.calibration_routine().phase(), CalPhase::none);
}

TEST(Calibrate, WhileItRunsNothingElseMovesOrChangesTheParameters) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  b.run_ms(500);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::arm)).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.command(b.goto_cmd(model::home_pose(b.profile.geometry), 1000)).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.param_set(0, 300).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.command(calibrate_cmd()).reason, NackReason::wrong_mode);
  EXPECT_EQ(param(b, 0), params::kFastLoop.adc_code_retracted[0]);
  EXPECT_EQ(b.fw.mode(), Mode::calibrate);
}

// Stopped half-way: at the next tick the drives are off, the old calibration is in use.
void expect_aborted(FwBench& b, CalReason why) {
  EXPECT_EQ(b.fw.calibration_routine().phase(), CalPhase::aborted);
  EXPECT_EQ(b.fw.calibration_routine().reason(), why);
  b.tick();
  EXPECT_FALSE(b.last.drives_enabled);
  for (std::int16_t d : b.last.duty_q15) EXPECT_EQ(d, 0);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(param(b, static_cast<std::uint16_t>(i)), params::kFastLoop.adc_code_retracted[i]);
    EXPECT_EQ(param(b, static_cast<std::uint16_t>(6 + i)), params::kFastLoop.adc_code_extended[i]);
  }
  EXPECT_EQ(b.fw.calibration().offset[0].raw(), params::kFastLoop.adc_code_retracted[0]);
  std::size_t n = 0;
  EXPECT_EQ(b.fw.save_request(n), nullptr);
}

TEST(Calibrate, DisarmStopsItAtOnce) {
  FwBench b;
  miscalibrate(b);
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  b.run_ms(3000);
  ASSERT_TRUE(b.last.drives_enabled);
  const model::Vec6 legs_at = b.legs_m;
  EXPECT_EQ(b.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  expect_aborted(b, CalReason::disarm);
  b.run_ms(100);
  EXPECT_LT((b.legs_m - legs_at).cwiseAbs().maxCoeff(), 1e-4);  // one tick of travel at most
  EXPECT_EQ(b.fw.faults(), 0U);
  ASSERT_TRUE(b.boot_to_idle(5000));  // INIT, then IDLE with the old calibration
}

TEST(Calibrate, AFaultStopsIt) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  b.run_ms(2000);
  b.adc_override[4] = 4095;  // a broken reference wire
  for (int k = 0; k < 5 && b.fw.faults() == 0U; ++k) b.tick();
  ASSERT_NE(b.fw.faults() & fault_mask(kFaultPotOpen0 + 4), 0U);
  // The tick that saw the fault drove nothing.
  EXPECT_FALSE(b.last.drives_enabled);
  b.run_ms(10);
  expect_aborted(b, CalReason::fault);
  b.adc_override[4] = -1;
  b.run_ms(10);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b.tick();
  EXPECT_EQ(b.fw.mode(), Mode::init);
}

TEST(Calibrate, ALostLinkStopsIt) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(calibrate_cmd()).type, MsgType::ack);
  b.run_ms(1000);
  b.heartbeats = false;
  b.run_ms(params::kLinkLossTimeoutMs + 30);
  EXPECT_NE(b.fw.faults() & fault_mask(kFaultLinkLoss), 0U);
  expect_aborted(b, CalReason::link_lost);
}

}  // namespace
}  // namespace stewart::runtime
