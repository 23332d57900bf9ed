#include "protocol/crc32.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

namespace {

using stewart::protocol::Crc32;

std::uint32_t crc_of(const char* s) {
  Crc32 c;
  c.add(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s));
  return c.value();
}

TEST(Crc32, KnownValues) {
  // Check values of CRC-32/ISO-HDLC (the zlib / IEEE 802.3 CRC).
  EXPECT_EQ(crc_of(""), 0x00000000U);
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339U);
}

TEST(Crc32, WordsAreLittleEndian) {
  Crc32 words;
  words.add_u32(0x04030201U);
  const std::uint8_t bytes[] = {1, 2, 3, 4};
  Crc32 raw;
  raw.add(bytes, sizeof bytes);
  EXPECT_EQ(words.value(), raw.value());
}

TEST(Crc32, DetectsEverySingleBitFlip) {
  std::uint8_t msg[32];
  for (int i = 0; i < 32; ++i) msg[i] = static_cast<std::uint8_t>(i * 37 + 11);
  Crc32 ref;
  ref.add(msg, sizeof msg);
  for (int bit = 0; bit < 32 * 8; ++bit) {
    msg[bit / 8] = static_cast<std::uint8_t>(msg[bit / 8] ^ (1U << (bit % 8)));
    Crc32 c;
    c.add(msg, sizeof msg);
    EXPECT_NE(c.value(), ref.value()) << "bit " << bit;
    msg[bit / 8] = static_cast<std::uint8_t>(msg[bit / 8] ^ (1U << (bit % 8)));
  }
}

}  // namespace
