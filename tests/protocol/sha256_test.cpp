// SHA-256 and HMAC-SHA256 against the published vectors: FIPS 180-4's examples (one block,
// two blocks, the padding edge, a million bytes) and every case of RFC 4231, including its
// 128-bit truncation (the length the link's signatures use). Chunked feeding must give the
// same digest as one call, whatever the split.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "protocol/sha256.hpp"

namespace {

using namespace stewart::protocol;

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

std::string sha(const std::vector<std::uint8_t>& m) {
  std::uint8_t d[kSha256Size];
  sha256(m.data(), m.size(), d);
  return hex(d, sizeof d);
}

std::string hmac(const std::vector<std::uint8_t>& k, const std::vector<std::uint8_t>& m) {
  std::uint8_t d[kSha256Size];
  hmac_sha256(k.data(), k.size(), m.data(), m.size(), d);
  return hex(d, sizeof d);
}

TEST(Sha256, Fips180Examples) {
  EXPECT_EQ(sha(bytes("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha(bytes("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha(bytes("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha(bytes("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrs"
                      "mnopqrstnopqrstu")),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha(std::vector<std::uint8_t>(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, ChunkedFeedingGivesTheSameDigest) {
  std::vector<std::uint8_t> m(300);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = static_cast<std::uint8_t>(i * 7 + 3);
  const std::string whole = sha(m);
  for (std::size_t split : {0U, 1U, 55U, 56U, 63U, 64U, 65U, 128U, 299U, 300U}) {
    Sha256 s;
    s.update(m.data(), split);
    s.update(m.data() + split, m.size() - split);
    std::uint8_t d[kSha256Size];
    s.finish(d);
    EXPECT_EQ(hex(d, sizeof d), whole) << "split at " << split;
  }
  // Byte by byte, and the object is reusable after finish.
  Sha256 s;
  for (std::uint8_t b : m) s.update(&b, 1);
  std::uint8_t d[kSha256Size];
  s.finish(d);
  EXPECT_EQ(hex(d, sizeof d), whole);
  s.update(m.data(), m.size());
  s.finish(d);
  EXPECT_EQ(hex(d, sizeof d), whole);
}

TEST(Sha256, PaddingBoundaries) {
  // 55 bytes fit one block with the length; 56 need a second one. Lengths 0 .. 130 all
  // differ from each other (a padding slip would make two lengths collide or crash).
  std::vector<std::string> seen;
  for (std::size_t n = 0; n <= 130; ++n) {
    const std::string d = sha(std::vector<std::uint8_t>(n, 0x61));
    for (const std::string& o : seen) ASSERT_NE(d, o) << n;
    seen.push_back(d);
  }
}

TEST(HmacSha256, Rfc4231) {
  EXPECT_EQ(hmac(std::vector<std::uint8_t>(20, 0x0b), bytes("Hi There")),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(hmac(bytes("Jefe"), bytes("what do ya want for nothing?")),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(hmac(std::vector<std::uint8_t>(20, 0xaa), std::vector<std::uint8_t>(50, 0xdd)),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  std::vector<std::uint8_t> k4;
  for (int i = 1; i <= 25; ++i) k4.push_back(static_cast<std::uint8_t>(i));
  EXPECT_EQ(hmac(k4, std::vector<std::uint8_t>(50, 0xcd)),
            "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  // Case 5: the first 128 bits.
  EXPECT_EQ(hmac(std::vector<std::uint8_t>(20, 0x0c), bytes("Test With Truncation")).substr(0, 32),
            "a3b6167473100ee06e0c796c2955552b");
  const std::vector<std::uint8_t> long_key(131, 0xaa);
  EXPECT_EQ(hmac(long_key, bytes("Test Using Larger Than Block-Size Key - Hash Key First")),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(hmac(long_key, bytes("This is a test using a larger than block-size key and a larger than "
                                 "block-size data. The key needs to be hashed before being used by the "
                                 "HMAC algorithm.")),
            "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
}

TEST(HmacSha256, KeyStateIsReusedAcrossMessages) {
  HmacSha256 h;
  const std::vector<std::uint8_t> key(32, 0x42);
  h.set_key(key.data(), key.size());
  for (const char* msg : {"first", "second, a little longer", ""}) {
    const std::vector<std::uint8_t> m = bytes(msg);
    h.begin();
    h.update(m.data(), m.size());
    std::uint8_t d[kSha256Size];
    h.finish(d);
    EXPECT_EQ(hex(d, sizeof d), hmac(key, m)) << msg;
  }
}

TEST(EqualConstantTime, FindsAnyDifference) {
  std::uint8_t a[16] = {};
  std::uint8_t b[16] = {};
  EXPECT_TRUE(equal_constant_time(a, b, 16));
  for (int i = 0; i < 16; ++i) {
    b[i] = 1;
    EXPECT_FALSE(equal_constant_time(a, b, 16)) << i;
    b[i] = 0;
  }
  EXPECT_TRUE(equal_constant_time(a, b, 0));
}

}  // namespace
