// Parameters of the 1 kHz actuator loop and the runtime around it. The paper has no fast
// loop (it commanded the actuators from LabVIEW), so these are the same in every profile:
// they belong to the hardware of docs/hardware.md, not to the controller
// design. constexpr, because fastloop/config.hpp converts them to their fixed-point types
// at compile time. SI units; ADC values in codes of the 12-bit converter.
#pragma once

namespace stewart::params {

inline constexpr int kFastChannels = 6;

struct FastLoop {
  int tick_hz;              // fast-loop rate
  int ticks_per_slow_step;  // the slow step runs every this many ticks
  double stroke_m;          // potentiometer travel, retracted (0) to extended

  // ADC: a code at or beyond these for open_pot_ticks ticks in a row means a broken wiper or
  // reference wire (the pot never reaches the rails: its end resistance keeps it off them).
  int adc_max_code;
  int adc_open_low_code;
  int adc_open_high_code;
  int open_pot_ticks;

  // Nominal calibration per channel: the codes at the retracted and extended ends. A board
  // is calibrated by replacing these (docs/bringup.md, "First power-up").
  int adc_code_retracted[kFastChannels];
  int adc_code_extended[kFastChannels];

  double position_filter_hz;  // first-order low-pass on the calibrated stroke
  double velocity_filter_hz;  // first-order low-pass on the differentiated position

  double kp_duty_per_m;  // PI on the position error
  double ki_duty_per_m_s;
  double kv_duty_per_m_s;  // on (slow-loop leg rate - filtered leg rate)
  double duty_limit;       // |duty| at most this (L298N needs some off time)
  double duty_slew_per_s;  // |change of duty| per second

  // Holding: a leg whose setpoint is at rest (rate exactly 0) and that comes within
  // hold_enter_m of its reference gets zero duty (the self-locking screw holds it), its
  // integrator frozen, until it is more than hold_leave_m away or the setpoint moves.
  double hold_enter_m;
  double hold_leave_m;

  double soft_limit_margin_m;     // no push outwards within this of either end of the stroke
  double tracking_error_limit_m;  // |reference - position| beyond this ...
  int tracking_error_ticks;       // ... for this many ticks in a row: tracking fault
  // A stall is the same fault: |duty| at least stall_duty pushing towards the reference
  // for tracking_error_ticks in a row while the leg travels less than stall_travel_m (the
  // slow loop bounds how far its targets lead, so a jammed leg need not show a large
  // position error; the differentiated velocity is too noisy to judge this by).
  double stall_duty;
  double stall_travel_m;
  int stale_setpoint_ticks;  // running this long without a fresh setpoint: fault

  int slow_overruns_to_fault;  // slow steps still running at the next due tick, in a row
  int imu_timeout_ticks;       // no IMU frame for this long while running: fault
};

inline constexpr FastLoop kFastLoop{
    1000,                                  // docs/architecture.md 2
    10,                                    // 100 Hz slow loop: dt_s = 0.01 s of both profiles
    0.20,                                  // P16-P 200 mm stroke, docs/hardware.md
    4095,                                  // 12-bit converter
    40,                                    // within ~50 mV of 0 V: assumed, pot end resistance keeps a good wiper above
    4055,                                  //   ~0.25 V and below ~4.75 V (docs/hardware.md: 5 V across the pot)
    3,                                     // docs/architecture.md 3
    {205, 205, 205, 205, 205, 205},        // 0.25 V: assumed until calibrated
    {3890, 3890, 3890, 3890, 3890, 3890},  // 4.75 V: assumed until calibrated
    15.0,   // ADC noise (1 LSB = 54 um rms) through kp would shake the legs; 15 Hz: 10 ms
            //   lag, inside the position loop (the EKF models the lag: position_lag_s)
    30.0,   // differentiated 54 um steps at 1 kHz are 54 mm/s of noise; 30 Hz cuts it ~5x
    250.0,  // full duty moves a leg ~36 mm/s: 250/m gives a ~9 rad/s position loop. The slow
            //   loop's duty feed-forward carries the motion, so this loop only corrects, and
            //   every duty/m more passes more ADC noise into the legs. On the self-locking
            //   plant, seeds 1-5, sine e_l_final median (worst): 600 0.0057, 400 0.0045
            //   (0.0048), 300 0.0041 at 20 Hz and 0.0037 (0.0038) at 10 Hz, 250 at 15 Hz
            //   0.0037 (0.0037); 200 gives 0.0034 but settles the step's last yaw step too
            //   slowly to hold still 5 s after it (seed 2: 0.2 mm/s). README, issue 16
    200.0,  // integral zero at 0.8 rad/s; it only trims what the feed-forward misses (the
            //   self-locking screw holds a load without duty). 50 or 400 move no figure;
            //   on the old back-drivable plant 4000 hunted across the screw's backlash
    0.0,    // off: the differentiated ADC noise (~10 mm/s after its filter) would reach the
            //   duty; the slow loop's duty feed-forward carries the leg rate
    0.95,   // L298N bootstrap / dead time margin
    50.0,   // full reversal in 40 ms: spares the lead screw and the supply
    // Without a hold the PI hunts at rest: the filtered ADC noise (~12 um rms) through kp
    // crosses zero duty tens of times a second, and every reversal crosses the gearbox's
    // backlash. Inside the band the duty is zero and the self-locking screw holds the leg.
    // Entering at 80 um (under two codes) stops a leg as it passes its target, before it
    // hunts at the band's edge (at 50 um a leg under a 1 kg payload dithered 0.2 s and 14
    // reversals before it got in; step e_t_final 0.0005 -> 0.0008 for it); leaving at
    // 200 um is 17 sigma of the noise, so only a real move or load takes it out.
    80e-6,
    200e-6,
    0.002,   // 2 mm: beyond the 0.4 mm repeatability and 0.3 mm backlash, docs/hardware.md
    0.010,   // 10 mm ...
    200,     // ... for 0.2 s: far beyond any tracking transient of a healthy leg
    0.5,     // half duty moves a free leg at 18 mm/s, 3.6 mm in 0.2 s ...
    0.0005,  // ... so less than 0.5 mm (10 codes) in that time: jammed or overloaded
    50,      // five periods without a post: later than the overrun fault (at most four
             //   periods after the last step), so a stuck slow loop is named as such
    3,       // docs/architecture.md 2
    100,     // 0.1 s: the HFI-A9 sends at ~150 Hz, so ~15 frames missing
};

// The timing message (tick lateness and slow-step histograms) every this many slow steps:
// once a second. Its histograms count since boot, so a lost message loses nothing, and a
// second is fine enough for a figure that an operator reads, not a control loop.
inline constexpr int kTimingPeriodSteps = 100;
// The frames report (the user's frames, model/frames.hpp) every this many slow steps, half a
// period off: ten a second, so that a host that has just connected knows them within 0.1 s,
// and never in a step that sends timing (the slow step's longest; make pil).
inline constexpr int kFramesPeriodSteps = 10;
static_assert(kTimingPeriodSteps % kFramesPeriodSteps == 0, "the frames' offset keeps them off the timing steps");

}  // namespace stewart::params
