// The firmware core of docs/architecture.md 2: one object that owns both loops, the mailboxes,
// the supervisor, the decoders and every counter, and does no I/O. A shell (bsp/zynq,
// bsp/myrio, host SIL) samples, calls and applies:
//
//   on_tick(inputs) -> outputs    every 1 ms, in the timer interrupt: ADC codes in, duties out
//   run_pending()                 in the main loop: the 100 Hz step when one is due
//   on_imu_bytes / on_link_bytes  in the main loop: raw bytes as they arrive
//   take_link_bytes               in the main loop: replies and telemetry to send
//
// on_tick may preempt everything else; nothing preempts on_tick. What the two sides share
// is either a Mailbox (setpoints down, leg samples up) or a 32-bit atomic, so the object is
// correct whatever instruction the tick lands on. No heap, no globals: a host runs as many
// instances as it likes, each statically or automatically allocated.
//
// Supervisor (docs/architecture.md 4):
//   BOOT  -> INIT   at the first slow step
//   INIT  -> IDLE   legs valid and an IMU attitude seen: FK, EKF init, yaw offset learned
//   IDLE  -> RUN    arm (tracking starts holding the current estimate)
//   RUN   -> IDLE   disarm
//   any   -> FAULT  a fault bit (runtime/faults.hpp); duties 0
//   FAULT -> IDLE   clear_fault, accepted once the condition is gone (INIT if the estimator
//                   must restart)
//   IDLE  -> CALIBRATE  calibrate: the tick drives the legs in open loop with the duties
//                   of the calibration routine (runtime/calibration_routine.hpp)
//   CALIBRATE -> INIT   when it ends, however it ends (a pass, a fail, disarm, a fault, a
//                   lost link): the pots' meaning may have changed, so the estimator
//                   starts again from them
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "control/actuator_map.hpp"
#include "control/controller_bank.hpp"
#include "control/reference.hpp"
#include "estimation/estimator_bank.hpp"
#include "fastloop/fast_loop.hpp"
#include "model/dynamics.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"
#include "protocol/hfi_a9.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/command_check.hpp"
#include "runtime/faults.hpp"
#include "runtime/key_service.hpp"
#include "runtime/link_watchdog.hpp"
#include "runtime/mailbox.hpp"
#include "runtime/offboard.hpp"
#include "runtime/param_service.hpp"
#include "runtime/param_store.hpp"
#include "runtime/save_request.hpp"
#include "runtime/timing_histogram.hpp"
#include "runtime/tx_queue.hpp"

namespace stewart::runtime {

enum class Mode : std::uint8_t { boot = 0, init = 1, idle = 2, run = 3, fault = 4, calibrate = 5 };
const char* to_string(Mode m) noexcept;

// The shell's clock: cycle counter on a target, steady clock on a host. Only differences
// are used (wrap-around is fine).
struct Clock {
  std::uint32_t (*now)(void* ctx);
  void* ctx;
  std::uint32_t counts_per_us;
};

// Execution time of a task, in clock counts.
struct TaskStats {
  std::uint32_t runs = 0;
  std::uint32_t last = 0;
  std::uint32_t min = 0xFFFFFFFFU;
  std::uint32_t max = 0;
  void record(std::uint32_t counts) noexcept {
    ++runs;
    last = counts;
    if (counts < min) min = counts;
    if (counts > max) max = counts;
  }
};

struct TickInputs {
  std::uint16_t adc_code[fastloop::kChannels];
};

struct TickOutputs {
  std::int16_t duty_q15[fastloop::kChannels];  // sign = direction
  bool drives_enabled;                         // false: the shell disables the bridges (and lets the watchdog lapse)
  std::uint32_t faults;
};

// A fast step in place of fastloop::fast_step_built_in, for a board whose fast loop runs
// elsewhere (the Zynq's fabric, bsp/zynq) or a simulator that steps its RTL there
// (stewart_sim --fastloop rtl). Called where the tick would call fast_step_built_in, with
// the same state (its run-time tuning in s.tune), codes and inputs, and must write every
// field of `out` as that step does; `cleared` says that clear_fast_faults(s) ran just
// before it, in this tick, and `retuned` that s.tune was replaced in this tick.
struct FastStepper {
  void (*step)(void* ctx, fastloop::FastState& s, const std::uint16_t (&code)[fastloop::kChannels],
               const fastloop::FastInputs& in, fastloop::FastOutputs& out, bool cleared, bool retuned) noexcept;
  void* ctx;
};

class Firmware {
 public:
  Firmware(const params::Profile& profile, const Clock& clock) noexcept;
  // Before the first tick: the fast step runs through `s` from then on (s.step null: the
  // CPU's own, the default).
  void set_fast_stepper(const FastStepper& s) noexcept { stepper_ = s; }
  // Before the first tick, by a shell that measures how late its tick wakes (the myRIO's
  // thread, the real-time twin): the histogram it records into, which the timing message
  // carries. Without one the message says the tick's lateness is not measured.
  void attach_tick_lateness(const TimingHistogram* h) noexcept { tick_lateness_ = h; }
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  TickOutputs on_tick(const TickInputs& in) noexcept;
  void run_pending() noexcept;
  void on_imu_bytes(const std::uint8_t* data, std::size_t n) noexcept;
  void on_link_bytes(const std::uint8_t* data, std::size_t n) noexcept;
  // Moves up to `size` pending outgoing bytes into `out`, in order (a frame may span two
  // calls: the link is a byte stream); returns how many. Frames that did not fit the
  // outgoing buffer were dropped whole and counted (telemetry_dropped).
  std::size_t take_link_bytes(std::uint8_t* out, std::size_t size) noexcept;

