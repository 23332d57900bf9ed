// Two slots in a NOR flash for the parameter image (runtime/param_store.hpp), so that power
// lost during a save keeps the previous set (docs/architecture.md 11; the Zynq's QSPI flash).
//
// Each slot is one erase sector holding
//   u32 magic "STWS" | u32 sequence | u32 length | image[length] | u32 CRC-32 of all before
// A save goes to the slot that does not hold the newest valid set: erase it, program it page
// by page in address order, read it back. Until its last page is programmed the slot fails
// its CRC, so a cut at any point (after the erase, inside any page) leaves the other slot
// as the newest valid one; once it is programmed, its sequence is the higher one. At boot
// the valid slot with the later sequence (serial arithmetic: it may wrap) is loaded.
//
// Flash work is split into steps that each issue one command or read one status, and
// poll() runs one step per call, so that a sector erase (up to seconds on a real part)
// never holds up the main loop that also runs the slow step. No heap; the flash is an
// interface the board implements (bsp/zynq/qspi.hpp) and tests simulate.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/param_store.hpp"

namespace stewart::runtime {

// What the store needs of a NOR flash. Erase and program are started and then run on their
// own; busy() is true until the last one has finished. Program stays inside one page.
class NorFlash {
 public:
  virtual bool read(std::uint32_t address, std::uint8_t* out, std::size_t n) noexcept = 0;
  virtual bool begin_erase_sector(std::uint32_t address) noexcept = 0;
  virtual bool begin_program(std::uint32_t address, const std::uint8_t* data, std::size_t n) noexcept = 0;
  // False with ok = false when the flash does not answer.
  virtual bool busy(bool& ok) noexcept = 0;

 protected:
  ~NorFlash() = default;
};

struct SlotLayout {
  std::uint32_t slot_address[2];
  std::uint32_t sector_bytes;
  std::uint32_t page_bytes;
};

enum class SlotLoad : std::uint8_t { ok, empty, corrupt, flash_error };

class SlotStore {
 public:
  static constexpr std::size_t kHeader = 12;
  static constexpr std::size_t kSlotMax = kHeader + ParamStore::kImageMax + 4;
  static constexpr std::uint32_t kMagic = 0x53575453U;  // "STWS" little-endian

  explicit SlotStore(const SlotLayout& layout) noexcept : layout_(layout) {}

  // Reads both slots; on ok `image` points at the newest valid image (`n` bytes, inside the
  // store, valid until its next call). empty: neither slot was ever written (both erased);
  // corrupt: nothing valid in a slot that was written.
  SlotLoad load(NorFlash& flash, const std::uint8_t*& image, std::size_t& n) noexcept;

  enum class Progress : std::uint8_t { idle, busy, done, failed };
  // Starts writing `image` (copied) to the other slot; false if a save is under way or the
  // image does not fit.
  bool begin_save(const std::uint8_t* image, std::size_t n) noexcept;
  // One step of the save; done or failed once, then idle.
  Progress poll(NorFlash& flash) noexcept;
  bool saving() const noexcept { return state_ != State::idle; }

  // Which slot holds the newest valid set (-1: none), and its sequence number.
  int newest_slot() const noexcept { return newest_; }
  std::uint32_t newest_sequence() const noexcept { return newest_seq_; }

 private:
  enum class State : std::uint8_t { idle, erase, wait_erase, program, wait_program, verify };

  // The slot's length if it holds a valid set (its sequence in `seq`), 0 if not;
  // `written` says whether it holds anything but erased bytes.
  std::size_t check_slot(NorFlash& flash, int slot, std::uint32_t& seq, bool& written, bool& ok) noexcept;
  Progress fail() noexcept;

  SlotLayout layout_;
  int newest_ = -1;
  std::uint32_t newest_seq_ = 0;
  State state_ = State::idle;
  int target_ = 0;
  std::size_t length_ = 0;  // bytes of buf_ to program
  std::size_t offset_ = 0;  // next byte to program
  std::uint8_t buf_[kSlotMax] = {};
  std::uint8_t scratch_[kSlotMax] = {};
};

}  // namespace stewart::runtime
