// The NI myRIO-1900 board's parameters (bsp/myrio): the default FPGA personality's facts
// from hardware.md, the wiring this project proposes (README, "Wiring") and the real-time
// settings. Register offsets are the personality's; the PWM and select bit values come from
// NI's myRIO C support code for that personality (to be confirmed on the bench).
#pragma once

#include <cstdint>

namespace stewart::params {

struct MyRioPwm {
  std::uint32_t cnfg, cs, max, cmp;  // u8, u8, u16, u16 registers
};

struct MyRioBoard {
  const char* bitfile;      // under /var/local/natinst/bitfiles or beside the binary
  const char* signature;
  const char* resource;
  // Potentiometers: AI A0-A3, B0-B1 (u16 raw codes, 12 bit, 0-5 V).
  std::uint32_t ai[6];
  // PWM: A0-A2, B0-B2 (connector A serves legs 0-2, B legs 3-5).
  MyRioPwm pwm[6];
  std::uint32_t sysselect_a, sysselect_b;  // u8: route PWM to the MXP pins
  std::uint8_t sysselect_pwm_bits;          // bits 2-4: PWM0-2
  // Direction: L298N IN1/IN2 of leg i on DIO 2i and 2i+1 of its connector (DIO 0-7).
  std::uint32_t dio_a_dir, dio_a_out, dio_b_dir, dio_b_out;  // u8
  std::uint32_t sysrdy;     // bool
  std::uint32_t leds;       // u8, LED0-3
  std::uint8_t pwm_cnfg_enabled;   // generate PWM, not inverted
  std::uint8_t pwm_cs_div1;        // clock select: 40 MHz undivided
  std::uint16_t pwm_max;           // 40 MHz / (1 * (1999 + 1)) = 20 kHz
  int fast_priority;        // SCHED_FIFO: the tick
  int slow_priority;        // SCHED_FIFO: IMU, link and the slow step
  std::uint16_t link_port;  // UDP
};

inline constexpr MyRioBoard kMyRioBoard{
    "NiFpga_MyRio1900Fpga30.lvbitx",
    "4FD386524972B31E3A4E27BD3AEC7690",
    "RIO0",
    {0x18252, 0x18242, 0x1823E, 0x1823A, 0x1822E, 0x1822A},
    {{0x180FA, 0x180F2, 0x180EE, 0x180FE},
     {0x180E6, 0x180DE, 0x180DA, 0x180EA},
     {0x180D2, 0x180CA, 0x180C6, 0x180D6},
     {0x180BE, 0x180B6, 0x180B2, 0x180C2},
     {0x180AA, 0x180A2, 0x1809E, 0x180AE},
     {0x18096, 0x1808E, 0x1808A, 0x1809A}},
    0x1801A, 0x18016,
    0x1C,
    0x181AA, 0x18196, 0x18186, 0x1817E,
    0x1801E,
    0x18172,
    0x04,
    0x01,
    1999,
    80,
    60,
    5005,
};

}  // namespace stewart::params