  // ---- who may command it (runtime/key_service.hpp, protocol/signed_command.hpp) ----
  // A lab flag, set by the shell before the first tick: accept unsigned commands (and
  // verify no signature). Telemetry reports it.
  void set_insecure(bool on) noexcept { keys_.set_insecure(on); }
  bool insecure() const noexcept { return keys_.insecure(); }
  // The local provisioning step (a serial console, a local socket, an offline tool; never
  // the link): the platform's signing key, and a random salt (a fresh one at every
  // provisioning: the boot sessions derive from it). Requests a save of the store, which the
  // shell writes like any other (save_request); no link reply is sent for it.
  void provision_key(std::uint8_t key_id, const std::uint8_t (&key)[protocol::kKeySize], std::uint64_t salt) noexcept;
  bool has_key() const noexcept { return keys_.has_key(); }
  // This boot's session (protocol/signed_command.hpp; 0 without a key), which every reply
  // carries, and whether the store holds it yet: until then every signed command is
  // session_unsaved.
  std::uint32_t session() const noexcept { return keys_.session(); }
  bool session_stored() const noexcept { return keys_.session_stored(); }
  std::uint32_t boots() const noexcept { return keys_.boots(); }
  // A shell whose link is a local line (a serial cable, not a network) sets this before the
  // first tick: the link's provision_key message is then taken, unsigned, while the platform
  // has no key, and answered once the store holds it. Elsewhere it is refused (not_local).
  void set_local_provisioning(bool on) noexcept { local_provisioning_ = on; }
  // A shell that serves several peers over a network (the myRIO's UDP, the twin) sets this
  // before the first tick: a refusal only the command's own sender can act on (signed for
  // another boot's session, or this boot's session not yet stored) is then kept for that
  // sender (take_sender_answer) instead of going to the peer that receives telemetry, which
  // after a restart is nobody, and is never a sender that has not proved it holds the key.
  void set_sender_answers(bool on) noexcept { keys_.set_sender_answers(on); }
  // The framed answer kept for the sender of the bytes last given to on_link_bytes (0 bytes:
  // none), taken once.
  std::size_t take_sender_answer(std::uint8_t* out, std::size_t size) noexcept;
  // Commands accepted so far (signed, or unsigned when insecure): a shell that serves
  // several peers compares it across a datagram to learn who may receive telemetry.
  std::uint32_t accepted_commands() const noexcept { return accepted_commands_; }

