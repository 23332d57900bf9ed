// Software in the loop: the firmware against the ODE plant. Closed-loop bounds, no heap,
// reproducibility, and every fault of the --faults spec detected and handled.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "devices/sensors.hpp"
#include "model/geometry.hpp"
#include "params/fastloop.hpp"
#include "runtime/faults.hpp"
#include "scenarios/streamed_scenarios.hpp"
#include "sil/fault_spec.hpp"
#include "sil/ideal_spec.hpp"
#include "sil/sil_run.hpp"

namespace stewart::sim {
namespace {

// --pot-error: each pot's true calibration moves within the stated bounds, drawn from the
// seed; switched off, the pots read the nominal calibration.
TEST(PotError, MovesEachPotsCalibrationWithinItsBounds) {
  SensorParams quiet = kSensorParams;
  quiet.adc_noise_lsb = 0.0;
  SensorParams off = quiet;
  SensorParams on = quiet;
  on.pot_offset_max_codes = 150.0;
  on.pot_span_error_max = 0.04;
  const params::FastLoop& f = params::kFastLoop;
  Potentiometers nominal(params::kDefault, off, 11);
  Potentiometers wrong(params::kDefault, on, 11);
  Potentiometers again(params::kDefault, on, 11);
  Potentiometers other(params::kDefault, on, 12);
  bool differs = false;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(nominal.true_retracted_code(i), f.adc_code_retracted[i]);
    EXPECT_EQ(nominal.true_extended_code(i), f.adc_code_extended[i]);
    const double span = f.adc_code_extended[i] - f.adc_code_retracted[i];
    EXPECT_LE(std::fabs(wrong.true_retracted_code(i) - f.adc_code_retracted[i]), 150.0);
    EXPECT_LE(std::fabs((wrong.true_extended_code(i) - wrong.true_retracted_code(i)) / span - 1.0), 0.04);
    EXPECT_EQ(wrong.true_retracted_code(i), again.true_retracted_code(i)) << "seeded";
    // Inside the rails, with the same end resistance at the top as the lowest draw has at
    // the bottom.
    EXPECT_GE(wrong.true_retracted_code(i), f.adc_code_retracted[i] - 150.0);
    EXPECT_LE(wrong.true_extended_code(i), f.adc_max_code - (f.adc_code_retracted[i] - 150.0));
    differs = differs || wrong.true_retracted_code(i) != other.true_retracted_code(i);
  }
  EXPECT_TRUE(differs) << "another seed, other errors";
  // The codes follow the true calibration at both ends of the stroke.
  const double lo = params::kDefault.geometry.leg_min_m;
  std::uint16_t codes[6];
  wrong.sample(model::Vec6::Constant(lo), codes);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(codes[i], std::lround(wrong.true_retracted_code(i)));
  wrong.sample(model::Vec6::Constant(lo + f.stroke_m), codes);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(codes[i], std::lround(wrong.true_extended_code(i)));
  // With the ADC's noise (1 LSB rms) the codes centre on the true calibration: the mean
  // of 4000 samples within 0.1 LSB (its standard error is 0.016 LSB).
  SensorParams noisy = kSensorParams;
  noisy.pot_offset_max_codes = 150.0;
  noisy.pot_span_error_max = 0.04;
  Potentiometers n(params::kDefault, noisy, 5);
  double sum[6] = {};
  for (int k = 0; k < 4000; ++k) {
    n.sample(model::Vec6::Constant(lo + 0.5 * f.stroke_m), codes);
    for (int i = 0; i < 6; ++i) sum[i] += codes[i];
  }
  for (int i = 0; i < 6; ++i) {
    const double centre = 0.5 * (n.true_retracted_code(i) + n.true_extended_code(i));
    EXPECT_NEAR(sum[i] / 4000.0, centre, 0.1) << i;
  }
}

SilConfig short_step(double seconds) {
  SilConfig c;
  c.scenario = control::Scenario::step;
  c.duration_s = seconds;
  return c;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Sil, StepTracksWithoutHeapOverrunsOrFaults) {
  const SilResult r = run_sil(short_step(10.0));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(r.boot_s, 0.9);  // the yaw offset and gyro bias take a second to learn
  EXPECT_LT(r.boot_s, 1.5);
  // About 100 gyro samples of 1.75 mrad/s noise: 0.18 mrad/s per axis (1 sigma); the
  // simulated bias is up to 0.87 mrad/s (0.68 on x for this seed).
  EXPECT_GE(r.rate_bias_error_rad_s, 0.0);
  EXPECT_LT(r.rate_bias_error_rad_s, 4e-4);  // this seed: learned to 0.12 mrad/s, bias 0.68
  // z climbs 80 mm at the actuators' speed in the first 4 s; at 9-10 s it has settled
  // within millimetres (the 60 s run's figures are in the README).
  EXPECT_LT(r.e_t_final, 0.01);
  EXPECT_LT(r.e_l_final, 0.01);
  EXPECT_LT(r.max_error[0], 0.005);  // x and y stay put while z moves
  EXPECT_LT(r.max_error[1], 0.005);
  EXPECT_EQ(r.fw_heap_allocs, 0U);
  EXPECT_EQ(r.deadline_overruns, 0U);
  EXPECT_EQ(r.faults_seen, 0U);
  EXPECT_EQ(r.final_mode, "run");
  EXPECT_FALSE(r.non_finite);
}

// Pots the firmware does not know: uncalibrated the platform tracks by the wrong legs; after
// the calibrate command it finds each pot's ends to within 2 codes (issue 13; 50 samples of
// 1 LSB noise average to 0.14 code rms) and tracks as a calibrated platform does. Seed 2
// draws a pot whose true extended end would be above the converter's range without the
// rail bound. The figures over seeds 1-5 and both scenarios: tools/calibration_report.py.
TEST(SilCalibrate, FindsTheSimulatedPotsAndTracksWithThem) {
  SilConfig c = short_step(10.0);
  c.seed = 2;
  c.sensors.pot_offset_max_codes = 150.0;
  c.sensors.pot_span_error_max = 0.04;
  const SilResult uncalibrated = run_sil(c);
  c.calibrate = true;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.calibration.run);
  EXPECT_EQ(r.calibration.phase, "passed");
  EXPECT_LE(r.calibration.max_error_codes, 2.0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.calibration.leg_result[i], "ok") << i;
  // Both directions at 13.6 mm/s, and back home: about 35 s.
  EXPECT_GT(r.calibration.duration_s, 20.0);
  EXPECT_LT(r.calibration.duration_s, 50.0);
  // Home within the homing's 3 codes (0.16 mm) per leg, and the backlash the legs then settle in.
  EXPECT_LT(r.calibration.home_error_m, 1e-3);
  EXPECT_LT(r.calibration.home_error_rad, 5e-3);
  EXPECT_EQ(r.faults_seen, 0U);
  EXPECT_EQ(r.fw_heap_allocs, 0U);
  // The 10 s step's figures of the calibrated platform (the bound of Sil.StepTracks...),
  // and visibly worse without the calibration (this seed: 0.041 against 0.0010).
  EXPECT_LT(r.e_t_final, 0.01);
  EXPECT_LT(r.e_l_final, 0.01);
  ASSERT_TRUE(uncalibrated.ok) << uncalibrated.error;
  EXPECT_GT(uncalibrated.e_t_final, 10.0 * r.e_t_final);
}

