// The Zynq-7000's QSPI controller in I/O mode (UG585 chapter 12, "Quad-SPI Flash
// Controller"; register offsets and bits as the TRM gives them) driving one serial NOR flash
// with the plain single-line commands every such part has: READ ID, READ, WRITE ENABLE,
// READ STATUS, SECTOR ERASE, PAGE PROGRAM. It is the NorFlash of the parameter store
// (runtime/slot_store.hpp): erase and program are only started here, and busy() reads the
// status register once per call, so no call waits for the flash's own work.
//
// A transfer: chip select driven low by hand (manual CS), one 32-bit word into the TX FIFO,
// the word it clocks in read from the RX FIFO, and so on, then chip select high. Bytes leave
// a TX word least significant first; a short last word goes through TXD1-3, and its
// received bytes sit in the top of the RX word. Every wait is bounded: a controller or
// flash that does not answer fails the call instead of hanging the main loop.
//
// Set up by the first-stage boot loader (a documented boot step, docs/zynq.md):
// the QSPI reference clock (LQSPI_CLK_CTRL) and the MIO pins 1-6. The driver leaves linear
// (memory-mapped) mode off, in case the boot ROM left it on.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mmio.hpp"
#include "runtime/slot_store.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kQspiBase = 0xE000D000U;

class Qspi final : public runtime::NorFlash {
 public:
  // Registers.
  static constexpr std::uintptr_t kConfig = 0x00, kIntrStatus = 0x04, kIntrDisable = 0x0C, kEnable = 0x14, kTxd0 = 0x1C,
                                  kRxData = 0x20, kTxThreshold = 0x28, kRxThreshold = 0x2C, kTxd1 = 0x80, kTxd2 = 0x84,
                                  kTxd3 = 0x88, kLinearConfig = 0xA0;
  // Config bits.
  static constexpr std::uint32_t kIfMode = 1U << 31;      // flash memory interface
  static constexpr std::uint32_t kHoldBDrive = 1U << 19;  // drive HOLD_B high (no pull-up needed)
  static constexpr std::uint32_t kManualCs = 1U << 14;
  // Chip select, active low: bit 10 is the flash on the first select line. Bits 11-13 stay
  // set (reserved on the Zynq-7000; in QEMU's model they select further flashes).
  static constexpr std::uint32_t kCsFlash0 = 1U << 10;
  static constexpr std::uint32_t kCsNone = 0xFU << 10;
  static constexpr std::uint32_t kFifoWidth32 = 3U << 6;
  static constexpr std::uint32_t kMaster = 1U << 0;
  static constexpr std::uint32_t kRxNotEmpty = 1U << 4;
  static constexpr std::uint32_t kLinearMode = 1U << 31;
  static constexpr std::uint32_t kAllInterrupts = 0x7FU;
  static constexpr std::uint32_t kMaxSpin = 100'000U;

  // Flash commands.
  static constexpr std::uint8_t kReadId = 0x9F, kRead = 0x03, kWriteEnable = 0x06, kReadStatus = 0x05,
                                kSectorErase = 0xD8, kPageProgram = 0x02;
  static constexpr std::uint8_t kStatusBusy = 1U << 0, kStatusWriteEnabled = 1U << 1;
  static constexpr std::size_t kMaxPage = 256;

  Qspi(std::uint32_t baud_div_code, std::uint32_t flash_bytes) noexcept
      : baud_(baud_div_code & 7U), flash_bytes_(flash_bytes) {}

  // Controller in I/O mode, flash deselected; the flash's JEDEC id (manufacturer, type,
  // capacity; 0 if nothing answers: all-zero or all-one bytes).
  std::uint32_t init() noexcept;

  bool read(std::uint32_t address, std::uint8_t* out, std::size_t n) noexcept override;
  bool begin_erase_sector(std::uint32_t address) noexcept override;
  bool begin_program(std::uint32_t address, const std::uint8_t* data, std::size_t n) noexcept override;
  bool busy(bool& ok) noexcept override;

 private:
  static volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(kQspiBase + offset); }
  void select(bool on) noexcept;
  // Clocks `n` bytes (1-4) out of `tx` and the same number in; false on a timeout.
  bool word(const std::uint8_t* tx, std::uint8_t* rx, std::size_t n) noexcept;
  // One whole transaction: `head` (command and address), then `n` bytes of `out` (written
  // when `in` is null, else clocked out as zeros and what comes back stored in `in`).
  bool transaction(const std::uint8_t* head, std::size_t head_n, const std::uint8_t* out, std::uint8_t* in,
                   std::size_t n) noexcept;
  bool write_enable() noexcept;
  bool in_range(std::uint32_t address, std::size_t n) const noexcept {
    return address < flash_bytes_ && n <= flash_bytes_ - address;
  }

  std::uint32_t baud_;
  std::uint32_t flash_bytes_;
  std::uint32_t config_ = 0;
};

}  // namespace stewart::bsp::zynq
