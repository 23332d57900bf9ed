// The timing histogram: every bucket edge, the quantile bounds an operator reads, and a
// reader on another thread while the writer runs.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "runtime/timing_histogram.hpp"

namespace stewart::runtime {
namespace {

TEST(TimingHistogram, EveryBucketEdgeFallsOnItsSide) {
  EXPECT_EQ(timing_bucket(0), 0);
  EXPECT_EQ(timing_bucket(999), 0);
  for (int k = 0; k < kTimingBuckets - 1; ++k) {
    const std::uint32_t edge_ns = kTimingBoundUs[k] * 1000U;
    EXPECT_EQ(timing_bucket(edge_ns - 1U), k) << k;
    EXPECT_EQ(timing_bucket(edge_ns), k + 1) << k;
  }
  EXPECT_EQ(timing_bucket(0xFFFFFFFFU), kTimingBuckets - 1);
  for (int k = 1; k < kTimingBuckets - 1; ++k) EXPECT_GT(kTimingBoundUs[k], kTimingBoundUs[k - 1]);
}

TEST(TimingHistogram, QuantileBoundsAreTheBucketsThatHoldThem) {
  TimingHistogram h;
  EXPECT_EQ(timing_quantile_bound_us(h.snapshot(), 0.5), 0U);  // nothing recorded
  for (int i = 0; i < 98; ++i) h.record_ns(15'000);            // 10-20 us
  h.record_ns(70'000);                                         // 50-100 us
  h.record_ns(60'000'000);                                     // the open top bucket
  const TimingSnapshot s = h.snapshot();
  EXPECT_EQ(s.count, 100U);
  EXPECT_EQ(s.max_ns, 60'000'000U);
  EXPECT_EQ(timing_quantile_bound_us(s, 0.50), 20U);
  EXPECT_EQ(timing_quantile_bound_us(s, 0.98), 20U);
  EXPECT_EQ(timing_quantile_bound_us(s, 0.99), 100U);
  EXPECT_EQ(timing_quantile_bound_us(s, 1.00), 0xFFFFFFFFU);
}

TEST(TimingHistogram, AReaderOnAnotherThreadSeesWholeCountsThatOnlyGrow) {
  TimingHistogram h;
  constexpr std::uint32_t kSamples = 200'000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint32_t i = 0; i < kSamples; ++i) h.record_ns((i % 7U) * 3'000U);
    done.store(true);
  });
  TimingSnapshot last;
  int snapshots = 0;
  while (!done.load() || snapshots == 0) {
    const TimingSnapshot s = h.snapshot();
    EXPECT_GE(s.count, last.count);
    for (int k = 0; k < kTimingBuckets; ++k) EXPECT_GE(s.bucket[k], last.bucket[k]) << k;
    last = s;
    ++snapshots;
  }
  writer.join();
  const TimingSnapshot s = h.snapshot();
  std::uint64_t sum = 0;
  for (std::uint32_t b : s.bucket) sum += b;
  EXPECT_EQ(s.count, kSamples);
  EXPECT_EQ(sum, kSamples);
  EXPECT_EQ(s.max_ns, 18'000U);
}

}  // namespace
}  // namespace stewart::runtime
