// A histogram of durations (a tick's wake-up lateness, the slow step's run time) that one
// thread writes and another reads: the figures an operator needs to judge a board's jitter
// on its first day, carried by the link's timing message (protocol/link_messages.hpp).
//
// Buckets on a 1-2-5 series of microseconds, so each reads as a plain bound ("99 % of the
// ticks woke within 50 us"): bucket 0 holds [0, 1) us, bucket k holds
// [kTimingBoundUs[k-1], kTimingBoundUs[k]) us, and the last everything from 50 ms up. A
// factor of 2-2.5 per bucket is enough to tell 10 us of jitter from 100 us, and 16 buckets
// cover both the lateness of a 1 kHz tick and a 10 ms slow step.
//
// One writer: it loads and stores each word (no read-modify-write, which costs an
// exclusive-access loop on ARM), so a reader on another thread sees every word whole, and a
// snapshot taken while the writer runs may lag it by the sample in flight.
#pragma once

#include <atomic>
#include <cstdint>

namespace stewart::runtime {

inline constexpr int kTimingBuckets = 16;
// Upper bound of bucket k in microseconds (k < kTimingBuckets - 1); the last is open.
inline constexpr std::uint32_t kTimingBoundUs[kTimingBuckets - 1] = {1,   2,    5,    10,   20,    50,    100,  200,
                                                                     500, 1000, 2000, 5000, 10000, 20000, 50000};

constexpr int timing_bucket(std::uint32_t ns) noexcept {
  int k = 0;
  while (k < kTimingBuckets - 1 && ns >= kTimingBoundUs[k] * 1000U) ++k;
  return k;
}

struct TimingSnapshot {
  std::uint32_t count = 0;  // samples since start (wraps after 49 days at 1 kHz)
  std::uint32_t max_ns = 0;
  std::uint32_t bucket[kTimingBuckets] = {};
};

// The upper bound (us) of the bucket that holds the p-quantile sample (0 < p <= 1), so "p99
// <= 50 us"; 0 when there is no sample, and 0xFFFFFFFF when it lies in the open top bucket.
inline std::uint32_t timing_quantile_bound_us(const TimingSnapshot& s, double p) noexcept {
  std::uint64_t total = 0;
  for (std::uint32_t b : s.bucket) total += b;
  if (total == 0) return 0;
  const double rank = p * static_cast<double>(total);
  std::uint64_t seen = 0;
  for (int k = 0; k < kTimingBuckets - 1; ++k) {
    seen += s.bucket[k];
    if (static_cast<double>(seen) >= rank) return kTimingBoundUs[k];
  }
  return 0xFFFFFFFFU;
}

class TimingHistogram {
 public:
  void record_ns(std::uint32_t ns) noexcept {
    std::atomic<std::uint32_t>& b = bucket_[timing_bucket(ns)];
    b.store(b.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
    if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
  }
  TimingSnapshot snapshot() const noexcept {
    TimingSnapshot s;
    s.count = count_.load(std::memory_order_acquire);
    s.max_ns = max_ns_.load(std::memory_order_relaxed);
    for (int k = 0; k < kTimingBuckets; ++k) s.bucket[k] = bucket_[k].load(std::memory_order_relaxed);
    return s;
  }

 private:
  std::atomic<std::uint32_t> count_{0};
  std::atomic<std::uint32_t> max_ns_{0};
  std::atomic<std::uint32_t> bucket_[kTimingBuckets] = {};
};

}  // namespace stewart::runtime
