// A simulated NOR flash for the parameter store's tests (runtime/slot_store.hpp): erase to
// 0xFF, program that can only clear bits, each operation busy for a while, and a power cut
// after any number of operations (the last one possibly half done).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "runtime/slot_store.hpp"

namespace stewart::test {

inline constexpr std::uint32_t kSector = 64 * 1024;
inline constexpr runtime::SlotLayout kSimFlashLayout{{0x00FE0000U, 0x00FF0000U}, kSector, 256};
inline constexpr std::uint32_t kFlashBytes = 16U * 1024U * 1024U;

class SimFlash final : public runtime::NorFlash {
 public:
  SimFlash() : mem(kFlashBytes, 0xFF) {}

  bool read(std::uint32_t a, std::uint8_t* out, std::size_t n) noexcept override {
    if (fail_reads || a + n > mem.size()) return false;
    std::memcpy(out, mem.data() + a, n);
    return true;
  }
  bool begin_erase_sector(std::uint32_t a) noexcept override {
    if (!start_op()) return cut_result();
    const std::uint32_t base = a / kSector * kSector;
    // A cut erase may leave the sector anywhere between: half of it here.
    const std::uint32_t n = half_done_ ? kSector / 2 : kSector;
    std::memset(mem.data() + base, 0xFF, n);
    return true;
  }
  bool begin_program(std::uint32_t a, const std::uint8_t* d, std::size_t n) noexcept override {
    EXPECT_LE(a % 256 + n, 256U) << "a program crosses a page";
    if (!start_op()) return cut_result();
    if (fail_program) return false;
    const std::size_t m = half_done_ ? n / 2 : n;
    for (std::size_t i = 0; i < m; ++i) {
      if (a + i == stuck_address) continue;  // a bit that will not clear
      mem[a + i] &= d[i];
    }
    return true;
  }
  bool busy(bool& ok) noexcept override {
    ok = !fail_busy;
    if (busy_left_ > 0) {
      --busy_left_;
      return true;
    }
    return false;
  }

  std::vector<std::uint8_t> mem;
  int ops = 0;            // erases and programs started
  int cut_after = -1;     // the power goes after this many (-1: never)
  bool cut_half = false;  // ... the last one half done
  bool fail_reads = false;
  bool fail_program = false;
  bool fail_busy = false;
  std::uint32_t stuck_address = 0xFFFFFFFFU;

 private:
  bool start_op() {
    half_done_ = false;
    if (cut_after >= 0 && ops >= cut_after) {
      // The op that the cut lands in: none of it, or half of it if asked, then nothing more.
      if (cut_half && ops == cut_after) {
        half_done_ = true;
        ++ops;
        return true;
      }
      ++ops;
      return false;
    }
    ++ops;
    busy_left_ = 3;
    return true;
  }
  bool cut_result() { return true; }  // the board does not know: it has lost power
  bool half_done_ = false;
  int busy_left_ = 0;
};

}  // namespace stewart::test