// A calibration as the campaign's hardest platforms see it: pots off by up to 150 codes and
// 4 % of span, 2 kg 3 cm off centre, a dry screw (10 N), started from `from` (home by
// default). Judged: every stop within 2 codes, home at the end, no fault.
void expect_loaded_calibration(std::uint64_t seed, const model::Vec6* from) {
  SilConfig c;
  c.scenario = control::Scenario::hold;
  c.duration_s = 1.0;
  c.seed = seed;
  c.sensors.pot_offset_max_codes = 150.0;
  c.sensors.pot_span_error_max = 0.04;
  c.payload.mass_kg = 2.0;
  c.payload.offset_m = model::Vec3(0.03, -0.03, 0.0);
  c.plant.extra_friction_n = 10.0;
  if (from != nullptr) {
    c.has_start_pose = true;
    c.start_pose = *from;
  }
  c.calibrate = true;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.calibration.phase, "passed");
  EXPECT_LE(r.calibration.max_error_codes, 2.0);
  // Home within the homing's 3 codes (0.16 mm) per leg, and the backlash the legs then settle in.
  EXPECT_LT(r.calibration.home_error_m, 1e-3);
  EXPECT_LT(r.calibration.home_error_rad, 5e-3);
  EXPECT_EQ(r.faults_seen, 0U);
}

