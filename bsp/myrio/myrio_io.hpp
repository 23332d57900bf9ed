// The myRIO's I/O for the firmware, through the default FPGA personality (docs/hardware.md):
// six potentiometers on the MXP analog inputs, six PWM channels at 20 kHz with an L298N
// direction pair each on the DIO lines, and the four LEDs for status.
#pragma once

#include <cstdint>

#include "nifpga.hpp"
#include "runtime/firmware.hpp"

namespace stewart::bsp::myrio {

// LED meaning (docs/bringup.md, "Status LEDs and faults").
inline constexpr std::uint8_t kLedHeartbeat = 1U << 0;  // toggles every 500 ticks while the loop runs
inline constexpr std::uint8_t kLedRun = 1U << 1;        // mode RUN: the drives may move
inline constexpr std::uint8_t kLedFault = 1U << 2;      // a fault bit is set (telemetry names it)
inline constexpr std::uint8_t kLedImu = 1U << 3;        // IMU frames are arriving

class MyRioIo {
 public:
  // Opens the FPGA as NI's MyRio_Open does (NoRun, reset, run, up to 5 s for SYSRDY), writes
  // the select registers whole, configures the PWM channels and direction lines, drives
  // off. False with a message on any failure, and the session closed.
  bool start(const char* library, const char* bitfile, const char*& error) noexcept;
  // Codes of the six pots, at most 4095; a failed read reports 0 (an open pot: the firmware
  // faults) and is counted.
  void read_codes(std::uint16_t codes[6]) noexcept;
  // Duties and directions; with the drives disabled, both direction lines low (coast).
  void apply(const runtime::TickOutputs& out) noexcept;
  // One tick of the board: the pots in, the firmware's on_tick, its outputs applied (held
  // off unless `drives_allowed`: the bench check measures the loop without driving).
  runtime::TickOutputs tick(runtime::Firmware& fw, bool drives_allowed) noexcept;
  void drives_off() noexcept;
  void leds(std::uint8_t bits) noexcept;
  void stop() noexcept;
  std::uint32_t io_errors() const noexcept { return io_errors_; }
  bool started() const noexcept { return started_; }
  NiFpga::Status last_status() const noexcept { return fpga_.last_status(); }
  // The PWM compare value for a duty (sign ignored), within 0..MAX.
  static std::uint16_t compare_value(std::int32_t duty_q15) noexcept;
  // The DIO line (0-7 of the leg's connector: legs 0-2 on A, 3-5 on B) that a duty of this
  // sign sets: IN1 (2 * (leg % 3)) to extend, IN2 (the next line) to retract.
  static constexpr int direction_line(int leg, int duty_sign) noexcept {
    return 2 * (leg % 3) + (duty_sign > 0 ? 0 : 1);
  }

 private:
  void write_u16(std::uint32_t reg, std::uint16_t v) noexcept;
  void write_u8(std::uint32_t reg, std::uint8_t v) noexcept;
  NiFpga fpga_;
  std::uint32_t io_errors_ = 0;
  bool started_ = false;
};

}  // namespace stewart::bsp::myrio
