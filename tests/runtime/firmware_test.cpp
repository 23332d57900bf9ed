// The Firmware object: supervisor transitions, every fault it can be made to raise here,
// commands and their validation, telemetry, preemption of the slow step, instances side by
// side, and no heap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "support/alloc_guard.hpp"
#include "support/fw_bench.hpp"
#include "support/workspace.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

bool all_duties_zero(const TickOutputs& o) {
  for (std::int16_t d : o.duty_q15) {
    if (d != 0) return false;
  }
  return true;
}

std::unique_ptr<FwBench> armed_bench() {
  auto b = std::make_unique<FwBench>();
  EXPECT_TRUE(b->boot_to_idle());
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b->run_ms(50);
  EXPECT_EQ(b->fw.mode(), Mode::run);
  return b;
}

TEST(Firmware, BootsThroughInitToIdleWithAnEstimateOfThePose) {
  auto b = std::make_unique<FwBench>();
  EXPECT_EQ(b->fw.mode(), Mode::boot);
  b->tick();  // the first slow step is due at tick 10
  EXPECT_EQ(b->fw.mode(), Mode::boot);
  b->run_ms(9);
  EXPECT_EQ(b->fw.mode(), Mode::init);
  ASSERT_TRUE(b->boot_to_idle());
  // INIT lasts the yaw-offset learning (1 s) plus the wait for the first samples.
  EXPECT_GE(b->ms, 1000U);
  EXPECT_LE(b->ms, 1100U);
  EXPECT_LT((b->fw.estimate().head<6>() - b->pose).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(b->fw.faults(), 0U);
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(all_duties_zero(b->tick()));
}

TEST(Firmware, WaitsInInitWithoutImu) {
  auto b = std::make_unique<FwBench>();
  b->imu_enabled = false;
  b->run_ms(3000);
  EXPECT_EQ(b->fw.mode(), Mode::init);
  EXPECT_EQ(b->fw.faults(), 0U);  // no IMU timeout before the IMU was ever needed
  b->imu_enabled = true;
  EXPECT_TRUE(b->boot_to_idle());
}

TEST(Firmware, InconsistentLegsAtInitAreAnFkFaultAndClearRetriesFromInit) {
  auto b = std::make_unique<FwBench>();
  // Five legs retracted and one extended: no pose has these lengths.
  b->legs_m << 0.30, 0.30, 0.30, 0.30, 0.30, 0.50;
  b->run_ms(100);
  EXPECT_EQ(b->fw.faults(), fault_mask(kFaultFk));
  EXPECT_EQ(b->fw.mode(), Mode::fault);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).reason, NackReason::faulted);
  // Cleared with the legs still wrong: back to INIT, and the fault again.
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b->tick();
  EXPECT_EQ(b->fw.mode(), Mode::init);
  b->run_ms(50);
  EXPECT_EQ(b->fw.faults(), fault_mask(kFaultFk));
  // Wiring fixed: the next clear initialises and reaches IDLE.
  b->set_pose(model::home_pose(params::kDefault.geometry));
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  EXPECT_TRUE(b->boot_to_idle());
  EXPECT_EQ(b->fw.faults(), 0U);
}