// Issue 30: with 2 kg off centre the legs no longer share the load, and a calibration that
// drove them open loop tilted the platform until a leg bound short of its stop (617 of 815
// such runs of the default campaign failed). The routine's legs follow targets that move
// together.
TEST(SilCalibrate, CarriesTwoKilogramsOffCentreAndEndsAtHome) {
  for (std::uint64_t seed : {1U, 2U}) {
    SCOPED_TRACE(seed);
    expect_loaded_calibration(seed, nullptr);
  }
}

// From anywhere in the workspace, loaded: the host's tools asked for a start within 30 mm
// and 5 degrees of home (from 80 mm up the legs bound before their stops when they were
// driven open loop). Powered up 80 mm up, and off centre, tilted and turned.
TEST(SilCalibrate, StartsFromAnywhereInTheWorkspace) {
  model::Vec6 up, askew;
  up << 0.0, 0.0, 0.40, 0.0, 0.0, 0.0;
  askew << 0.06, 0.06, 0.42, 0.1, 0.1, 0.3;
  for (const model::Vec6& from : {up, askew}) {
    SCOPED_TRACE(::testing::Message() << from.transpose());
    expect_loaded_calibration(3, &from);
  }
}

TEST(Sil, WithIdealSensorsAndNoBacklashHoldIsStill) {
  // The error budget's floor: without sensor noise, IMU bias and backlash, holding the home
  // pose leaves nothing to estimate or correct (what remains in the other runs is theirs).
  SilConfig c;
  c.scenario = control::Scenario::hold;
  c.duration_s = 5.0;
  c.sensors.adc_noise_lsb = 0.0;
  c.sensors.euler_noise_deg = c.sensors.euler_bias_deg = 0.0;
  c.sensors.rate_noise_deg_s = c.sensors.rate_bias_deg_s = 0.0;
  c.plant.backlash_m = 0.0;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.e_t_final, 1e-4);
  EXPECT_LT(r.e_l_final, 1e-4);
}

// Issue 16's hold targets with a payload: 1 kg (~1.7 N more per leg) is carried by the
// self-locking screws, so holding still needs no duty and the legs stand. The hold figures
// are over the stretch from 5 s at rest on (HoldMeter). The targets: at most one duty
// reversal per leg and second, true rates below 0.1 mm/s and 0.3 mrad/s; this seed holds
// with none and ~1e-6 mm/s (the README's table has seeds 1-5). Moving, the same payload is
// tracked to the bound of the unloaded 10 s step (Sil.StepTracks...).
TEST(Sil, APayloadIsCarriedAndHeldStill) {
  SilConfig c;
  c.scenario = control::Scenario::hold;
  c.duration_s = 12.0;
  c.payload.mass_kg = 1.0;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.faults_seen, 0U);
  ASSERT_GE(r.hold.duration_s, 5.0);
  for (int i = 0; i < 6; ++i) EXPECT_LE(r.hold.sign_changes_per_s[i], 1.0) << i;
  EXPECT_LT(r.hold.rate_rms_m_s, 1e-4);
  EXPECT_LT(r.hold.rate_rms_rad_s, 3e-4);

  SilConfig m = short_step(10.0);
  m.payload.mass_kg = 1.0;
  const SilResult moving = run_sil(m);
  ASSERT_TRUE(moving.ok) << moving.error;
  EXPECT_EQ(moving.faults_seen, 0U);
  EXPECT_LT(moving.e_t_final, 0.01);
  EXPECT_LT(moving.e_l_final, 0.01);
}

TEST(Sil, KinematicBaselineRunsToo) {
  SilConfig c = short_step(6.0);
  c.controller = control::ControllerId::kinematic;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.faults_seen, 0U);
  EXPECT_LT(r.e_t_final, 0.02);
}

