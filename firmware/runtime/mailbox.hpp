// A sequence-numbered double buffer between the two loops (ARCHITECTURE.md 2): one writer,
// one reader, either of which may preempt the other (the 1 kHz tick interrupts the slow
// step; on a host both run in order).
//
// The writer fills the slot the last publication did not use, then publishes by storing
// the sequence number, so a reader always copies a slot that is complete. A reader that is
// itself preempted long enough for two publications retries (seqlock), a bounded number of
// times; a tick, which nothing preempts, never needs to.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace stewart::runtime {

template <class T>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T>, "Mailbox: T is copied word by word");

 public:
  static constexpr int kReadAttempts = 4;
  static constexpr std::size_t kWords = (sizeof(T) + 3U) / 4U;

  // Publishes `value`. `preempt(k)` is called before copy step k (k = 0 .. kWords) and once
  // more before the publication itself (k = kWords + 1): a test hook that lets the reader
  // run at every point of the post; in firmware it is the empty default.
  template <class Preempt>
  void post(const T& value, Preempt&& preempt) noexcept {
    const std::uint32_t next = seq_.load(std::memory_order_relaxed) + 1U;
    Slot& slot = slots_[next & 1U];
    const auto* src = reinterpret_cast<const unsigned char*>(&value);
    for (std::size_t k = 0; k < kWords; ++k) {
      preempt(k);
      const std::size_t n = (k + 1U) * 4U <= sizeof(T) ? 4U : sizeof(T) - k * 4U;
      std::memcpy(slot.bytes + k * 4U, src + k * 4U, n);
      std::atomic_signal_fence(std::memory_order_seq_cst);  // keep the steps apart for the hook
    }
    preempt(kWords);
    std::atomic_thread_fence(std::memory_order_release);
    preempt(kWords + 1U);
    seq_.store(next, std::memory_order_release);
  }
  void post(const T& value) noexcept {
    post(value, [](std::size_t) {});
  }

  // Copies the newest value into `out` if one was published after `last_seq`; updates
  // `last_seq`. False: nothing unseen (or, after kReadAttempts, a reader starved by posts).
  bool take(T& out, std::uint32_t& last_seq) const noexcept {
    for (int attempt = 0; attempt < kReadAttempts; ++attempt) {
      const std::uint32_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 == last_seq) return false;
      std::memcpy(&out, slots_[s1 & 1U].bytes, sizeof(T));
      std::atomic_thread_fence(std::memory_order_acquire);
      const std::uint32_t s2 = seq_.load(std::memory_order_relaxed);
      // One publication during the copy wrote the other slot; two may have written ours.
      if (s2 - s1 < 2U) {
        last_seq = s1;
        return true;
      }
    }
    return false;
  }

  std::uint32_t sequence() const noexcept { return seq_.load(std::memory_order_acquire); }

 private:
  struct Slot {
    alignas(8) unsigned char bytes[kWords * 4U];
  };
  Slot slots_[2] = {};
  std::atomic<std::uint32_t> seq_{0};
};

}  // namespace stewart::runtime