TEST(Firmware, ArmGotoTracksAndDisarmStops) {
  auto b = armed_bench();
  const model::Vec6 target = test::make_pose(0.01, -0.01, 0.34, 0.03, -0.02, 0.05);
  ASSERT_EQ(b->command(b->goto_cmd(target, 4000)).type, MsgType::ack);
  // The default LQR is gentle (about 1.3 rad/s): four seconds after the move ends the
  // pose is within a few millimetres.
  b->run_ms(8000);
  EXPECT_EQ(b->fw.mode(), Mode::run);
  EXPECT_EQ(b->fw.faults(), 0U);
  EXPECT_LT((b->pose - target).head<3>().cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_LT((b->pose - target).tail<3>().cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  b->tick();
  EXPECT_EQ(b->fw.mode(), Mode::idle);
  EXPECT_TRUE(all_duties_zero(b->tick()));
}

// Armed from IDLE, a 3 s goto off home is reached within 5 mm + rad a second later.
void arm_and_go(FwBench& b) {
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  const model::Vec6 target = test::make_pose(-0.01, 0.01, 0.33, -0.02, 0.02, -0.03);
  ASSERT_EQ(b.command(b.goto_cmd(target, 3000)).type, MsgType::ack);
  b.run_ms(4000);
  EXPECT_EQ(b.fw.faults(), 0U);
  EXPECT_LT((b.pose - target).cwiseAbs().maxCoeff(), 5e-3);
}

TEST(Firmware, KinematicBaselineTracksToo) {
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  protocol::Command sel = protocol::make_command(MsgType::select_controller);
  sel.controller = static_cast<std::uint8_t>(control::ControllerId::kinematic);
  ASSERT_EQ(b->command(sel).type, MsgType::ack);
  arm_and_go(*b);
}

// Another estimator in IDLE: INIT again (the estimate starts from the legs, at rest), the
// telemetry names it, and the platform tracks on it; an id no estimator has changes nothing.
TEST(Firmware, SelectingAnEstimatorStartsInitAgainAndTracksOnIt) {
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  protocol::Command bad = protocol::make_command(MsgType::select_estimator);
  bad.estimator = static_cast<std::uint8_t>(estimation::kEstimatorCount);
  const protocol::Reply refused = b->command(bad);
  EXPECT_EQ(refused.type, MsgType::nack);
  EXPECT_EQ(refused.reason, NackReason::bad_argument);
  EXPECT_EQ(b->fw.mode(), Mode::idle);
  EXPECT_EQ(b->fw.estimator(), estimation::EstimatorId::ekf);

  protocol::Command sel = protocol::make_command(MsgType::select_estimator);
  sel.estimator = static_cast<std::uint8_t>(estimation::EstimatorId::complementary);
  ASSERT_EQ(b->command(sel).type, MsgType::ack);
  EXPECT_EQ(b->fw.estimator(), estimation::EstimatorId::complementary);
  b->tick();
  EXPECT_EQ(b->fw.mode(), Mode::init);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).reason, NackReason::wrong_mode);  // not before IDLE
  ASSERT_TRUE(b->boot_to_idle());
  ASSERT_TRUE(b->fw.estimators().complementary().initialised());
  EXPECT_FALSE(b->fw.estimators().complementary().learning_imu_offsets());
  ASSERT_FALSE(b->telemetry.empty());
  EXPECT_EQ(b->telemetry.back().estimator, static_cast<std::uint8_t>(estimation::EstimatorId::complementary));
  EXPECT_LT((b->fw.estimate().head<6>() - b->pose).cwiseAbs().maxCoeff(), 1e-3);

  arm_and_go(*b);
}