// A user's own trajectory: the random scenario streams a smooth motion in all six axes from
// home, judged as the campaign judges it, by the sine's criteria (tools/campaign/specs:
// e_t_final 0.02, e_l_final 0.005). Seeds 1-5 on this build: e_t_final 0.002-0.008, e_l_final
// 0.0028-0.0040 (stewart_sim --scenario random --seed N).
TEST(Sil, ARandomTrajectoryIsTrackedAsTheSineIs) {
  for (std::uint64_t seed : {1U, 2U}) {
    SilConfig c;
    c.seed = seed;
    c.duration_s = 20.0;
    const stewart::scenarios::RandomTrajectory rt =
        stewart::scenarios::random_trajectory(*c.profile, seed, stewart::scenarios::RandomTrajectorySpec{});
    c.trajectory_text = rt.csv;
    c.trajectory_name = "random";
    const SilResult r = run_sil(c);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_NEAR(r.sim_s, 20.0, 0.01);
    EXPECT_GT(r.max_error[5], 0.0);  // it moved, and was followed
    EXPECT_EQ(r.faults_seen, 0U) << seed;
    EXPECT_LT(r.e_t_final, 0.02) << seed;
    EXPECT_LT(r.e_l_final, 0.005) << seed;
    EXPECT_EQ(r.final_mode, "run");
    EXPECT_EQ(r.fw_heap_allocs, 0U);
  }
  // A text that is not a trajectory is refused with its name, and nothing runs.
  SilConfig bad;
  bad.trajectory_text = "t,x\n1,2\n";
  bad.trajectory_name = "random";
  const SilResult r = run_sil(bad);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error.rfind("random", 0), 0U) << r.error;
}

// A gyro four times noisier than the datasheet's is named at boot (imu_noisy, measured while
// the bias is learned) instead of running with an estimate off its figures; twice the
// datasheet's, the campaigns' default spread, boots and runs.
TEST(Sil, AGyroNoisierThanTheEstimatorCanUseIsNamedAtBoot) {
  SilConfig noisy = short_step(3.0);
  noisy.sensors.rate_noise_deg_s *= 4.0;
  const SilResult r = run_sil(noisy);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.faults_seen & stewart::runtime::fault_mask(stewart::runtime::kFaultImuNoisy), 0U) << r.faults_seen;
  EXPECT_EQ(r.final_mode, "fault");
  SilConfig twice = short_step(3.0);
  twice.sensors.rate_noise_deg_s *= 2.0;
  const SilResult ok = run_sil(twice);
  ASSERT_TRUE(ok.ok) << ok.error;
  EXPECT_EQ(ok.faults_seen, 0U);
}

// e_l_final's parts say which information the estimate lacks. Each is a norm over part of
// the error vector, so each is at most e_l_final and e_l_final at most their sum (per sample,
// hence for the means). Twice the gyro's noise on the same seed moves the Euler-rate part,
// which the gyro measures, by more than the other two together: on the sine, seed 1, it goes
// from 3.0 to 5.5 mrad/s while the pose part moves by 0.05 and the linear-rate part by 0.13
// (mm and mrad, mm/s).
TEST(Sil, TheEstimationErrorsPartsNameTheSensor) {
  SilConfig c;
  c.scenario = control::Scenario::sine;
  c.duration_s = 10.0;
  const SilResult r = run_sil(c);
  ASSERT_TRUE(r.ok) << r.error;
  const SilResult::EstimationParts& p = r.e_l_final_parts;
  for (double part : {p.pose, p.linear_rate, p.angular_rate}) {
    EXPECT_GT(part, 0.0);
    EXPECT_LE(part, r.e_l_final * (1.0 + 1e-12));
  }
  EXPECT_LE(r.e_l_final, (p.pose + p.linear_rate + p.angular_rate) * (1.0 + 1e-12));
  SilConfig noisy = c;
  noisy.sensors.rate_noise_deg_s *= 2.0;
  const SilResult n = run_sil(noisy);
  ASSERT_TRUE(n.ok) << n.error;
  const double angular = n.e_l_final_parts.angular_rate - p.angular_rate;
  const double others =
      std::fabs(n.e_l_final_parts.pose - p.pose) + std::fabs(n.e_l_final_parts.linear_rate - p.linear_rate);
  EXPECT_GT(angular, 0.0);
  EXPECT_GT(angular, others) << angular << " " << others;
}

