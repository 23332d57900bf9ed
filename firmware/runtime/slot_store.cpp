#include "runtime/slot_store.hpp"

#include "protocol/bytes.hpp"
#include "protocol/crc32.hpp"

namespace stewart::runtime {
namespace {

std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::uint32_t crc_of(const std::uint8_t* p, std::size_t n) noexcept {
  protocol::Crc32 crc;
  crc.add(p, n);
  return crc.value();
}

}  // namespace

std::size_t SlotStore::check_slot(NorFlash& flash, int slot, std::uint32_t& seq, bool& written, bool& ok) noexcept {
  written = false;
  ok = flash.read(layout_.slot_address[slot], scratch_, kHeader);
  if (!ok) return 0;
  for (std::size_t i = 0; i < kHeader; ++i) written = written || scratch_[i] != 0xFFU;
  const std::uint32_t length = get_u32(scratch_ + 8);
  if (get_u32(scratch_) != kMagic || length == 0 || length > ParamStore::kImageMax) return 0;
  ok = flash.read(layout_.slot_address[slot] + kHeader, scratch_ + kHeader, length + 4U);
  if (!ok) return 0;
  if (crc_of(scratch_, kHeader + length) != get_u32(scratch_ + kHeader + length)) return 0;
  seq = get_u32(scratch_ + 4);
  return length;
}

SlotLoad SlotStore::load(NorFlash& flash, const std::uint8_t*& image, std::size_t& n) noexcept {
  n = 0;
  image = nullptr;
  newest_ = -1;
  std::uint32_t seq[2] = {0, 0};
  std::size_t len[2] = {0, 0};
  bool written[2] = {false, false};
  for (int s = 0; s < 2; ++s) {
    bool ok = true;
    len[s] = check_slot(flash, s, seq[s], written[s], ok);
    if (!ok) return SlotLoad::flash_error;
  }
  if (len[0] > 0 && len[1] > 0) {
    newest_ = static_cast<std::int32_t>(seq[1] - seq[0]) > 0 ? 1 : 0;
  } else if (len[0] > 0 || len[1] > 0) {
    newest_ = len[0] > 0 ? 0 : 1;
  }
  if (newest_ < 0) return written[0] || written[1] ? SlotLoad::corrupt : SlotLoad::empty;
  newest_seq_ = seq[newest_];
  bool ok = true;
  std::uint32_t again = 0;
  bool w = false;
  const std::size_t length = check_slot(flash, newest_, again, w, ok);  // back into scratch_
  if (!ok) return SlotLoad::flash_error;
  if (length == 0) return SlotLoad::corrupt;
  image = scratch_ + kHeader;
  n = length;
  return SlotLoad::ok;
}

bool SlotStore::begin_save(const std::uint8_t* image, std::size_t n) noexcept {
  if (state_ != State::idle || image == nullptr || n == 0 || n > ParamStore::kImageMax ||
      kHeader + n + 4U > layout_.sector_bytes) {
    return false;
  }
  protocol::ByteWriter w(buf_);
  w.u32(kMagic);
  w.u32(newest_ < 0 ? 1U : newest_seq_ + 1U);
  w.u32(static_cast<std::uint32_t>(n));
  w.bytes(image, n);
  w.u32(crc_of(buf_, kHeader + n));
  length_ = w.size();
  offset_ = 0;
  target_ = newest_ == 0 ? 1 : 0;
  state_ = State::erase;
  return true;
}

SlotStore::Progress SlotStore::fail() noexcept {
  state_ = State::idle;
  return Progress::failed;
}

SlotStore::Progress SlotStore::poll(NorFlash& flash) noexcept {
  bool ok = true;
  const std::uint32_t base = layout_.slot_address[target_];
  switch (state_) {
    case State::idle: return Progress::idle;
    case State::erase:
      if (!flash.begin_erase_sector(base)) return fail();
      state_ = State::wait_erase;
      return Progress::busy;
    case State::wait_erase:
    case State::wait_program:
      if (flash.busy(ok)) return Progress::busy;
      if (!ok) return fail();
      state_ = offset_ < length_ ? State::program : State::verify;
      return Progress::busy;
    case State::program: {
      // Up to the end of this page.
      const std::uint32_t address = base + static_cast<std::uint32_t>(offset_);
      const std::size_t room = layout_.page_bytes - address % layout_.page_bytes;
      const std::size_t chunk = length_ - offset_ < room ? length_ - offset_ : room;
      if (!flash.begin_program(address, buf_ + offset_, chunk)) return fail();
      offset_ += chunk;
      state_ = State::wait_program;
      return Progress::busy;
    }
    case State::verify: {
      if (!flash.read(base, scratch_, length_)) return fail();
      for (std::size_t i = 0; i < length_; ++i) {
        if (scratch_[i] != buf_[i]) return fail();
      }
      newest_ = target_;
      newest_seq_ = get_u32(buf_ + 4);
      state_ = State::idle;
      return Progress::done;
    }
  }
  return fail();
}

}  // namespace stewart::runtime
