// Polled Cadence UART (UG585 appendix B, "UART Controller"): the boot console and the PIL
// link, and the set-up the interrupt-driven driver (uart_irq.hpp) builds on. Every wait is
// bounded, so a stuck transmitter drops characters instead of hanging.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kUart0Base = 0xE0000000U;
inline constexpr std::uintptr_t kUart1Base = 0xE0001000U;

// The register map, shared by both drivers.
namespace cadence_uart {
inline constexpr std::uintptr_t kControl = 0x00, kMode = 0x04, kIer = 0x08, kIdr = 0x0C, kImr = 0x10, kIsr = 0x14,
                                kBaudGen = 0x18, kRxTimeout = 0x1C, kRxWatermark = 0x20, kStatus = 0x2C, kFifo = 0x30,
                                kBaudDiv = 0x34;
// Control
inline constexpr std::uint32_t kRxReset = 1U << 0, kTxReset = 1U << 1, kRxEnable = 1U << 2, kRxDisable = 1U << 3,
                               kTxEnable = 1U << 4, kTxDisable = 1U << 5, kRestartTimeout = 1U << 6;
inline constexpr std::uint32_t kMode8N1 = 0x4U << 3;  // PAR = 1xx: no parity; 8 data, 1 stop
// Status
inline constexpr std::uint32_t kRxEmpty = 1U << 1, kTxEmpty = 1U << 3, kTxFull = 1U << 4;
// Interrupts
inline constexpr std::uint32_t kIrqRxTrigger = 1U << 0, kIrqTxEmpty = 1U << 3, kIrqRxOverrun = 1U << 5,
                               kIrqRxTimeout = 1U << 8, kIrqAll = 0x1FFFU;
inline constexpr std::uint32_t kMaxSpin = 1'000'000U;
}  // namespace cadence_uart

// Divisors for a baud rate: baud = ref / (cd * (bdiv + 1)).
struct UartDivisors {
  std::uint32_t cd;
  std::uint32_t bdiv;
};

class Uart {
 public:
  explicit Uart(std::uintptr_t base) noexcept : base_(base) {}

  // Lets what is still in the transmit FIFO leave, then: interrupts off, 8N1 at the
  // divisors, both FIFOs reset, receiver and transmitter on.
  void configure(UartDivisors d) noexcept {
    using namespace cadence_uart;
    for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kStatus) & kTxEmpty) == 0U; ++spin) {
    }
    reg(kIdr) = kIrqAll;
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
  void enable() noexcept { reg(cadence_uart::kControl) = cadence_uart::kRxEnable | cadence_uart::kTxEnable; }

  void write(const std::uint8_t* s, std::size_t n) noexcept {
    using namespace cadence_uart;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kStatus) & kTxFull) != 0U; ++spin) {
      }
      reg(kFifo) = s[i];
    }
  }
  void write(const char* s, std::size_t n) noexcept { write(reinterpret_cast<const std::uint8_t*>(s), n); }

  // Whatever the receive FIFO holds, up to `size` bytes; does not wait.
  std::size_t read(std::uint8_t* out, std::size_t size) noexcept {
    using namespace cadence_uart;
    std::size_t n = 0;
    while (n < size && (reg(kStatus) & kRxEmpty) == 0U) out[n++] = static_cast<std::uint8_t>(reg(kFifo));
    return n;
  }

  volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(base_ + offset); }

 private:
  std::uintptr_t base_;
};

}  // namespace stewart::bsp::zynq