TEST(Sil, ASeededRunReproducesBitForBit) {
  const std::string a = ::testing::TempDir() + "/sil_a";
  const std::string b = ::testing::TempDir() + "/sil_b";
  std::remove((a + "/run.csv").c_str());
  std::remove((b + "/run.csv").c_str());
  std::system(("mkdir -p " + a + " " + b).c_str());
  SilConfig c = short_step(2.0);
  c.seed = 42;
  c.out_dir = a;
  const SilResult ra = run_sil(c);
  c.out_dir = b;
  const SilResult rb = run_sil(c);
  ASSERT_TRUE(ra.ok && rb.ok);
  const std::string csv_a = slurp(a + "/run.csv");
  EXPECT_GT(csv_a.size(), 10000U);
  EXPECT_EQ(csv_a, slurp(b + "/run.csv"));
  EXPECT_EQ(ra.e_t_final, rb.e_t_final);
  c.seed = 43;
  c.out_dir.clear();
  EXPECT_NE(run_sil(c).e_l_final, ra.e_l_final);  // another seed, other noise
}

// Runs 2 s of the step with one fault and returns the result.
SilResult with_fault(const std::string& spec) {
  SilConfig c = short_step(3.0);
  std::string err;
  EXPECT_TRUE(parse_fault_spec(spec, c.faults, err)) << err;
  return run_sil(c);
}

double fault_deadline_s(const FaultEvent& e) {
  const params::FastLoop& f = params::kFastLoop;
  constexpr double kMargin = 0.020;  // the 20 ms after the fault's own threshold
  switch (e.kind) {
    case FaultKind::open_pot: return f.open_pot_ticks * 1e-3 + kMargin;
    case FaultKind::imu_dropout: return f.imu_timeout_ticks * 1e-3 + kMargin;
    case FaultKind::slow_overrun: return (f.slow_overruns_to_fault + 1) * f.ticks_per_slow_step * 1e-3 + kMargin;
    default: return 1e9;
  }
}

TEST(SilFaults, EachInjectedFaultIsDetectedInTimeAndStopsTheDrives) {
  for (const std::string spec : {"open_pot:3@1", "imu_dropout@1", "slow_overrun@1+0.2"}) {
    const SilResult r = with_fault(spec);
    ASSERT_EQ(r.injected.size(), 1U);
    const FaultEvent& e = r.injected[0];
    const int bit = expected_fault_bit(e);
    ASSERT_GE(bit, 0);
    EXPECT_NE(r.faults_seen & (1U << bit), 0U) << spec;
    EXPECT_GE(r.detected_after_s[0], 0.0) << spec;
    EXPECT_LE(r.detected_after_s[0], fault_deadline_s(e)) << spec;
    // The first fault raised names the cause (consequences may follow: a stuck background
    // also stops reading the IMU).
    EXPECT_EQ(r.first_faults, 1U << bit) << spec;
    EXPECT_EQ(r.final_mode, "fault") << spec;
    EXPECT_EQ(r.fw_heap_allocs, 0U);
  }
}

// A jammed leg is told from a self-locked one only once the firmware asks it to move: the
// stall's deadline counts from then (issue 30: raised after 0.36 s median and up to 7.7 s
// of the injection, it had none). Over the 211 stalls of the default campaign's manifest,
// detected 0.096 s median and 0.175 s at most after that, against the deadline's 0.32 s.
TEST(SilFaults, StalledActuatorIsATrackingFaultWithinItsDeadline) {
  // Stalled while z is climbing: the fast loop's reference leaves the leg at once.
  const SilResult r = with_fault("stall:2@0.5");
  EXPECT_NE(r.faults_seen & (1U << (runtime::kFaultTracking0 + 2)), 0U);
  EXPECT_EQ(r.final_mode, "fault");
  ASSERT_EQ(r.due_after_s.size(), 1U);
  ASSERT_GE(r.due_after_s[0], 0.0);
  const double deadline = detection_deadline_s(r.injected[0], r.due_after_s[0]);
  EXPECT_NEAR(deadline - r.due_after_s[0],
              params::kFastLoop.tracking_error_ticks * 1e-3 + kStallCommandLag_s + kDetectionMargin_s, 1e-12);
  EXPECT_GE(r.detected_after_s[0], r.due_after_s[0]);
  EXPECT_LE(r.detected_after_s[0], deadline);
  // Never asked to move, it is not judged; the others are due at once.
  EXPECT_LT(detection_deadline_s(r.injected[0], -1.0), 0.0);
  FaultEvent open{FaultKind::open_pot, 1, 1.0, -1.0};
  EXPECT_NEAR(detection_deadline_s(open), params::kFastLoop.open_pot_ticks * 1e-3 + kDetectionMargin_s, 1e-12);
}

