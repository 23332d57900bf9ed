#include "qspi.hpp"

namespace stewart::bsp::zynq {
namespace {

void address_bytes(std::uint8_t command, std::uint32_t address, std::uint8_t (&head)[4]) noexcept {
  head[0] = command;
  head[1] = static_cast<std::uint8_t>(address >> 16);
  head[2] = static_cast<std::uint8_t>(address >> 8);
  head[3] = static_cast<std::uint8_t>(address);
}

}  // namespace

std::uint32_t Qspi::init() noexcept {
  reg(kEnable) = 0;
  reg(kIntrDisable) = kAllInterrupts;
  reg(kLinearConfig) = reg(kLinearConfig) & ~kLinearMode;
  config_ = kIfMode | kHoldBDrive | kManualCs | kCsNone | kFifoWidth32 | (baud_ << 3) | kMaster;
  reg(kConfig) = config_;
  reg(kTxThreshold) = 1;
  reg(kRxThreshold) = 1;
  reg(kEnable) = 1;
  // Whatever an earlier user left in the receive FIFO.
  for (std::uint32_t spin = 0; spin < kMaxSpin && (reg(kIntrStatus) & kRxNotEmpty) != 0U; ++spin) {
    const std::uint32_t stale = reg(kRxData);
    (void)stale;
  }
  const std::uint8_t head[1] = {kReadId};
  std::uint8_t id[3] = {};
  if (!transaction(head, 1, nullptr, id, 3)) return 0;
  const std::uint32_t v = (static_cast<std::uint32_t>(id[0]) << 16) | (static_cast<std::uint32_t>(id[1]) << 8) | id[2];
  return v == 0U || v == 0xFFFFFFU ? 0U : v;
}

void Qspi::select(bool on) noexcept { reg(kConfig) = on ? (config_ & ~kCsFlash0) : config_; }

bool Qspi::word(const std::uint8_t* tx, std::uint8_t* rx, std::size_t n) noexcept {
  std::uint32_t w = 0;
  for (std::size_t i = 0; i < n; ++i) w |= static_cast<std::uint32_t>(tx[i]) << (8U * i);
  static constexpr std::uintptr_t kTx[5] = {0, kTxd1, kTxd2, kTxd3, kTxd0};
  reg(kTx[n]) = w;
  std::uint32_t spin = 0;
  while (spin < kMaxSpin && (reg(kIntrStatus) & kRxNotEmpty) == 0U) ++spin;
  if (spin == kMaxSpin) return false;
  const std::uint32_t r = reg(kRxData) >> (8U * (4U - n));
  if (rx != nullptr) {
    for (std::size_t i = 0; i < n; ++i) rx[i] = static_cast<std::uint8_t>(r >> (8U * i));
  }
  return true;
}

bool Qspi::transaction(const std::uint8_t* head, std::size_t head_n, const std::uint8_t* out, std::uint8_t* in,
                       std::size_t n) noexcept {
  static constexpr std::uint8_t kZeros[4] = {};
  select(true);
  bool ok = word(head, nullptr, head_n);
  for (std::size_t done = 0; ok && done < n;) {
    const std::size_t k = n - done < 4 ? n - done : 4;
    ok = in != nullptr ? word(kZeros, in + done, k) : word(out + done, nullptr, k);
    done += k;
  }
  select(false);
  return ok;
}

bool Qspi::write_enable() noexcept {
  const std::uint8_t head[1] = {kWriteEnable};
  return transaction(head, 1, nullptr, nullptr, 0);
}

bool Qspi::read(std::uint32_t address, std::uint8_t* out, std::size_t n) noexcept {
  if (out == nullptr || !in_range(address, n)) return false;
  std::uint8_t head[4];
  address_bytes(kRead, address, head);
  return transaction(head, 4, nullptr, out, n);
}

bool Qspi::begin_erase_sector(std::uint32_t address) noexcept {
  if (!in_range(address, 1) || !write_enable()) return false;
  std::uint8_t head[4];
  address_bytes(kSectorErase, address, head);
  return transaction(head, 4, nullptr, nullptr, 0);
}

bool Qspi::begin_program(std::uint32_t address, const std::uint8_t* data, std::size_t n) noexcept {
  if (data == nullptr || n == 0 || n > kMaxPage || address % kMaxPage + n > kMaxPage || !in_range(address, n) ||
      !write_enable()) {
    return false;
  }
  std::uint8_t head[4];
  address_bytes(kPageProgram, address, head);
  return transaction(head, 4, data, nullptr, n);
}

bool Qspi::busy(bool& ok) noexcept {
  const std::uint8_t head[1] = {kReadStatus};
  std::uint8_t status = 0xFF;
  ok = transaction(head, 1, nullptr, &status, 1);
  return ok && (status & kStatusBusy) != 0U;
}

}  // namespace stewart::bsp::zynq
