// The NI myRIO-1900 board's parameters (bsp/myrio): the default FPGA personality's facts
// from docs/hardware.md, the wiring this project proposes (docs/bringup.md, "Wiring"), the real-time
// settings and the bench check's (stewart_fw --check). Register offsets are the
// personality's; the PWM and select bit values come from NI's myRIO C support code for that
// personality (MyRio1900.h, PWM.c, DIO.c; docs/myrio.md says what only the bench
// can confirm).
#pragma once

#include <cstdint>

namespace stewart::params {

struct MyRioPwm {
  std::uint32_t cnfg, cs, max, cmp;  // u8, u8, u16, u16 registers
};

// stewart_fw --check: what it drives, for how long, and what it calls good.
struct MyRioCheck {
  std::int16_t pulse_duty_q15;  // |duty| of each direction test
  int pulse_ms;                 // how long each test drives its leg
  int pot_samples;              // pot readings averaged, 1 ms apart
  int pot_noise_max_codes;      // max - min above this: a noisy or loose wiper
  int pot_moved_min_codes;      // a pulse that moves the pot less than this did not move the leg
  int imu_window_ms;            // the IMU is read this long
  int imu_min_frames_per_s;     // fewer frames a second than this: not the IMU's rate
  int lateness_s;               // the tick's lateness is measured this long
  int lateness_p99_warn_us;     // p99 beyond this: the board is loaded (it still meets the loop)
};

struct MyRioBoard {
  const char* bitfile;  // NI's bitfile folder (NI's MyRio.c opens it there)
  const char* signature;
  const char* resource;
  // Potentiometers: AI A0-A3, B0-B1 (u16 raw codes, 12 bit, 0-5 V).
  std::uint32_t ai[6];
  double ai_full_scale_v;  // the code adc_max_code reads this (docs/hardware.md: 0-5 V)
  // PWM: A0-A2, B0-B2 (connector A serves legs 0-2, B legs 3-5).
  MyRioPwm pwm[6];
  std::uint32_t sysselect_a, sysselect_b;  // u8: route PWM to the MXP pins
  std::uint8_t sysselect_pwm_bits;         // bits 2-4: PWM0-2
  // Direction: L298N IN1/IN2 of leg i on DIO 2i and 2i+1 of its connector (DIO 0-7).
  std::uint32_t dio_a_dir, dio_a_out, dio_b_dir, dio_b_out;  // u8
  std::uint32_t sysrdy;                                      // bool
  std::uint32_t leds;                                        // u8, LED0-3
  std::uint8_t pwm_cnfg_enabled;                             // generate PWM, not inverted
  std::uint8_t pwm_cs_div1;                                  // clock select: 40 MHz undivided
  std::uint16_t pwm_max;                                     // 40 MHz / (1 * (1999 + 1)) = 20 kHz
  std::uint8_t open_no_run;                                  // NiFpga_OpenAttribute_NoRun (NiFpga.h)
  int sysrdy_timeout_ms;                                     // NI's MyRio_Open waits this long for SYSRDY
  int fast_priority;                                         // SCHED_FIFO: the tick
  int slow_priority;                                         // SCHED_FIFO: IMU, link and the slow step
  std::uint16_t link_port;                                   // UDP
  const char* lock_path;  // held by whichever stewart_fw has the FPGA (bsp/myrio/instance_lock.hpp)
  MyRioCheck check;
};

inline constexpr MyRioBoard kMyRioBoard{
    "/var/local/natinst/bitfiles/NiFpga_MyRio1900Fpga30.lvbitx",
    "4FD386524972B31E3A4E27BD3AEC7690",
    "RIO0",
    {0x18252, 0x18242, 0x1823E, 0x1823A, 0x1822E, 0x1822A},
    5.0,
    {{0x180FA, 0x180F2, 0x180EE, 0x180FE},
     {0x180E6, 0x180DE, 0x180DA, 0x180EA},
     {0x180D2, 0x180CA, 0x180C6, 0x180D6},
     {0x180BE, 0x180B6, 0x180B2, 0x180C2},
     {0x180AA, 0x180A2, 0x1809E, 0x180AE},
     {0x18096, 0x1808E, 0x1808A, 0x1809A}},
    0x1801A,
    0x18016,
    0x1C,
    0x181AA,
    0x18196,
    0x18186,
    0x1817E,
    0x1801E,
    0x18172,
    0x04,
    0x01,
    1999,
    1,
    5000,
    80,
    60,
    5005,
    "/var/run/stewart_fw.lock",
    {
        8192,  // 25 %: a free leg moves ~9 mm/s, enough to see and to move its pot, little
               //   enough that a wrong direction stops short of the end in a 0.3 s pulse
        300,   // ~2.7 mm at 25 % under load (36 mm/s at full duty), up to 3.5 mm free (46 mm/s):
               //   ~50-65 codes of a 200 mm, 3685-code pot
        100,
        8,   // the datasheet's noise is 1 LSB rms: 8 codes peak to peak is 3-4 sigma x 2
        10,  // a fifth of the ~50 codes a pulse moves a free leg, beyond the pot's noise
        1000,
        100,  // the HFI-A9 sends ~150 frames/s (docs/hardware.md): 100 leaves room for a slow count
        10,
        100,  // a tenth of the period
    },
};

}  // namespace stewart::params