  // ---- parameter persistence (the shell owns the storage) ----
  // Once, before the first tick: the image the shell read at boot (nullptr or 0 bytes if
  // there was none). Anything but ok loads the defaults and is counted. An image with a key
  // starts a new boot session and asks for its save at once (save_request).
  ImageLoad load_params(const std::uint8_t* image, std::size_t n) noexcept;
  // Instead of load_params, when the shell's storage had nothing it could use: `why`
  // (missing or corrupt) is what telemetry reports, and the defaults load, counted.
  void no_params(ImageLoad why) noexcept;
  // A param_save waiting to be written: the image to write whole, or nullptr. The shell
  // writes it (atomically) and reports with save_done, which answers the command.
  const std::uint8_t* save_request(std::size_t& n) const noexcept;
  void save_done(bool ok) noexcept;
  const ParamStore& params() const noexcept { return params_.store(); }
  // The calibration the fast loop stepped with in the last tick.
  const fastloop::Calibration& calibration() const noexcept { return fast_state_.tune.cal; }
  // All of the fast loop's run-time part (calibration, gains, filters, thresholds) it
  // stepped with in the last tick.
  const fastloop::Tuning& tuning() const noexcept { return fast_state_.tune; }
  // The last run of the calibration routine (its phase, results and codes).
  const CalibrationRoutine& calibration_routine() const noexcept { return cal_routine_; }

  // ---- observation (shells, telemetry, tests) ----
  Mode mode() const noexcept;
  std::uint32_t faults() const noexcept { return faults_.load(std::memory_order_acquire); }
  std::uint32_t counter(Counter c) const noexcept;
  std::uint32_t tick_count() const noexcept { return tick_.load(std::memory_order_acquire); }
  bool slow_step_due() const noexcept { return slow_due_.load(std::memory_order_acquire); }
  const TaskStats& fast_stats() const noexcept { return fast_stats_; }
  const TaskStats& slow_stats() const noexcept { return slow_stats_; }
  const TimingHistogram& slow_run_histogram() const noexcept { return slow_run_; }
  // The selected estimator's, and the bank for one in particular (estimators().ekf()).
  const model::Vec12& estimate() const noexcept { return estimators_.state(); }
  const estimation::EstimatorBank& estimators() const noexcept { return estimators_; }
  estimation::EstimatorId estimator() const noexcept { return estimators_.selected(); }
  const control::Reference& reference() const noexcept { return reference_; }
  // The frames user poses are in (the frames' parameters), and the estimate's pose in them.
  const model::UserFrames& frames() const noexcept { return frames_; }
  const control::ReferenceGenerator& generator() const noexcept { return generator_; }
  control::ControllerId controller() const noexcept { return controller_; }
  const control::ControllerBank& controllers() const noexcept { return controllers_; }
  const model::Vec6& force_n() const noexcept { return force_n_; }
  std::uint32_t setpoints_posted() const noexcept { return setpoint_box_.sequence(); }
  const fastloop::FastOutputs& last_fast_outputs() const noexcept { return fast_out_; }

  // A test hook called at numbered points inside the slow step (0 .. kSlowHookPoints - 1
  // between its stages, kPostHookBase + k at step k of the setpoint post), so that a test
  // can run a tick there, as the interrupt would.
  enum SlowHookPoint : int {
    kHookStepStarted = 0,      // before the leg sample is taken
    kHookLegsTaken = 1,        // the sample taken, before the estimator
    kHookEstimated = 2,        // after the estimator, before the link watch and the controller
    kHookEkfPredicted = 3,     // between the estimator's predict and update
    kHookControlComputed = 4,  // the controller has stepped, before its legs become the setpoint
    kHookControlled = 5,       // the setpoint posted, before the telemetry
    kHookTelemetrySent = 6,    // telemetry (and timing) queued, before the step's own timing
    kHookStepTimed = 7,        // the step's time recorded, the last point
  };
  static constexpr int kSlowHookPoints = 8;
  static constexpr int kPostHookBase = 100;
  using SlowHook = void (*)(void* ctx, int point);
  void set_slow_step_hook(SlowHook fn, void* ctx) noexcept {
    hook_ = fn;
    hook_ctx_ = ctx;
  }

 private:
  // What the tick publishes every tenth tick for the slow step.
  struct LegSample {
    std::uint32_t tick;
    // Filtered stroke in the fast loop's format: the tick copies it, and the slow step
    // converts it to leg lengths (leg_length_m), off the 1 kHz path.
    fastloop::Position stroke[fastloop::kChannels];
    std::int16_t duty_q15[fastloop::kChannels];   // what the tick applied
    std::uint16_t adc_code[fastloop::kChannels];  // this tick's raw codes (the calibration's)
    std::uint8_t primed;
    std::uint32_t fast_last;  // fast-tick execution time, clock counts
    std::uint32_t fast_max;
  };

