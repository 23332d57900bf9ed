// Host only: our SHA-256 and HMAC-SHA256 against OpenSSL's on random inputs of every length
// up to three blocks and beyond, with random keys of every length around the block size.
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cstdint>
#include <random>
#include <vector>

#include "protocol/sha256.hpp"

namespace {

using namespace stewart::protocol;

TEST(Sha256VsOpenSsl, RandomMessages) {
  std::mt19937 rng(20261215);
  for (std::size_t n = 0; n < 400; ++n) {
    std::vector<std::uint8_t> m(n);
    for (auto& b : m) b = static_cast<std::uint8_t>(rng());
    std::uint8_t ours[kSha256Size];
    sha256(m.data(), m.size(), ours);
    unsigned char theirs[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    ASSERT_EQ(EVP_Digest(m.data(), m.size(), theirs, &len, EVP_sha256(), nullptr), 1);
    ASSERT_EQ(len, kSha256Size);
    ASSERT_TRUE(std::equal(ours, ours + kSha256Size, theirs)) << "length " << n;
  }
}

TEST(HmacSha256VsOpenSsl, RandomKeysAndMessages) {
  std::mt19937 rng(4231);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> key(rng() % 150);
    std::vector<std::uint8_t> m(rng() % 300);
    for (auto& b : key) b = static_cast<std::uint8_t>(rng());
    for (auto& b : m) b = static_cast<std::uint8_t>(rng());
    std::uint8_t ours[kSha256Size];
    hmac_sha256(key.data(), key.size(), m.data(), m.size(), ours);
    unsigned char theirs[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    ASSERT_NE(HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), m.data(), m.size(), theirs, &len), nullptr);
    ASSERT_EQ(len, kSha256Size);
    ASSERT_TRUE(std::equal(ours, ours + kSha256Size, theirs)) << "key " << key.size() << " msg " << m.size();
  }
}

}  // namespace
