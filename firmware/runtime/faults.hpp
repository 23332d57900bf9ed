// The firmware's fault flags and event counters, defined once (docs/architecture.md 4).
//
// A fault is a sticky bit: raised where it is detected, it puts the supervisor in FAULT
// (duties zero in that very tick if the tick detects it, in the next tick otherwise) and
// stays until a clear command in IDLE conditions (see kFaultTable's `clear`). Counters
// record non-fatal events and never reset while the firmware runs.
//
// kFaultTable and kCounterTable are the documentation: docs/faults.md is generated from
// them and params::kFastLoop (`make docs`), and a test fails when the committed page
// differs. Thresholds are named by their parameter, whose value the page lists.
#pragma once

#include <cstdint>

namespace stewart::runtime {

enum FaultBit : std::uint32_t {
  kFaultPotOpen0 = 0,   // .. 5, one per channel
  kFaultTracking0 = 6,  // .. 11, one per channel
  kFaultImuTimeout = 12,
  kFaultEkf = 13,
  kFaultSlowOverrun = 14,
  kFaultStaleSetpoint = 15,
  kFaultFk = 16,
  kFaultLinkLoss = 17,
  kFaultImuNoisy = 18,
};
inline constexpr int kFaultBits = 19;

constexpr std::uint32_t fault_mask(std::uint32_t bit) { return std::uint32_t{1} << bit; }
inline constexpr std::uint32_t kFaultPotOpenMask = 0x3FU << kFaultPotOpen0;
inline constexpr std::uint32_t kFaultTrackingMask = 0x3FU << kFaultTracking0;

struct FaultInfo {
  std::uint32_t first_bit;
  std::uint32_t bits;  // 6 for the per-channel faults, else 1
  const char* name;    // as in telemetry, JSON and the docs ("pot_open" -> pot_open_3)
  const char* meaning;
  const char* action;  // what the firmware does when it is raised
  const char* clear;   // how it is cleared
};

inline constexpr FaultInfo kFaultTable[] = {
    {kFaultPotOpen0, 6, "pot_open",
     "the channel's ADC code was outside (adc_open_low_code, adc_open_high_code) for "
     "open_pot_ticks ticks in a row: a broken wiper or reference wire",
     "all duties 0 in the detecting tick; FAULT",
     "clear_fault; raised again open_pot_ticks later if the code is still invalid"},
    {kFaultTracking0, 6, "tracking",
     "abs(reference - position) above tracking_error_limit_m for tracking_error_ticks ticks "
     "in a row while running, or a stall (duty at least stall_duty towards the reference "
     "that long with less than stall_travel_m of motion): a jammed, overloaded, "
     "disconnected or reversed actuator",
     "all duties 0 in the detecting tick; FAULT", "clear_fault"},
    {kFaultImuTimeout, 1, "imu_timeout", "no valid IMU frame for imu_timeout_ticks ticks while IDLE or RUN",
     "all duties 0 in the detecting tick; FAULT", "clear_fault once frames arrive again"},
    {kFaultEkf, 1, "ekf",
     "the selected estimator failed: its state became non-finite, the EKF's covariance stopped "
     "being positive definite, or the complementary estimator's forward kinematics failed 10 "
     "steps in a row (docs/estimators.md)",
     "FAULT; the estimate is re-initialised from forward kinematics on clear",
     "clear_fault (the estimator restarts from the measured legs)"},
    {kFaultSlowOverrun, 1, "slow_overrun",
     "the slow step was still running (or had not started) at slow_overruns_to_fault due "
     "ticks in a row",
     "all duties 0 in the detecting tick; FAULT", "clear_fault"},
    {kFaultStaleSetpoint, 1, "stale_setpoint",
     "running, and the fast loop received no setpoint for more than stale_setpoint_ticks "
     "ticks",
     "all duties 0 in the detecting tick; FAULT", "clear_fault"},
    {kFaultFk, 1, "fk_failed",
     "forward kinematics of the measured legs did not converge at initialisation (legs "
     "inconsistent with any pose: calibration or wiring)",
     "FAULT; stays uninitialised", "clear_fault retries the initialisation"},
    {kFaultLinkLoss, 1, "link_loss",
     "running, and no valid signed heartbeat for link_loss_timeout_ms (telemetry's "
     "link_loss_ms says when)",
     "the reference decelerates to rest and holds (1 s), then the drives are disarmed; "
     "FAULT",
     "clear_fault once valid heartbeats arrive again"},
    {kFaultImuNoisy, 1, "imu_noisy",
     "the gyro's rates, measured while the platform rested as the estimator learned their "
     "bias, spread more than kMaxRateNoiseRatio times the noise the estimator is set for "
     "(ekf_rate_variance_x/y/z): a sensor noisier than the estimate can use",
     "FAULT; the estimator does not start", "clear_fault (it learns again, at rest)"},
};

// The name of fault bit `bit` ("pot_open_3", "imu_timeout"), written into `out` (at least
// 24 bytes); returns false for an undefined bit.
bool fault_name(std::uint32_t bit, char* out, unsigned size) noexcept;

enum Counter : std::uint32_t {
  kImuCrcErrors,
  kImuBytesSkipped,
  kImuFrames,
  kGatedLegs,
  kGatedEuler,
  kGatedRates,
  kEkfReanchors,
  kLinkFrames,
  kLinkCrcErrors,
  kLinkMalformed,
  kRejectedCommands,
  kTelemetryDropped,
  kSlowOverruns,
  kSlowSlips,
  kInvalidAdcTicks,
  kParamLoadFailures,
  kUnsignedCommands,
  kBadSignatures,
  kReplayedCommands,
  kStaleCommands,
  kOffboardStops,
  kCounterCount,
};

struct CounterInfo {
  Counter id;
  const char* name;
  const char* meaning;
};

inline constexpr CounterInfo kCounterTable[] = {
    {kImuCrcErrors, "imu_crc_errors", "IMU frames whose checksum failed (dropped)"},
    {kImuBytesSkipped, "imu_bytes_skipped", "IMU bytes discarded while resynchronising"},
    {kImuFrames, "imu_frames", "valid IMU frames decoded"},
    {kGatedLegs, "gated_legs", "leg-length updates rejected by the EKF's chi-square gate"},
    {kGatedEuler, "gated_euler", "Euler-angle updates rejected by the gate"},
    {kGatedRates, "gated_rates", "body-rate updates rejected by the gate"},
    {kEkfReanchors, "ekf_reanchors",
     "times the EKF pose was re-anchored on forward kinematics after a run of gated leg "
     "updates"},
    {kLinkFrames, "link_frames", "link frames received with a good CRC"},
    {kLinkCrcErrors, "link_crc_errors", "link frames whose CRC failed (dropped)"},
    {kLinkMalformed, "link_malformed",
     "link frames that were not valid COBS, too short, or longer than the maximum payload"},
    {kRejectedCommands, "rejected_commands", "commands answered with a nack"},
    {kTelemetryDropped, "telemetry_dropped",
     "outgoing messages dropped because the shell did not take the bytes in time"},
    {kSlowOverruns, "slow_overruns", "due ticks at which the previous slow step was still running or had not started"},
    {kSlowSlips, "slow_slips", "slow steps that started more than one tick after they were due"},
    {kInvalidAdcTicks, "invalid_adc_ticks", "ticks with at least one invalid ADC code"},
    {kParamLoadFailures, "param_load_failures",
     "boots whose stored parameter image was missing, corrupt or inconsistent (the defaults "
     "were loaded; telemetry's param_load says why)"},
    {kUnsignedCommands, "unsigned_commands", "commands refused for carrying no signature"},
    {kBadSignatures, "bad_signatures",
     "commands refused for a wrong tag, another key id, a bad sender id or no key provisioned"},
    {kReplayedCommands, "replayed_commands",
     "commands refused as replays: signed for another boot's session, or a stamp not above their sender's last"},
    {kStaleCommands, "stale_commands", "commands refused for a stamp more than 60 s behind the platform's clock"},
    {kOffboardStops, "offboard_stops",
     "soft stops of offboard control for want of a setpoint within offboard_timeout_ms (the platform then holds)"},
};
static_assert(sizeof kCounterTable / sizeof kCounterTable[0] == kCounterCount, "every counter has a table row");

}  // namespace stewart::runtime
