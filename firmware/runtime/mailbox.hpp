// A sequence-numbered double buffer between the two loops (docs/architecture.md 2): one writer,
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
  static_assert(std::is_trivially_copyable_v<T>, "Mailbox: T is copied as raw words");
  static_assert(alignof(T) >= 4, "Mailbox: T is copied as aligned 32-bit words");

 public:
  static constexpr int kReadAttempts = 4;
  static constexpr std::size_t kWords = sizeof(T) / 4U;  // alignof(T) >= 4: no tail

  // Publishes `value`. `preempt(k)` is called before copy step k (k = 0 .. kWords) and once
  // more before the publication itself (k = kWords + 1): a test hook that lets the reader
  // run at every point of the post, which therefore copies word by word. Without a hook
  // the value is copied in blocks (copy_all).
  template <class Preempt>
  void post(const T& value, Preempt&& preempt) noexcept {
    constexpr bool hooked = !std::is_same_v<std::decay_t<Preempt>, NoHook>;
    const std::uint32_t next = seq_.load(std::memory_order_relaxed) + 1U;
    Slot& slot = slots_[next & 1U];
    if constexpr (hooked) {
      for (std::size_t k = 0; k < kWords; ++k) {
        preempt(k);
        copy_word(slot.bytes, &value, k);
      }
      preempt(kWords);
    } else {
      copy_all(slot.bytes, &value);
    }
    std::atomic_thread_fence(std::memory_order_release);
    if constexpr (hooked) preempt(kWords + 1U);
    seq_.store(next, std::memory_order_release);
  }
  void post(const T& value) noexcept { post(value, NoHook{}); }

  // Copies the newest value into `out` if one was published after `last_seq`; updates
  // `last_seq`. False: nothing unseen (or, after kReadAttempts, a reader starved by posts).
  bool take(T& out, std::uint32_t& last_seq) const noexcept {
    for (int attempt = 0; attempt < kReadAttempts; ++attempt) {
      const std::uint32_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 == last_seq) return false;
      copy_all(&out, slots_[s1 & 1U].bytes);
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
  // Word k from src to dst, both 4-byte aligned. The empty asm keeps the words apart: for
  // the test hook, and so that the compiler does not fold the loop into a call to the C
  // library's memcpy, which on the Cortex-A9 costs several times the loads and stores
  // (this runs inside the 1 kHz tick).
  static void copy_word(void* dst, const void* src, std::size_t k) noexcept {
    std::uint32_t w;
    std::memcpy(&w, static_cast<const unsigned char*>(__builtin_assume_aligned(src, 4)) + k * 4U, 4U);
    std::memcpy(static_cast<unsigned char*>(__builtin_assume_aligned(dst, 4)) + k * 4U, &w, 4U);
    asm volatile("" ::: "memory");
  }

  struct NoHook {
    void operator()(std::size_t) const noexcept {}
  };

  // All of a T from src to dst, both 4-byte aligned: 16-byte blocks, each a fixed-size
  // copy that the compiler expands in line (one load-multiple and one store-multiple on the
  // Cortex-A9, where word by word costs four instructions a word), then the last words.
  static void copy_all(void* dst, const void* src) noexcept {
    constexpr std::size_t kBlocks = kWords / 4U;
    auto* d = static_cast<unsigned char*>(__builtin_assume_aligned(dst, 4));
    const auto* s = static_cast<const unsigned char*>(__builtin_assume_aligned(src, 4));
#pragma GCC unroll 8
    for (std::size_t b = 0; b < kBlocks; ++b) {
      std::memcpy(d + b * 16U, s + b * 16U, 16U);
      asm volatile("" ::: "memory");
    }
#pragma GCC unroll 4
    for (std::size_t k = kBlocks * 4U; k < kWords; ++k) copy_word(dst, src, k);
  }

  struct Slot {
    alignas(8) unsigned char bytes[kWords * 4U];
  };
  Slot slots_[2] = {};
  std::atomic<std::uint32_t> seq_{0};
};

}  // namespace stewart::runtime
