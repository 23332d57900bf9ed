#include "protocol/witmotion.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "support/alloc_guard.hpp"

namespace {

using namespace stewart::protocol;

std::vector<std::uint8_t> packet(std::uint8_t type, std::int16_t a, std::int16_t b, std::int16_t c, std::int16_t t) {
  const std::int16_t raw[4] = {a, b, c, t};
  std::vector<std::uint8_t> out(kWitPacket);
  out.resize(encode_wit_packet(type, raw, out.data(), out.size()));
  return out;
}

std::vector<WitPacket> decode(WitMotionDecoder& d, const std::vector<std::uint8_t>& b) {
  std::vector<WitPacket> out;
  d.feed(b.data(), b.size(), [&out](const WitPacket& p) { out.push_back(p); });
  return out;
}

TEST(WitMotion, ScalesFollowTheProtocol) {
  std::vector<std::uint8_t> s = packet(0x51, 16384, -32768, 2048, 2512);  // accel
  const auto g = packet(0x52, 16384, -1638, 0, -150);                     // gyro
  const auto a = packet(0x53, 16384, -8192, 32767, 0);                    // angle
  s.insert(s.end(), g.begin(), g.end());
  s.insert(s.end(), a.begin(), a.end());
  WitMotionDecoder d;
  const auto p = decode(d, s);
  ASSERT_EQ(p.size(), 3U);
  EXPECT_EQ(p[0].type, WitPacket::Type::accel);
  EXPECT_FLOAT_EQ(p[0].value[0], 8.0F);  // 16384 / 32768 * 16 g
  EXPECT_FLOAT_EQ(p[0].value[1], -16.0F);
  EXPECT_FLOAT_EQ(p[0].value[2], 1.0F);
  EXPECT_FLOAT_EQ(p[0].temp_c, 25.12F);
  EXPECT_FLOAT_EQ(p[1].value[0], 1000.0F);  // deg/s
  EXPECT_FLOAT_EQ(p[1].temp_c, -1.5F);
  EXPECT_FLOAT_EQ(p[2].value[0], 90.0F);  // deg
  EXPECT_FLOAT_EQ(p[2].value[1], -45.0F);
  EXPECT_EQ(p[2].raw[2], 32767);
  EXPECT_EQ(d.counters().packets, 3U);
}

TEST(WitMotion, ChecksumIsTheLowByteOfTheSum) {
  const auto b = packet(0x53, 1, 2, 3, 4);
  unsigned sum = 0;
  for (int i = 0; i < 10; ++i) sum += b[static_cast<std::size_t>(i)];
  EXPECT_EQ(b[10], sum & 0xFFU);
}

TEST(WitMotion, SplitAtEveryBytePosition) {
  std::vector<std::uint8_t> s = packet(0x51, 100, 200, 300, 2500);
  const auto t = packet(0x53, -5, 6, -7, 0);
  s.insert(s.end(), t.begin(), t.end());
  for (std::size_t cut = 0; cut <= s.size(); ++cut) {
    WitMotionDecoder d;
    auto p = decode(d, std::vector<std::uint8_t>(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(cut)));
    const auto q = decode(d, std::vector<std::uint8_t>(s.begin() + static_cast<std::ptrdiff_t>(cut), s.end()));
    p.insert(p.end(), q.begin(), q.end());
    ASSERT_EQ(p.size(), 2U) << cut;
    EXPECT_EQ(p[1].raw[0], -5);
  }
}

TEST(WitMotion, GarbageBadChecksumsAndUnknownTypesAreCounted) {
  std::vector<std::uint8_t> s = {0x01, 0x55, 0x51, 0x00};  // noise, including a false sync
  auto bad = packet(0x52, 1, 2, 3, 4);
  bad[10] ^= 0x01;
  auto unknown = packet(0x54, 1, 2, 3, 4);  // magnetometer: valid, not used here
  auto good = packet(0x53, 10, 20, 30, 0);
  for (const std::vector<std::uint8_t>* part : {&bad, &unknown, &good}) s.insert(s.end(), part->begin(), part->end());
  WitMotionDecoder d;
  const auto p = decode(d, s);
  ASSERT_EQ(p.size(), 1U);
  EXPECT_EQ(p[0].raw[1], 20);
  EXPECT_GE(d.counters().checksum_errors, 1U);
  EXPECT_EQ(d.counters().unknown_types, 1U);
  EXPECT_EQ(d.counters().bytes_skipped, 4U + kWitPacket);
}

TEST(WitMotion, DecodingAllocatesNothing) {
  const auto b = packet(0x51, 1, 2, 3, 4);
  WitMotionDecoder d;
  std::size_t n = 0;
  stewart::test::AllocGuard guard;
  for (int k = 0; k < 100; ++k) d.feed(b.data(), b.size(), [&n](const WitPacket&) { ++n; });
  EXPECT_EQ(guard.count(), 0U);
  EXPECT_EQ(n, 100U);
}

}  // namespace
