// Polled transmit on a Zynq Cadence UART (UG585 appendix B, "UART Controller").
// Baud rate and pins are left as the first-stage boot loader set them; this only makes sure
// the transmitter is enabled.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kUart0Base = 0xE0000000U;
inline constexpr std::uintptr_t kUart1Base = 0xE0001000U;

class Uart {
 public:
  explicit Uart(std::uintptr_t base) noexcept : base_(base) {}

  void enable() noexcept {
    reg(kControl) = kRxEnable | kTxEnable;
  }
  void write(const char* s, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      // Bounded wait: a stuck transmitter drops characters rather than hanging the boot.
      for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kStatus) & kTxFull) != 0U; ++spin) {
      }
      reg(kFifo) = static_cast<std::uint8_t>(s[i]);
    }
  }

 private:
  static constexpr std::uintptr_t kControl = 0x00;  // CR
  static constexpr std::uintptr_t kStatus = 0x2C;   // Channel_sts
  static constexpr std::uintptr_t kFifo = 0x30;     // TX_RX_FIFO
  static constexpr std::uint32_t kRxEnable = 1U << 2;
  static constexpr std::uint32_t kTxEnable = 1U << 4;
  static constexpr std::uint32_t kTxFull = 1U << 4;
  static constexpr std::uint32_t kMaxSpin = 1'000'000U;

  volatile std::uint32_t& reg(std::uintptr_t offset) noexcept {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }
  std::uintptr_t base_;
};

}  // namespace stewart::bsp::zynq
