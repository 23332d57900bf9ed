#include "protocol/link_frame.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "protocol/crc16.hpp"
#include "support/alloc_guard.hpp"

namespace {

using namespace stewart::protocol;
using Bytes = std::vector<std::uint8_t>;

Bytes frame_of(const Bytes& payload) {
  Bytes out(kLinkMaxFrame);
  out.resize(encode_link_frame(payload.data(), payload.size(), out.data(), out.size()));
  return out;
}

std::vector<Bytes> decode(LinkDecoder& d, const Bytes& stream) {
  std::vector<Bytes> got;
  d.feed(stream.data(), stream.size(), [&got](const std::uint8_t* p, std::size_t n) { got.emplace_back(p, p + n); });
  return got;
}

Bytes random_payload(std::mt19937& rng, std::size_t n, int zero_percent) {
  Bytes p(n);
  for (auto& b : p) b = (static_cast<int>(rng() % 100) < zero_percent) ? 0 : static_cast<std::uint8_t>(1 + rng() % 255);
  return p;
}

TEST(LinkFrame, RoundTripEverySizeAndZeroDensity) {
  std::mt19937 rng(1);
  for (std::size_t n = 0; n <= kLinkMaxPayload; ++n) {
    for (int zeros : {0, 5, 50, 100}) {
      const Bytes p = random_payload(rng, n, zeros);
      const Bytes f = frame_of(p);
      ASSERT_FALSE(f.empty()) << n;
      ASSERT_EQ(f.back(), 0);
      for (std::size_t i = 0; i + 1 < f.size(); ++i) ASSERT_NE(f[i], 0) << "a zero inside the frame";
      LinkDecoder d;
      const auto got = decode(d, f);
      ASSERT_EQ(got.size(), 1U) << n << " bytes, " << zeros << " % zeros";
      EXPECT_EQ(got[0], p);
    }
  }
}

TEST(LinkFrame, TrailerIsTheCcittCrcHighByteFirst) {
  const Bytes p = {0x31, 0x32, 0x33, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39};  // "123456789"
  const Bytes f = frame_of(p);
  // No zero in payload or CRC (0x29B1): one COBS block, code 12, then data, CRC, delimiter.
  const Bytes want = {12, 0x31, 0x32, 0x33, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x29, 0xB1, 0};
  EXPECT_EQ(f, want);
}

TEST(LinkFrame, SplitAtEveryBytePosition) {
  std::mt19937 rng(2);
  const Bytes a = random_payload(rng, 40, 20), b = random_payload(rng, 300, 3);
  Bytes s = frame_of(a);
  const Bytes fb = frame_of(b);
  s.insert(s.end(), fb.begin(), fb.end());
  for (std::size_t cut = 0; cut <= s.size(); ++cut) {
    LinkDecoder d;
    auto got = decode(d, Bytes(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(cut)));
    const auto more = decode(d, Bytes(s.begin() + static_cast<std::ptrdiff_t>(cut), s.end()));
    got.insert(got.end(), more.begin(), more.end());
    ASSERT_EQ(got.size(), 2U) << cut;
    EXPECT_EQ(got[0], a);
    EXPECT_EQ(got[1], b);
  }
}

TEST(LinkFrame, CorruptionCostsOnlyTheFrameItHits) {
  std::mt19937 rng(3);
  const Bytes a = random_payload(rng, 20, 10), b = random_payload(rng, 20, 10), c = random_payload(rng, 20, 10);
  Bytes bad = frame_of(b);
  bad[5] = static_cast<std::uint8_t>(bad[5] == 0x7F ? 0x7E : 0x7F);  // a flipped byte
  Bytes truncated = frame_of(c);
  truncated.erase(truncated.begin() + 3, truncated.begin() + 9);  // bytes lost
  Bytes s = {0x00, 0x00};                                         // idle delimiters
  for (const Bytes* part : {&bad, &truncated}) s.insert(s.end(), part->begin(), part->end());
  const Bytes fa = frame_of(a);
  s.insert(s.end(), fa.begin(), fa.end());
  Bytes oversized(kLinkMaxFrame + 10, 0x41);
  oversized.push_back(0);
  s.insert(s.end(), oversized.begin(), oversized.end());
  s.insert(s.end(), fa.begin(), fa.end());
  LinkDecoder d;
  const auto got = decode(d, s);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], a);
  EXPECT_EQ(d.counters().empty, 2U);
  EXPECT_EQ(d.counters().oversized, 1U);
  EXPECT_EQ(d.counters().crc_errors + d.counters().malformed, 2U);
  EXPECT_EQ(d.counters().frames, 2U);
}

TEST(LinkFrame, MalformedCobsIsRejected) {
  // Code 5 promises four data bytes but the frame ends after two.
  const Bytes s = {0x05, 0x11, 0x22, 0x00};
  LinkDecoder d;
  EXPECT_TRUE(decode(d, s).empty());
  EXPECT_EQ(d.counters().malformed, 1U);
  // One byte of data is shorter than the CRC.
  const Bytes t = {0x02, 0x11, 0x00};
  EXPECT_TRUE(decode(d, t).empty());
  EXPECT_EQ(d.counters().malformed, 2U);
}

TEST(LinkFrame, RandomNoiseRarelyFakesAFrame) {
  std::mt19937 rng(4);
  Bytes noise(300000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng() % 64 == 0 ? 0 : rng() & 0xFFU);
  LinkDecoder d;
  const auto got = decode(d, noise);
  // ~4,700 delimited chunks, each passing COBS and a 16-bit CRC with probability < 2^-16.
  EXPECT_LE(got.size(), 2U);
  EXPECT_GT(d.counters().crc_errors + d.counters().malformed + d.counters().empty, 4000U);
}

TEST(LinkFrame, EncoderRefusesWhatDoesNotFit) {
  Bytes big(kLinkMaxPayload + 1, 1), out(2 * kLinkMaxFrame);
  EXPECT_EQ(encode_link_frame(big.data(), big.size(), out.data(), out.size()), 0U);
  EXPECT_EQ(encode_link_frame(big.data(), 10, out.data(), 5), 0U);
  EXPECT_GT(encode_link_frame(nullptr, 0, out.data(), out.size()), 0U);  // an empty message is fine
  EXPECT_EQ(encode_link_frame(nullptr, 3, out.data(), out.size()), 0U);
}

TEST(LinkFrame, FramingAllocatesNothing) {
  const Bytes p(100, 7);
  Bytes f(kLinkMaxFrame);
  LinkDecoder d;
  std::size_t n = 0;
  stewart::test::AllocGuard guard;
  for (int k = 0; k < 50; ++k) {
    const std::size_t len = encode_link_frame(p.data(), p.size(), f.data(), f.size());
    d.feed(f.data(), len, [&n](const std::uint8_t*, std::size_t) { ++n; });
  }
  EXPECT_EQ(guard.count(), 0U);
  EXPECT_EQ(n, 50U);
}

}  // namespace
