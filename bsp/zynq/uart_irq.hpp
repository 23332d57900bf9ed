// Interrupt-driven Cadence UART (UG585 appendix B): received bytes go from the FIFO to a
// ring in the interrupt, queued bytes from a ring to the FIFO. One producer and one consumer
// per ring (the interrupt and the main loop), on one core: the indices are atomics, and a
// full ring drops bytes and counts them instead of blocking.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

template <std::size_t N>
class ByteRing {
  static_assert((N & (N - 1)) == 0, "a power of two");

 public:
  bool push(std::uint8_t b) noexcept {
    const std::uint32_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= N) return false;
    buf_[h % N] = b;
    head_.store(h + 1U, std::memory_order_release);
    return true;
  }
  bool pop(std::uint8_t& b) noexcept {
    const std::uint32_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    b = buf_[t % N];
    tail_.store(t + 1U, std::memory_order_release);
    return true;
  }
  bool empty() const noexcept {
    return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire);
  }

 private:
  std::uint8_t buf_[N] = {};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
};

class IrqUart {
 public:
  static constexpr std::size_t kRing = 2048;  // > 20 ms at 921600 baud

  explicit IrqUart(std::uintptr_t base) noexcept : base_(base) {}

  // 8N1 at the given divisors, FIFOs reset, receive interrupts on (trigger level and
  // timeout), transmit interrupt on only while bytes wait.
  void start(std::uint32_t cd, std::uint32_t bdiv) noexcept {
    // Let a polled writer's last bytes (the boot report) leave before the FIFO reset.
    for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kStatus) & kTxEmpty) == 0U; ++spin) {
    }
    reg(kIdr) = 0x1FFFU;
    reg(kControl) = kRxDisable | kTxDisable;
    reg(kMode) = kMode8N1;
    reg(kBaudGen) = cd;
    reg(kBaudDiv) = bdiv;
    reg(kControl) = kRxReset | kTxReset;
    for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kControl) & (kRxReset | kTxReset)) != 0U; ++spin) {
    }
    reg(kRxWatermark) = kRxTrigger;
    reg(kRxTimeout) = kRxTimeoutChars;
    reg(kIsr) = 0x1FFFU;
    reg(kControl) = kRxEnable | kTxEnable | kRestartTimeout;
    reg(kIer) = kIrqRxTrigger | kIrqRxTimeout | kIrqRxOverrun;
  }

  // The interrupt: drain the receive FIFO, refill the transmit FIFO.
  void on_interrupt() noexcept {
    const std::uint32_t pending = reg(kIsr) & reg(kImr);
    reg(kIsr) = pending;
    if ((pending & kIrqRxOverrun) != 0U) ++rx_overruns_;
    while ((reg(kStatus) & kRxEmpty) == 0U) {
      if (!rx_.push(static_cast<std::uint8_t>(reg(kFifo)))) ++rx_dropped_;
    }
    if ((pending & kIrqRxTimeout) != 0U) reg(kControl) = kRxEnable | kTxEnable | kRestartTimeout;
    fill_tx();
  }

  std::size_t read(std::uint8_t* out, std::size_t size) noexcept {
    std::size_t n = 0;
    while (n < size && rx_.pop(out[n])) ++n;
    return n;
  }
  // Queues what fits; returns how many were queued (the rest is the caller's to drop).
  std::size_t write(const std::uint8_t* data, std::size_t n) noexcept {
    std::size_t k = 0;
    while (k < n && tx_.push(data[k])) ++k;
    reg(kIer) = kIrqTxEmpty;  // the interrupt takes it from here
    return k;
  }

  bool rx_pending() const noexcept { return !rx_.empty(); }
  std::uint32_t rx_overruns() const noexcept { return rx_overruns_; }
  std::uint32_t rx_dropped() const noexcept { return rx_dropped_; }

 private:
  void fill_tx() noexcept {
    std::uint8_t b = 0;
    while ((reg(kStatus) & kTxFull) == 0U && tx_.pop(b)) reg(kFifo) = b;
    if (tx_.empty()) reg(kIdr) = kIrqTxEmpty;
  }

  static constexpr std::uintptr_t kControl = 0x00, kMode = 0x04, kIer = 0x08, kIdr = 0x0C, kImr = 0x10,
                                   kIsr = 0x14, kBaudGen = 0x18, kRxTimeout = 0x1C, kRxWatermark = 0x20,
                                   kStatus = 0x2C, kFifo = 0x30, kBaudDiv = 0x34;
  static constexpr std::uint32_t kRxReset = 1U << 0, kTxReset = 1U << 1, kRxEnable = 1U << 2,
                                 kRxDisable = 1U << 3, kTxEnable = 1U << 4, kTxDisable = 1U << 5,
                                 kRestartTimeout = 1U << 6;
  static constexpr std::uint32_t kMode8N1 = 0x4U << 3;
  static constexpr std::uint32_t kRxEmpty = 1U << 1, kTxEmpty = 1U << 3, kTxFull = 1U << 4;
  static constexpr std::uint32_t kIrqRxTrigger = 1U << 0, kIrqTxEmpty = 1U << 3, kIrqRxOverrun = 1U << 5,
                                 kIrqRxTimeout = 1U << 8;
  static constexpr std::uint32_t kRxTrigger = 32;       // half the 64-byte FIFO
  static constexpr std::uint32_t kRxTimeoutChars = 10;  // in units of 4 bit times
  static constexpr std::uint32_t kMaxSpin = 1'000'000U;

  volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(base_ + offset); }
  std::uintptr_t base_;
  ByteRing<kRing> rx_;
  ByteRing<kRing> tx_;
  std::uint32_t rx_overruns_ = 0;
  std::uint32_t rx_dropped_ = 0;
};

}  // namespace stewart::bsp::zynq
