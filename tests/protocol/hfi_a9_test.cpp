#include "protocol/hfi_a9.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "protocol/crc16.hpp"
#include "support/alloc_guard.hpp"

namespace {

using namespace stewart::protocol;

HfiFrame long_frame(std::uint32_t stamp) {
  HfiFrame f{HfiFrame::Type::gyro_accel_mag, stamp, {}};
  for (int i = 0; i < 9; ++i)
    f.value[i] = 0.125F * static_cast<float>(i + 1) - 0.4F + 1e-3F * static_cast<float>(stamp % 97);
  return f;
}
HfiFrame euler_frame(std::uint32_t stamp) {
  HfiFrame f{HfiFrame::Type::euler, stamp, {}};
  f.value[0] = 1.5F;
  f.value[1] = -2.25F;
  f.value[2] = 179.75F;
  return f;
}

std::vector<std::uint8_t> bytes_of(const HfiFrame& f) {
  std::vector<std::uint8_t> b(kHfiLongFrame);
  b.resize(encode_hfi_frame(f, b.data(), b.size()));
  return b;
}

struct Collect {
  std::vector<HfiFrame> frames;
  void feed(HfiA9Decoder& d, const std::vector<std::uint8_t>& b) {
    d.feed(b.data(), b.size(), [this](const HfiFrame& f) { frames.push_back(f); });
  }
};

bool same(const HfiFrame& a, const HfiFrame& b) {
  return a.type == b.type && a.stamp == b.stamp && std::memcmp(a.value, b.value, sizeof a.value) == 0;
}

TEST(HfiA9, FrameLayoutMatchesTheDatasheet) {
  const std::vector<std::uint8_t> b = bytes_of(euler_frame(0x01020304U));
  ASSERT_EQ(b.size(), kHfiShortFrame);
  EXPECT_EQ(b[0], 0xAA);
  EXPECT_EQ(b[1], 0x55);
  EXPECT_EQ(b[2], 0x14);  // LEN: frame length = LEN + 5
  EXPECT_EQ(b[7], 0x04);  // stamp, little endian
  EXPECT_EQ(b[10], 0x01);
  float roll;
  std::memcpy(&roll, &b[11], 4);
  EXPECT_EQ(roll, 1.5F);
  const std::uint16_t crc = crc16_modbus(b.data() + 2, b.size() - 4);
  EXPECT_EQ(b[b.size() - 2], crc & 0xFF);  // low byte first
  EXPECT_EQ(b[b.size() - 1], crc >> 8);
  EXPECT_EQ(bytes_of(long_frame(1)).size(), kHfiLongFrame);
}

TEST(HfiA9, RoundTripInOneChunkAndByteByByte) {
  std::vector<std::uint8_t> stream;
  std::vector<HfiFrame> sent;
  for (std::uint32_t k = 0; k < 50; ++k) {
    sent.push_back(long_frame(k));
    sent.push_back(euler_frame(k));
  }
  for (const HfiFrame& f : sent) {
    const auto b = bytes_of(f);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  HfiA9Decoder whole;
  Collect a;
  a.feed(whole, stream);
  ASSERT_EQ(a.frames.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_TRUE(same(a.frames[i], sent[i])) << i;
  EXPECT_EQ(whole.counters().bytes_skipped, 0U);
  HfiA9Decoder bytewise;
  std::size_t n = 0;
  HfiFrame f;
  for (std::uint8_t byte : stream) {
    if (bytewise.push(byte, f)) {
      EXPECT_TRUE(same(f, sent[n++]));
    }
    while (bytewise.poll(f)) EXPECT_TRUE(same(f, sent[n++]));
  }
  EXPECT_EQ(n, sent.size());
}

TEST(HfiA9, SplitAtEveryBytePosition) {
  std::vector<std::uint8_t> stream = bytes_of(long_frame(7));
  const auto e = bytes_of(euler_frame(8));
  stream.insert(stream.end(), e.begin(), e.end());
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    HfiA9Decoder d;
    Collect c;
    c.feed(d, std::vector<std::uint8_t>(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(cut)));
    c.feed(d, std::vector<std::uint8_t>(stream.begin() + static_cast<std::ptrdiff_t>(cut), stream.end()));
    ASSERT_EQ(c.frames.size(), 2U) << "cut at " << cut;
    EXPECT_TRUE(same(c.frames[0], long_frame(7)));
    EXPECT_TRUE(same(c.frames[1], euler_frame(8)));
  }
}

TEST(HfiA9, GarbageBadCrcAndTruncationAreSkippedAndCounted) {
  std::vector<std::uint8_t> stream = {0x00, 0xAA, 0x13, 0xAA, 0x55, 0x99, 0xFF};  // 7 bytes of noise
  auto good = bytes_of(long_frame(1));
  auto bad = bytes_of(euler_frame(2));
  bad[12] ^= 0x40;  // corrupt a payload byte: CRC mismatch
  auto truncated = bytes_of(long_frame(3));
  truncated.resize(30);
  for (const std::vector<std::uint8_t>* part : {&good, &bad, &truncated, &good})
    stream.insert(stream.end(), part->begin(), part->end());
  HfiA9Decoder d;
  Collect c;
  c.feed(d, stream);
  ASSERT_EQ(c.frames.size(), 2U);
  EXPECT_TRUE(same(c.frames[0], long_frame(1)));
  EXPECT_TRUE(same(c.frames[1], long_frame(1)));
  EXPECT_EQ(d.counters().frames, 2U);
  EXPECT_GE(d.counters().crc_errors, 2U);  // the corrupted frame and the truncated one
  EXPECT_EQ(d.counters().bytes_skipped, 7U + kHfiShortFrame + 30U);
}

TEST(HfiA9, AFrameHiddenInsideAFalseStartIsFound) {
  // A false header claiming a 49-byte frame, immediately followed by a real 25-byte frame:
  // the real one lies inside the false one's span and must still come out.
  std::vector<std::uint8_t> stream = {0xAA, 0x55, 0x2C};
  const auto e = bytes_of(euler_frame(5));
  stream.insert(stream.end(), e.begin(), e.end());
  const auto g = bytes_of(long_frame(6));
  stream.insert(stream.end(), g.begin(), g.end());
  HfiA9Decoder d;
  Collect c;
  c.feed(d, stream);
  ASSERT_EQ(c.frames.size(), 2U);
  EXPECT_TRUE(same(c.frames[0], euler_frame(5)));
  EXPECT_TRUE(same(c.frames[1], long_frame(6)));
}

TEST(HfiA9, RandomNoiseNeverCrashesAndRarelyFakesAFrame) {
  std::mt19937 rng(3);
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng() & 0xFFU);
  // Sprinkle sync words to make the decoder work hard.
  for (std::size_t i = 0; i + 2 < noise.size(); i += 97) {
    noise[i] = 0xAA;
    noise[i + 1] = 0x55;
    noise[i + 2] = (i % 2 != 0) ? 0x2C : 0x14;
  }
  HfiA9Decoder d;
  Collect c;
  c.feed(d, noise);
  // ~2,000 candidate headers, each passing a 16-bit CRC with probability 2^-16.
  EXPECT_LE(c.frames.size(), 2U);
  EXPECT_GE(d.counters().crc_errors, 1900U);
}

TEST(HfiA9, EncoderRefusesASmallBuffer) {
  std::uint8_t b[kHfiLongFrame];
  EXPECT_EQ(encode_hfi_frame(long_frame(1), b, kHfiLongFrame - 1), 0U);
  EXPECT_EQ(encode_hfi_frame(euler_frame(1), b, kHfiShortFrame), kHfiShortFrame);
  EXPECT_EQ(encode_hfi_frame(euler_frame(1), nullptr, 100), 0U);
}

TEST(HfiA9, DecodingAllocatesNothing) {
  const auto b = bytes_of(long_frame(1));
  HfiA9Decoder d;
  std::size_t n = 0;
  stewart::test::AllocGuard guard;
  for (int k = 0; k < 100; ++k) d.feed(b.data(), b.size(), [&n](const HfiFrame&) { ++n; });
  EXPECT_EQ(guard.count(), 0U);
  EXPECT_EQ(n, 100U);
}

}  // namespace