  void raise(std::uint32_t fault_bits) noexcept { faults_.fetch_or(fault_bits, std::memory_order_acq_rel); }
  void count(Counter c, std::uint32_t n = 1) noexcept;
  void hook(int point) noexcept {
    if (hook_ != nullptr) hook_(hook_ctx_, point);
  }
  std::uint32_t elapsed(std::uint32_t since) const noexcept { return clock_.now(clock_.ctx) - since; }
  // Clock counts as nanoseconds, saturated at the u32 the link carries.
  std::uint32_t ns_of(std::uint32_t counts) const noexcept {
    const std::uint64_t v = static_cast<std::uint64_t>(counts) * 1000U / clock_.counts_per_us;
    return v > 0xFFFFFFFFU ? 0xFFFFFFFFU : static_cast<std::uint32_t>(v);
  }
  // Leg i of a sample, joint to joint, as the estimator and the telemetry carry it.
  float leg_length_m(const LegSample& s, int i) const noexcept {
    return static_cast<float>(leg_min_m_ + s.stroke[i].to_double());
  }

  // Slow-step stages.
  void step_estimator(const LegSample& legs) noexcept;
  void step_controller(std::uint32_t due_tick) noexcept;
  void send_telemetry() noexcept;
  void send_timing() noexcept;
  void send_frames() noexcept;
  void sync_counters() noexcept;

  // Commands.
  void handle_frame(const std::uint8_t* p, std::size_t n) noexcept;
  // Judges a decoded command and carries it out: none (done), or why it was refused.
  protocol::NackReason execute_command(const protocol::Command& c) noexcept;
  // `hold_pose` is the platform's; `user`: the reference is the user's, in their frames
  // (model/frames.hpp), as every command's is; not: the platform's (the soft stop's).
  void start_reference(control::Scenario s, const model::Vec6& hold_pose, bool user = true) noexcept;
  // The generator's reference at t, as the platform's.
  control::Reference sample_reference(double t_s) noexcept;
  // Offboard control's slow step (runtime/offboard.hpp): its setpoint to the fast loop, or
  // the soft stop when none came for the timeout.
  void step_offboard(std::uint32_t due_tick, const control::ControlInputs& in) noexcept;
  void post_legs(const control::LegCommand& cmd) noexcept;
  OffboardLimits offboard_limits() const noexcept;
  void reply(const protocol::Command& c, protocol::NackReason r) noexcept;
  void reply(protocol::MsgType type, std::uint16_t seq, protocol::NackReason r) noexcept;
  protocol::NackReason execute_param_command(const protocol::Command& c) noexcept;
  void send_param_value(const protocol::Command& c, const params::ParamInfo& row) noexcept;
  void send_param_page(const protocol::Command& c) noexcept;
  // A changed parameter set into the parts built from it: the fast loop's tuning (adopted
  // by the tick, whole) and the estimators' noise figures and parameters.
  void adopt_param_values() noexcept;
  // What the estimators are built from with the current parameters: the noise figures,
  // their own parameters, and the delay of the fast loop's position filter.
  estimation::EstimatorSetup estimator_setup() const noexcept;
  // The link-loss failsafe's actions, in the slow step.
  void watch_link() noexcept;
  // The calibration routine's step, its aborts, and its result into the parameters.
  void step_calibration() noexcept;
  void home_stroke_fraction(double (&out)[fastloop::kChannels]) const noexcept;
  void end_calibration() noexcept;
  void begin_soft_stop() noexcept;
  // Refuses a command by its signature, counted; none if it may be applied.
  protocol::NackReason authenticate(const std::uint8_t* p, std::size_t n, bool is_signed) noexcept;
  // `answer`: a command waits for the save (its type and seq), answered by save_done.
  void request_save(bool answer, protocol::MsgType command, std::uint16_t command_seq) noexcept;
  void provision_from_link(const protocol::Command& c) noexcept;
  std::uint8_t mode_bit() const noexcept { return static_cast<std::uint8_t>(1U << static_cast<unsigned>(mode())); }
  void send(const std::uint8_t* payload, std::size_t n) noexcept;