TEST(SilFaults, CountedNotFatal) {
  for (const std::string spec : {"link_garbage@0.5+1", "imu_corrupt@1+0.05", "adc_spike:1@1+0.002"}) {
    const SilResult r = with_fault(spec);
    ASSERT_TRUE(r.ok) << spec << ": " << r.error;
    EXPECT_EQ(r.faults_seen, 0U) << spec;
    EXPECT_EQ(r.final_mode, "run") << spec;
  }
}

TEST(SilFaults, SpecParserRejectsWithAReason) {
  std::vector<FaultEvent> ev;
  std::string err;
  EXPECT_TRUE(parse_fault_spec("open_pot:3@15,imu_dropout@10+1.5,slow_overrun@2+0.1", ev, err)) << err;
  ASSERT_EQ(ev.size(), 3U);
  EXPECT_EQ(ev[0].channel, 3);
  EXPECT_EQ(ev[1].duration_s, 1.5);
  for (const char* bad : {"", "open_pot@1", "imu_dropout:2@1", "open_pot:6@1", "melt@1", "stall:1@-1", "stall:1",
                          "imu_dropout@1+0", "imu_dropout@x"}) {
    std::vector<FaultEvent> keep = ev;
    EXPECT_FALSE(parse_fault_spec(bad, keep, err)) << bad;
    EXPECT_FALSE(err.empty());
    EXPECT_EQ(keep.size(), 3U) << "a rejected spec changes nothing";
  }
}

TEST(SilIdeal, SpecZeroesExactlyTheNamedImperfections) {
  SensorParams s = kSensorParams;
  PlantParams p = kPlantParams;
  std::string err;
  ASSERT_TRUE(apply_ideal_spec("gyro_noise,backlash", s, p, err)) << err;
  EXPECT_EQ(s.rate_noise_deg_s, 0.0);
  EXPECT_EQ(p.backlash_m, 0.0);
  EXPECT_EQ(s.adc_noise_lsb, kSensorParams.adc_noise_lsb);
  EXPECT_EQ(s.rate_bias_deg_s, kSensorParams.rate_bias_deg_s);
  EXPECT_EQ(s.euler_noise_deg, kSensorParams.euler_noise_deg);
  EXPECT_EQ(s.euler_bias_deg, kSensorParams.euler_bias_deg);
  ASSERT_TRUE(apply_ideal_spec("adc_noise,gyro_bias,euler_noise,euler_bias", s, p, err)) << err;
  EXPECT_EQ(s.adc_noise_lsb, 0.0);
  EXPECT_EQ(s.rate_bias_deg_s, 0.0);
  EXPECT_EQ(s.euler_noise_deg, 0.0);
  EXPECT_EQ(s.euler_bias_deg, 0.0);
  EXPECT_EQ(p.bridge_limit_a, kPlantParams.bridge_limit_a) << "nothing else is touched";
}

TEST(SilIdeal, SpecRejectsWithAReasonAndChangesNothing) {
  std::string err;
  for (const char* bad : {"", "adc", "adc_noise,", ",adc_noise", "adc_noise,adc_noise", "backlash,friction", "Backlash",
                          "adc_noise backlash"}) {
    SensorParams s = kSensorParams;
    PlantParams p = kPlantParams;
    err.clear();
    EXPECT_FALSE(apply_ideal_spec(bad, s, p, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
    EXPECT_EQ(s.adc_noise_lsb, kSensorParams.adc_noise_lsb) << bad;
    EXPECT_EQ(p.backlash_m, kPlantParams.backlash_m) << bad;
  }
}

}  // namespace
}  // namespace stewart::sim
