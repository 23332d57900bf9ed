// Interrupt-driven Cadence UART (UG585 appendix B): received bytes go from the FIFO to a
// ring in the interrupt, queued bytes from a ring to the FIFO. One producer and one consumer
// per ring (the interrupt and the main loop), on one core: the indices are atomics, and a
// full ring drops bytes and counts them instead of blocking.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "uart.hpp"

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
  bool empty() const noexcept { return tail_.load(std::memory_order_acquire) == head_.load(std::memory_order_acquire); }

 private:
  std::uint8_t buf_[N] = {};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
};

class IrqUart {
 public:
  static constexpr std::size_t kRing = 2048;  // > 20 ms at 921600 baud

  explicit IrqUart(std::uintptr_t base) noexcept : uart_(base) {}

  // Uart::configure, then the receive interrupts on (trigger level and timeout); the
  // transmit interrupt is on only while bytes wait.
  void start(UartDivisors d) noexcept {
    using namespace cadence_uart;
    uart_.configure(d);
    uart_.reg(kRxWatermark) = kRxTrigger;
    uart_.reg(kRxTimeout) = kRxTimeoutChars;
    uart_.reg(kIsr) = kIrqAll;
    uart_.reg(kControl) = kRxEnable | kTxEnable | kRestartTimeout;
    uart_.reg(kIer) = kIrqRxTrigger | kIrqRxTimeout | kIrqRxOverrun;
  }

  // The interrupt: drain the receive FIFO, refill the transmit FIFO.
  void on_interrupt() noexcept {
    using namespace cadence_uart;
    const std::uint32_t pending = uart_.reg(kIsr) & uart_.reg(kImr);
    uart_.reg(kIsr) = pending;
    if ((pending & kIrqRxOverrun) != 0U) ++rx_overruns_;
    while ((uart_.reg(kStatus) & kRxEmpty) == 0U) {
      if (!rx_.push(static_cast<std::uint8_t>(uart_.reg(kFifo)))) ++rx_dropped_;
    }
    if ((pending & kIrqRxTimeout) != 0U) uart_.reg(kControl) = kRxEnable | kTxEnable | kRestartTimeout;
    fill_tx();
  }

  std::size_t read(std::uint8_t* out, std::size_t size) noexcept {
    std::size_t n = 0;
    while (n < size && rx_.pop(out[n])) ++n;
    return n;
  }
  // Queues what fits; the rest is dropped and counted (a full ring: > 20 ms unsent).
  void write(const std::uint8_t* data, std::size_t n) noexcept {
    std::size_t k = 0;
    while (k < n && tx_.push(data[k])) ++k;
    tx_dropped_ += static_cast<std::uint32_t>(n - k);
    uart_.reg(cadence_uart::kIer) = cadence_uart::kIrqTxEmpty;  // the interrupt takes it from here
  }

  // For a debugger (they are not in telemetry): bytes lost at each end.
  bool rx_pending() const noexcept { return !rx_.empty(); }
  std::uint32_t rx_overruns() const noexcept { return rx_overruns_; }
  std::uint32_t rx_dropped() const noexcept { return rx_dropped_; }
  std::uint32_t tx_dropped() const noexcept { return tx_dropped_; }

 private:
  void fill_tx() noexcept {
    using namespace cadence_uart;
    std::uint8_t b = 0;
    while ((uart_.reg(kStatus) & kTxFull) == 0U && tx_.pop(b)) uart_.reg(kFifo) = b;
    if (tx_.empty()) uart_.reg(kIdr) = kIrqTxEmpty;
  }

  static constexpr std::uint32_t kRxTrigger = 32;       // half the 64-byte FIFO
  static constexpr std::uint32_t kRxTimeoutChars = 10;  // in units of 4 bit times

  Uart uart_;
  ByteRing<kRing> rx_;
  ByteRing<kRing> tx_;
  std::uint32_t rx_overruns_ = 0;
  std::uint32_t rx_dropped_ = 0;
  std::uint32_t tx_dropped_ = 0;
};

}  // namespace stewart::bsp::zynq
