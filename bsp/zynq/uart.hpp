// Polled Cadence UART (UG585 appendix B, "UART Controller"): the boot console and the PIL
// link. Every wait is bounded, so a stuck transmitter drops characters instead of hanging.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kUart0Base = 0xE0000000U;
inline constexpr std::uintptr_t kUart1Base = 0xE0001000U;

// Divisors for a baud rate: baud = ref / (cd * (bdiv + 1)).
struct UartDivisors {
  std::uint32_t cd;
  std::uint32_t bdiv;
};

class Uart {
 public:
  explicit Uart(std::uintptr_t base) noexcept : base_(base) {}

  // Resets both FIFOs, sets 8N1 and the divisors, enables receiver and transmitter.
  void configure(UartDivisors d) noexcept {
    reg(kControl) = kRxDisable | kTxDisable;
    reg(kMode) = kMode8N1;
    reg(kBaudGen) = d.cd;
    reg(kBaudDiv) = d.bdiv;
    reg(kControl) = kRxReset | kTxReset;
    for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kControl) & (kRxReset | kTxReset)) != 0U; ++spin) {
    }
    enable();
  }
  // Leaves the baud rate as the first-stage boot loader set it.
  void enable() noexcept { reg(kControl) = kRxEnable | kTxEnable; }

  void write(const std::uint8_t* s, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kStatus) & kTxFull) != 0U; ++spin) {
      }
      reg(kFifo) = s[i];
    }
  }
  void write(const char* s, std::size_t n) noexcept { write(reinterpret_cast<const std::uint8_t*>(s), n); }

  // Whatever the receive FIFO holds, up to `size` bytes; does not wait.
  std::size_t read(std::uint8_t* out, std::size_t size) noexcept {
    std::size_t n = 0;
    while (n < size && (reg(kStatus) & kRxEmpty) == 0U) out[n++] = static_cast<std::uint8_t>(reg(kFifo));
    return n;
  }

 private:
  static constexpr std::uintptr_t kControl = 0x00;  // CR
  static constexpr std::uintptr_t kMode = 0x04;     // MR
  static constexpr std::uintptr_t kBaudGen = 0x18;  // Baud_rate_gen (CD)
  static constexpr std::uintptr_t kStatus = 0x2C;   // Channel_sts
  static constexpr std::uintptr_t kFifo = 0x30;     // TX_RX_FIFO
  static constexpr std::uintptr_t kBaudDiv = 0x34;  // Baud_rate_divider (BDIV)
  static constexpr std::uint32_t kRxReset = 1U << 0;
  static constexpr std::uint32_t kTxReset = 1U << 1;
  static constexpr std::uint32_t kRxEnable = 1U << 2;
  static constexpr std::uint32_t kRxDisable = 1U << 3;
  static constexpr std::uint32_t kTxEnable = 1U << 4;
  static constexpr std::uint32_t kTxDisable = 1U << 5;
  static constexpr std::uint32_t kMode8N1 = 0x4U << 3;  // PAR = 1xx: no parity; 8 data, 1 stop
  static constexpr std::uint32_t kRxEmpty = 1U << 1;
  static constexpr std::uint32_t kTxFull = 1U << 4;
  static constexpr std::uint32_t kMaxSpin = 1'000'000U;

  volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(base_ + offset); }
  std::uintptr_t base_;
};

}  // namespace stewart::bsp::zynq