// FL-LQR's weights are parameters: a set in IDLE starts the gain's redesign, an axis per
// slow step, and until it is done the platform refuses to arm on it (another
// controller arms meanwhile). The new gain is the one design_lqr gives the same weights, bit
// for bit; the default weights back give the boot's gain at once.
TEST(Firmware, AnLqrWeightSetInIdleRedesignsTheGainBeforeItArms) {
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  const control::FlLqrController& lqr = b->fw.controllers().fl_lqr();
  const control::Gain boot_gain = lqr.config().K;
  const params::ParamInfo* q_x = params::find_param("lqr_q_x");
  const params::ParamInfo* r_yaw = params::find_param("lqr_r_yaw");
  ASSERT_NE(q_x, nullptr);
  ASSERT_NE(r_yaw, nullptr);

  // Out of range or not a number: refused, nothing starts.
  EXPECT_EQ(b->param_set(q_x->id, 0.0).reason, NackReason::out_of_range);
  EXPECT_EQ(b->param_set(q_x->id, std::nan("")).reason, NackReason::not_finite);
  EXPECT_TRUE(b->fw.controllers().ready(control::ControllerId::fl_lqr));

  ASSERT_EQ(b->param_set(q_x->id, 120.0).type, MsgType::ack);
  ASSERT_EQ(b->param_set(r_yaw->id, 2.5).type, MsgType::ack);
  EXPECT_FALSE(b->fw.controllers().ready(control::ControllerId::fl_lqr));
  const protocol::Reply refused = b->command(protocol::make_command(MsgType::arm));
  EXPECT_EQ(refused.type, MsgType::nack);
  EXPECT_EQ(refused.reason, NackReason::controller_not_ready);
  EXPECT_EQ(b->fw.mode(), Mode::idle);

  int steps = 0;
  while (!b->fw.controllers().ready(control::ControllerId::fl_lqr) && steps < 60) {
    b->run_ms(10);
    ++steps;
  }
  ASSERT_TRUE(b->fw.controllers().ready(control::ControllerId::fl_lqr));
  EXPECT_LE(steps, 7);  // six axes, and the step the set came in
  double n[12];
  double o[6];
  params::lqr_weights(b->fw.params().values().controllers.fl_lqr, n, o);
  EXPECT_EQ(n[0], 120.0);
  EXPECT_EQ(o[5], 2.5);
  const control::LqrDesign want = control::design_lqr(n, o, params::kDefault.dt_s, true);
  ASSERT_TRUE(want.ok());
  EXPECT_TRUE(lqr.config().K == want.K);
  EXPECT_GT(lqr.config().K(0, 0), boot_gain(0, 0));  // a heavier x weight, a stiffer x
  arm_and_go(*b);
  ASSERT_EQ(b->command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  b->run_ms(20);

  // Back to the defaults: redesigned step by step, the gain is the boot's to the bit.
  ASSERT_EQ(b->param_set(q_x->id, params::kLqrPoseWeight[0]).type, MsgType::ack);
  ASSERT_EQ(b->param_set(r_yaw->id, params::kLqrInputWeight[5]).type, MsgType::ack);
  EXPECT_FALSE(b->fw.controllers().ready(control::ControllerId::fl_lqr));
  b->run_ms(100);
  ASSERT_TRUE(b->fw.controllers().ready(control::ControllerId::fl_lqr));
  EXPECT_TRUE(lqr.config().K == boot_gain);

  // While FL-LQR redesigns, another controller arms.
  ASSERT_EQ(b->param_set(q_x->id, 50.0).type, MsgType::ack);
  protocol::Command sel = protocol::make_command(MsgType::select_controller);
  sel.controller = static_cast<std::uint8_t>(control::ControllerId::pid);
  ASSERT_EQ(b->command(sel).type, MsgType::ack);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
}

TEST(Firmware, RejectedCommandsAnswerTheReasonAndChangeNothing) {
  auto b = armed_bench();
  const std::uint32_t rejected0 = b->fw.counter(kRejectedCommands);
  const control::Scenario scenario0 = b->fw.generator().scenario();
  const model::Vec6 ref0 = b->fw.reference().q;
  struct Case {
    protocol::Command c;
    NackReason want;
  };
  const float nan = std::nanf("");
  std::vector<Case> cases;
  cases.push_back({b->goto_cmd(test::make_pose(0, 0, 0.32, 0, 0, 0), 0), NackReason::bad_argument});
  cases.push_back({b->goto_cmd(test::make_pose(0, 0, 0.9, 0, 0, 0), 5000), NackReason::leg_out_of_range});
  cases.push_back({b->goto_cmd(test::make_pose(0, 0, -0.3, 0, 0, 0), 5000), NackReason::outside_workspace});
  cases.push_back({b->goto_cmd(test::make_pose(0, 0, 0.40, 0, 0, 0), 100), NackReason::too_fast});
  protocol::Command g = b->goto_cmd(test::make_pose(0, 0, 0.33, 0, 0, 0), 5000);
  g.pose[3] = nan;
  cases.push_back({g, NackReason::not_finite});
  protocol::Command sp = protocol::make_command(MsgType::stream_point);
  for (int i = 0; i < 6; ++i) sp.pose[i] = static_cast<float>(ref0(i));
  sp.rate[2] = 1.0F;  // 1 m/s vertically
  cases.push_back({sp, NackReason::too_fast});
  sp.rate[2] = 0.0F;
  sp.accel[0] = nan;
  cases.push_back({sp, NackReason::not_finite});
  protocol::Command sc = protocol::make_command(MsgType::run_scenario);
  sc.scenario = 99;
  cases.push_back({sc, NackReason::bad_argument});
  sc.scenario = static_cast<std::uint8_t>(protocol::ScenarioId::stream);
  cases.push_back({sc, NackReason::bad_argument});
  cases.push_back({protocol::make_command(MsgType::arm), NackReason::wrong_mode});
  protocol::Command sel = protocol::make_command(MsgType::select_controller);
  cases.push_back({sel, NackReason::wrong_mode});  // only in IDLE
  protocol::Command est = protocol::make_command(MsgType::select_estimator);
  est.estimator = static_cast<std::uint8_t>(estimation::EstimatorId::complementary);
  cases.push_back({est, NackReason::wrong_mode});  // only in IDLE: the estimate is what RUN drives on
  protocol::Command take = protocol::make_command(MsgType::take_control);
  take.take_over = 2;
  cases.push_back({take, NackReason::bad_argument});
  int k = 0;
  for (const Case& c : cases) {
    const protocol::Reply r = b->command(c.c);
    EXPECT_EQ(r.type, MsgType::nack) << k;
    EXPECT_EQ(r.command, c.c.type) << k;
    EXPECT_EQ(r.reason, c.want) << k << ": " << protocol::to_string(r.reason);
    EXPECT_EQ(b->fw.generator().scenario(), scenario0) << k;
    EXPECT_EQ(b->fw.reference().q, ref0) << k;
    EXPECT_EQ(b->fw.mode(), Mode::run) << k;
    ++k;
  }
  EXPECT_EQ(b->fw.counter(kRejectedCommands) - rejected0, cases.size());
}

// The board's own link has one program on it: it is in control, whatever it asks.
TEST(Firmware, TakingAndReleasingControlIsAckedAndChangesNothing) {
  auto b = armed_bench();
  const model::Vec6 ref0 = b->fw.reference().q;
  for (const std::uint8_t over : {std::uint8_t{0}, std::uint8_t{1}}) {
    protocol::Command take = protocol::make_command(MsgType::take_control);
    take.take_over = over;
    EXPECT_EQ(b->command(take).type, MsgType::ack);
  }
  EXPECT_EQ(b->command(protocol::make_command(MsgType::release_control)).type, MsgType::ack);
  EXPECT_EQ(b->fw.mode(), Mode::run);
  EXPECT_EQ(b->fw.reference().q, ref0);
}

TEST(Firmware, MalformedMessagesAreNackedWithTheirReason) {
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  const std::uint8_t unknown[] = {0x42, protocol::kLinkVersion, 7, 0};
  EXPECT_EQ(b->send_payload(unknown, sizeof unknown, 7).reason, NackReason::unknown_type);
  const std::uint8_t version[] = {0x01, 99, 8, 0};
  EXPECT_EQ(b->send_payload(version, sizeof version, 8).reason, NackReason::bad_version);
  const std::uint8_t longer[] = {0x01, protocol::kLinkVersion, 9, 0, 0};
  EXPECT_EQ(b->send_payload(longer, sizeof longer, 9).reason, NackReason::bad_length);
  const std::uint8_t reply_type[] = {0x80, protocol::kLinkVersion, 10, 0, 1, 0, 0};
  EXPECT_EQ(b->send_payload(reply_type, sizeof reply_type, 10).reason, NackReason::unknown_type);
  EXPECT_EQ(b->fw.mode(), Mode::idle);
  EXPECT_EQ(b->fw.counter(kRejectedCommands), 4U);
}

TEST(Firmware, LinkGarbageIsCountedAndCommandsStillWork) {
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  std::uint32_t x = 12345;
  std::uint8_t junk[3000];
  for (std::uint8_t& j : junk) {
    x = x * 1664525U + 1013904223U;
    j = static_cast<std::uint8_t>(x >> 24);
  }
  b->fw.on_link_bytes(junk, sizeof junk);
  const std::uint8_t end = 0;
  b->fw.on_link_bytes(&end, 1);
  b->run_ms(20);
  EXPECT_GT(b->fw.counter(kLinkCrcErrors) + b->fw.counter(kLinkMalformed), 0U);
  EXPECT_EQ(b->fw.mode(), Mode::idle);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
}

TEST(Firmware, OpenPotZeroesDutiesInTheDetectingTickAndClearsOnlyWhenGone) {
  auto b = armed_bench();
  ASSERT_EQ(b->command(b->goto_cmd(test::make_pose(0.0, 0.0, 0.34, 0, 0, 0), 3000)).type, MsgType::ack);
  b->run_ms(500);  // moving
  b->adc_override[3] = 0;
  EXPECT_FALSE(all_duties_zero(b->tick()));
  EXPECT_FALSE(all_duties_zero(b->tick()));
  const TickOutputs o = b->tick();
  EXPECT_TRUE(all_duties_zero(o));
  EXPECT_FALSE(o.drives_enabled);
  EXPECT_EQ(o.faults, fault_mask(kFaultPotOpen0 + 3));
  EXPECT_EQ(b->fw.mode(), Mode::fault);
  // Still open: the clear is refused and nothing changes.
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).reason, NackReason::fault_persists);
  b->run_ms(5);
  EXPECT_EQ(b->fw.mode(), Mode::fault);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::arm)).reason, NackReason::faulted);
  b->adc_override[3] = -1;
  b->run_ms(5);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b->tick();
  EXPECT_EQ(b->fw.faults(), 0U);
  EXPECT_EQ(b->fw.mode(), Mode::idle);  // never straight back to RUN
  EXPECT_TRUE(all_duties_zero(b->tick()));
}