  // Tick-owned. The tick's state comes first in the object: on the Cortex-A9 a load or
  // store reaches 4 KiB from its base register, so state placed after the kilobytes of
  // configuration would cost the 1 kHz path an address computation per access (make pil).
  Clock clock_;
  std::uint32_t tuning_seq_seen_ = 0;  // fast_state_.tune is replaced whole from tuning_box_
  fastloop::FastState fast_state_;
  FastStepper stepper_{nullptr, nullptr};
  fastloop::FastOutputs fast_out_{};
  fastloop::FastInputs fast_in_{};
  std::uint32_t setpoint_seq_seen_ = 0;
  int overruns_in_a_row_ = 0;
  int ticks_to_slow_ = params::kFastLoop.ticks_per_slow_step;  // the slow step is due at 0
  TaskStats fast_stats_;
  runtime::CalDuty cal_duty_{};  // CALIBRATE: the open-loop duties, from cal_duty_box_
  std::uint32_t cal_duty_seq_seen_ = 0;

  // Shared between tick and background.
  Mailbox<fastloop::Setpoint> setpoint_box_;
  Mailbox<LegSample> legs_box_;
  Mailbox<fastloop::Tuning> tuning_box_;
  Mailbox<runtime::CalDuty> cal_duty_box_;
  std::atomic<std::uint32_t> tick_{0};
  std::atomic<std::uint32_t> faults_{0};
  std::atomic<std::uint32_t> counters_tick_[kCounterCount] = {};  // written by the tick
  std::atomic<bool> slow_due_{false};
  std::atomic<bool> slow_running_{false};
  std::atomic<std::uint32_t> slow_due_tick_{0};
  std::atomic<std::uint32_t> last_imu_tick_{0};
  std::atomic<bool> clear_requested_{false};
  std::atomic<std::uint8_t> mode_{static_cast<std::uint8_t>(Mode::boot)};  // written by background
  std::atomic<std::uint8_t> invalid_codes_now_{0};

  // Configuration.
  const params::Profile& profile_;
  ParamService params_;
  model::DynamicsModel dynamics_;
  control::ActuatorMap actuator_map_;
  CommandLimits limits_;
  double leg_min_m_;
  double dt_s_;

  // Background-owned.
  estimation::EstimatorBank estimators_;
  control::ReferenceGenerator generator_;
  control::Reference reference_{};  // the platform's: what the controller tracks
  bool user_reference_ = false;     // the generator holds user poses (start_reference)
  control::ControllerId controller_ = control::ControllerId::fl_lqr;
  protocol::ScenarioId scenario_ = protocol::ScenarioId::hold;
  std::uint32_t reference_start_tick_ = 0;
  control::ControllerBank controllers_;
  Offboard offboard_;
  model::Vec6 accel_cmd_ = model::Vec6::Zero();  // the controller's, for the EKF and telemetry
  model::Vec6 force_n_ = model::Vec6::Zero();
  model::Vec6 last_legs_m_ = model::Vec6::Zero();
  std::uint32_t legs_seq_seen_ = 0;
  LegSample legs_{};
  protocol::HfiA9Decoder imu_;
  protocol::HfiFrame last_euler_{};
  // Every gyro frame of the period, summed: the IMU sends ~1.5 per step, and their mean
  // has a third less noise than the latest alone.
  double gyro_sum_[3] = {};
  int gyro_frames_ = 0;
  bool euler_new_ = false;
  bool euler_seen_ = false;
  protocol::LinkDecoder link_;
  std::uint32_t counters_bg_[kCounterCount] = {};
  std::uint16_t tx_seq_ = 0;
  TaskStats slow_stats_;
  TimingHistogram slow_run_;
  const TimingHistogram* tick_lateness_ = nullptr;
  KeyService keys_;
  std::uint32_t accepted_commands_ = 0;
  LinkWatchdog link_watch_;
  CalibrationRoutine cal_routine_;
  bool cal_save_ = false;    // the running calibration saves what it finds
  bool cal_saving_ = false;  // its save is being written
  std::uint32_t link_loss_ms_ = 0;
  // A param_save being written by the shell: its image and the command to answer.
  bool local_provisioning_ = false;
  SaveRequest save_;
  SlowHook hook_ = nullptr;
  void* hook_ctx_ = nullptr;

  // Outgoing bytes: a FIFO of whole frames.
  // A telemetry frame (~300 bytes), a parameter page (~510) and replies fit many times
  // over; every shell drains it on each pass of its main loop.
  TxQueue tx_;

  // From the frames' parameters: every user pose is in them. Last, with the other state the
  // slow step reads once per step, so that it does not push the hot state further from the
  // object's base (a Cortex-A9 load reaches 4 KiB from its base register; make pil).
  model::UserFrames frames_;
};

}  // namespace stewart::runtime
