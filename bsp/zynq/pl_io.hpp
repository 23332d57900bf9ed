// This project's PL I/O block (docs/hardware.md): ADC codes latched on the PL's 1 kHz strobe,
// signed Q1.15 duties, drive enable and a watchdog that turns the drives off by itself when
// the processor stops kicking it.
#pragma once

#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kPlIoBase = 0x43C00000U;

class PlIo {
 public:
  // What the ID register of this project's bitstream reads ("SP" and interface version 1).
  // Anything else, or an abort, means no PL I/O block: unmapped PL addresses may read 0
  // (QEMU) or abort (an unconfigured PL), depending on the interconnect.
  static constexpr std::uint32_t kExpectedId = 0x53500001U;
  static constexpr std::uintptr_t kId = 0x00;
  static constexpr std::uintptr_t kControl = 0x04;
  static constexpr std::uintptr_t kStatus = 0x08;
  static constexpr std::uintptr_t kAdc0 = 0x10;  // channels 0-5, one word each
  static constexpr std::uintptr_t kDuty0 = 0x30;
  static constexpr std::uintptr_t kPwmPeriod = 0x50;
  static constexpr std::uintptr_t kWatchdogUs = 0x54;
  static constexpr std::uint32_t kEnableDrives = 1U << 0;
  static constexpr std::uint32_t kKickWatchdog = 1U << 1;
  static constexpr std::uint32_t kWatchdogExpired = 1U << 0;  // STATUS, latched; write 1 to clear
  static constexpr std::uint32_t kTickPending = 1U << 3;      // STATUS: IRQ_F2P[0]; write 1 to clear

  // Drives off, the PWM period and the watchdog timeout set.
  static void configure(std::uint32_t pwm_period_clocks, std::uint32_t watchdog_us) noexcept {
    drives_off();
    for (int i = 0; i < 6; ++i) reg(kDuty0 + 4U * static_cast<std::uint32_t>(i)) = 0;
    reg(kPwmPeriod) = pwm_period_clocks;
    reg(kWatchdogUs) = watchdog_us;
  }
  static void read_codes(std::uint16_t codes[6]) noexcept {
    for (int i = 0; i < 6; ++i)
      codes[i] = static_cast<std::uint16_t>(reg(kAdc0 + 4U * static_cast<std::uint32_t>(i)) & 0xFFFU);
  }
  // Duties, then enable: the watchdog is kicked only while the drives may run, so a fault
  // or a tick that never comes lets it expire and the PL turns them off. The PL's watchdog
  // starts expired and stays so after an expiry (docs/pl_io.md): it is cleared only here,
  // as the drives are enabled after being off, never by the kick of a tick that came late.
  static void write(const std::int16_t duty_q15[6], bool drives_enabled) noexcept {
    for (int i = 0; i < 6; ++i) {
      reg(kDuty0 + 4U * static_cast<std::uint32_t>(i)) = static_cast<std::uint16_t>(drives_enabled ? duty_q15[i] : 0);
    }
    if (drives_enabled && !enabled_) reg(kStatus) = kWatchdogExpired;
    reg(kControl) = drives_enabled ? (kEnableDrives | kKickWatchdog) : 0U;
    enabled_ = drives_enabled;
  }
  // The strobe's interrupt is a level: acknowledged here, and read back so that the write
  // has reached the PL before the GIC's end of interrupt (or it would fire again).
  static void acknowledge_tick() noexcept {
    reg(kStatus) = kTickPending;
    const std::uint32_t settled = reg(kStatus);
    static_cast<void>(settled);
  }
  static void drives_off() noexcept {
    reg(kControl) = 0;
    enabled_ = false;
  }

 private:
  static inline bool enabled_ = false;  // what the last write asked for
  static volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(kPlIoBase + offset); }
};

}  // namespace stewart::bsp::zynq