TEST(Firmware, ImuTimeoutWhileRunning) {
  auto b = armed_bench();
  b->imu_enabled = false;
  int fault_tick = -1;
  for (int k = 0; k < 200 && fault_tick < 0; ++k) {
    const TickOutputs o = b->tick();
    if (o.faults != 0U) {
      fault_tick = k;
      EXPECT_EQ(o.faults, fault_mask(kFaultImuTimeout));
      EXPECT_TRUE(all_duties_zero(o));
    }
  }
  // The last frame came at most 7 ms before the IMU stopped.
  EXPECT_GE(fault_tick, params::kFastLoop.imu_timeout_ticks - 7);
  EXPECT_LE(fault_tick, params::kFastLoop.imu_timeout_ticks + 1);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).reason, NackReason::fault_persists);
  b->imu_enabled = true;
  b->run_ms(10);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b->run_ms(2);
  EXPECT_EQ(b->fw.mode(), Mode::idle);
}

TEST(Firmware, SlowOverrunFaultsAtTheThirdOverrunInARow) {
  auto b = armed_bench();
  b->run_slow = false;  // the background is stuck from now on
  // The first due tick finds the last step done; each later one finds a step that has not
  // run: an overrun. The third in a row is the fault, in that very tick.
  int due_ticks = 0;
  for (int k = 0; k < 60; ++k) {
    const bool due = (b->fw.tick_count() + 1) % 10 == 0;
    const TickOutputs o = b->tick();
    if (due) ++due_ticks;
    if (due_ticks < 4) {
      EXPECT_EQ(o.faults, 0U) << k;
      EXPECT_EQ(b->fw.counter(kSlowOverruns), static_cast<std::uint32_t>(due_ticks > 1 ? due_ticks - 1 : 0));
    } else {
      EXPECT_EQ(o.faults & fault_mask(kFaultSlowOverrun), fault_mask(kFaultSlowOverrun)) << k;
      EXPECT_TRUE(all_duties_zero(o));
      break;
    }
  }
  EXPECT_EQ(due_ticks, 4);
  EXPECT_EQ(b->fw.counter(kSlowOverruns), 3U);
  b->run_slow = true;
  b->run_ms(10);
  EXPECT_EQ(b->command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b->run_ms(2);
  EXPECT_EQ(b->fw.mode(), Mode::idle);
}

TEST(Firmware, OneLateStepIsCountedNotAFault) {
  auto b = armed_bench();
  b->run_slow = false;
  b->run_ms(21);  // past the second due tick: one overrun (two if the loop below passes a third)
  while (b->fw.tick_count() % 10 != 5) b->tick();
  b->run_slow = true;
  b->tick();  // the step that was due 6 ticks ago runs now: a slip
  b->run_ms(100);
  EXPECT_GE(b->fw.counter(kSlowOverruns), 1U);
  EXPECT_LE(b->fw.counter(kSlowOverruns), 2U);
  EXPECT_EQ(b->fw.counter(kSlowSlips), 1U);
  EXPECT_EQ(b->fw.faults(), 0U);
  EXPECT_EQ(b->fw.mode(), Mode::run);
}

TEST(Firmware, StalledActuatorRaisesItsTrackingFault) {
  auto b = armed_bench();
  b->stalled = 1U << 4;
  ASSERT_EQ(b->command(b->goto_cmd(test::make_pose(0.0, 0.0, 0.36, 0, 0, 0), 2000)).type, MsgType::ack);
  b->run_ms(3000);
  EXPECT_EQ(b->fw.faults() & kFaultTrackingMask, fault_mask(kFaultTracking0 + 4));
  EXPECT_EQ(b->fw.mode(), Mode::fault);
}

// A tick at every point of the slow step, as the interrupt may land there: the loop keeps
// its timing, setpoints are adopted whole at the first tick after their post, and a fault a
// preempting tick raises is not undone by the step it interrupted.
struct Preempter {
  FwBench* bench;
  int point;             // where to run the extra ticks
  int ticks = 1;         // how many
  int bad_channel = -1;  // an invalid code on this channel during them
  bool fired = false;
  TickOutputs out{};
  std::uint32_t posts_before = 0;
  static void hook(void* ctx, int p) {
    auto* self = static_cast<Preempter*>(ctx);
    if (p != self->point || self->fired) return;
    self->fired = true;
    self->posts_before = self->bench->fw.setpoints_posted();
    runtime::TickInputs in = self->bench->inputs();
    if (self->bad_channel >= 0) in.adc_code[self->bad_channel] = 4095;
    for (int k = 0; k < self->ticks; ++k) self->out = self->bench->fw.on_tick(in);
  }
};

std::vector<int> all_hook_points() {
  std::vector<int> points;
  for (int p = 0; p < Firmware::kSlowHookPoints; ++p) points.push_back(p);
  for (std::size_t k = 0; k <= Mailbox<fastloop::Setpoint>::kWords + 1; ++k) {
    points.push_back(Firmware::kPostHookBase + static_cast<int>(k));
  }
  return points;
}

TEST(Firmware, TicksPreemptingEveryPointOfTheSlowStep) {
  for (const int point : all_hook_points()) {
    auto b = armed_bench();
    Preempter pre{b.get(), point};
    b->fw.set_slow_step_hook(&Preempter::hook, &pre);
    b->run_ms(10);  // one slow step, preempted at `point`
    b->fw.set_slow_step_hook(nullptr, nullptr);
    EXPECT_TRUE(pre.fired) << point;
    EXPECT_EQ(pre.out.faults, 0U) << point;
    if (point >= Firmware::kPostHookBase) {
      // During the post the new setpoint is not yet visible; after it, it is.
      EXPECT_EQ(pre.posts_before + 1U, b->fw.setpoints_posted()) << point;
    }
    b->run_ms(200);
    EXPECT_EQ(b->fw.faults(), 0U) << point;
    EXPECT_EQ(b->fw.mode(), Mode::run) << point;
    EXPECT_EQ(b->fw_allocs, 0U);
  }
}

TEST(Firmware, FaultRaisedByATickInsideTheSlowStepStaysRaised) {
  for (const int point : all_hook_points()) {
    auto b = armed_bench();
    Preempter pre{b.get(), point, 3, 1};  // three invalid codes on channel 1: open pot
    b->fw.set_slow_step_hook(&Preempter::hook, &pre);
    b->run_ms(10);
    b->fw.set_slow_step_hook(nullptr, nullptr);
    ASSERT_TRUE(pre.fired) << point;
    EXPECT_EQ(pre.out.faults, fault_mask(kFaultPotOpen0 + 1)) << point;
    EXPECT_TRUE(all_duties_zero(pre.out)) << point;
    EXPECT_EQ(b->fw.mode(), Mode::fault) << point;
    for (int k = 0; k < 50; ++k) EXPECT_TRUE(all_duties_zero(b->tick())) << point;
    EXPECT_EQ(b->fw.mode(), Mode::fault) << point;
  }
}

TEST(Firmware, TelemetryCarriesStateCountersAndTiming) {
  auto b = armed_bench();
  b->telemetry.clear();
  b->run_ms(100);
  ASSERT_GE(b->telemetry.size(), 9U);
  const protocol::Telemetry& t = b->telemetry.back();
  EXPECT_EQ(t.mode, static_cast<std::uint8_t>(Mode::run));
  EXPECT_EQ(t.faults, 0U);
  EXPECT_EQ(t.time_ms % 10U, 0U);
  EXPECT_LE(b->ms - t.time_ms, 10U);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(t.estimate[i], b->pose(i), 2e-3) << i;
    EXPECT_NEAR(t.legs_m[i], b->legs_m(i), 2e-4) << i;
  }
  EXPECT_GT(t.counters[kImuFrames], 200U);
  EXPECT_GT(t.fast_max_ns, 0U);
  EXPECT_GT(t.slow_max_ns, 0U);
  // Sequence numbers increase by one per message (replies, the timing message and the
  // frames report share the counter).
  for (std::size_t i = 1; i < b->telemetry.size(); ++i) {
    const std::uint16_t prev = b->telemetry[i - 1].seq;
    const auto next = static_cast<std::uint16_t>(prev + 1U);
    const bool between =
        std::any_of(b->timing.begin(), b->timing.end(), [&](const protocol::Timing& m) { return m.seq == next; }) ||
        std::any_of(b->frames.begin(), b->frames.end(), [&](const protocol::Frames& m) { return m.seq == next; });
    EXPECT_EQ(static_cast<std::uint16_t>(b->telemetry[i].seq - prev), between ? 2U : 1U);
  }
}

TEST(Firmware, TimingMessageOnceASecondWithTheShellsLateness) {
  TimingHistogram tick_late;
  auto b = std::make_unique<FwBench>();
  b->fw.attach_tick_lateness(&tick_late);
  for (std::uint32_t ns : {500U, 3'000U, 3'000U, 150'000U}) tick_late.record_ns(ns);
  b->run_ms(3005);
  // One every kTimingPeriodSteps slow steps: at 1 s, 2 s, 3 s.
  ASSERT_EQ(b->timing.size(), 3U);
  for (std::size_t i = 0; i < b->timing.size(); ++i) {
    const protocol::Timing& m = b->timing[i];
    EXPECT_EQ(m.time_ms, 1000U * (i + 1)) << i;  // the 100th, 200th, 300th slow step
    EXPECT_EQ(m.tick_measured, 1U);
    EXPECT_EQ(m.tick_late.count, 4U);
    EXPECT_EQ(m.tick_late.max_ns, 150'000U);
    EXPECT_EQ(m.tick_late.bucket[0], 1U);  // < 1 us
    EXPECT_EQ(m.tick_late.bucket[2], 2U);  // 2-5 us
    EXPECT_EQ(m.tick_late.bucket[7], 1U);  // 100-200 us
    // The slow step's run time: every step before this one.
    EXPECT_EQ(m.slow_run.count, 100U * (i + 1) - 1U) << i;
    std::uint32_t sum = 0;
    for (std::uint32_t c : m.slow_run.bucket) sum += c;
    EXPECT_EQ(sum, m.slow_run.count);
    EXPECT_GT(m.slow_run.max_ns, 0U);
  }
  EXPECT_EQ(b->fw.slow_run_histogram().snapshot().count, b->fw.slow_stats().runs);
}

TEST(Firmware, TimingMessageSaysWhenTheShellDoesNotMeasureTheTick) {
  auto b = std::make_unique<FwBench>();
  b->run_ms(1005);
  ASSERT_EQ(b->timing.size(), 1U);
  EXPECT_EQ(b->timing[0].tick_measured, 0U);
  EXPECT_EQ(b->timing[0].tick_late.count, 0U);
  EXPECT_EQ(b->timing[0].slow_run.count, 99U);
}

TEST(Firmware, TaskTimingFromTheShellClock) {
  auto b = armed_bench();
  const TaskStats& f = b->fw.fast_stats();
  const TaskStats& s = b->fw.slow_stats();
  EXPECT_EQ(f.runs, b->ms);
  EXPECT_GT(s.runs, b->ms / 10 - 2);
  // The bench clock advances 3 counts per reading: one reading inside on_tick's span.
  EXPECT_EQ(f.min, 3U);
  EXPECT_GE(s.min, 3U);
  EXPECT_EQ(b->fw.counter(kSlowSlips), 0U);
}

TEST(Firmware, InstancesSideBySideAreIndependentAndDeterministic) {
  auto a = armed_bench();
  auto c = armed_bench();
  auto d = armed_bench();
  ASSERT_EQ(a->command(a->goto_cmd(test::make_pose(0.01, 0, 0.33, 0, 0, 0), 2000)).type, MsgType::ack);
  ASSERT_EQ(c->command(c->goto_cmd(test::make_pose(0.01, 0, 0.33, 0, 0, 0), 2000)).type, MsgType::ack);
  for (int k = 0; k < 2500; ++k) {
    const TickOutputs oa = a->tick();
    const TickOutputs oc = c->tick();
    d->tick();
    ASSERT_EQ(std::memcmp(oa.duty_q15, oc.duty_q15, sizeof oa.duty_q15), 0) << k;
  }
  EXPECT_EQ(a->legs_m, c->legs_m);
  EXPECT_GT((a->legs_m - d->legs_m).cwiseAbs().maxCoeff(), 1e-3);  // d held still
}

TEST(Firmware, NoHeapInAnyEntryPoint) {
  // The bench counts allocations inside every firmware call (its own vectors may allocate).
  auto b = std::make_unique<FwBench>();
  ASSERT_TRUE(b->boot_to_idle());
  b->command(protocol::make_command(MsgType::arm));
  b->command(b->goto_cmd(test::make_pose(0.0, 0.01, 0.33, 0, 0, 0.02), 1000));
  b->run_ms(1500);
  protocol::Command sc = protocol::make_command(MsgType::run_scenario);
  sc.scenario = static_cast<std::uint8_t>(protocol::ScenarioId::hold);
  b->command(sc);
  b->adc_override[0] = 0;
  b->run_ms(10);
  b->adc_override[0] = -1;
  b->run_ms(5);
  b->command(protocol::make_command(MsgType::clear_fault));
  b->run_ms(10);
  EXPECT_GT(b->telemetry.size(), 100U);
  EXPECT_EQ(b->fw_allocs, 0U);
}

}  // namespace
}  // namespace stewart::runtime
