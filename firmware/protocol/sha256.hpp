// SHA-256 (FIPS 180-4) and HMAC-SHA256 (RFC 2104), for the signed commands of the link
// (signed_command.hpp). Our own, because the bare-metal image has no library to take them
// from: fixed buffers, no heap, no table larger than the 256-byte round constants, and a
// streaming interface so a message is hashed where it lies.
//
// Checked against the FIPS 180-4 example vectors, the RFC 4231 test cases and, on the host,
// OpenSSL on random inputs (tests/protocol/sha256_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

inline constexpr std::size_t kSha256Size = 32;
inline constexpr std::size_t kSha256Block = 64;

class Sha256 {
 public:
  Sha256() noexcept { reset(); }
  void reset() noexcept;
  void update(const std::uint8_t* data, std::size_t n) noexcept;
  // Writes the digest and leaves the object reset.
  void finish(std::uint8_t (&digest)[kSha256Size]) noexcept;

 private:
  friend class HmacSha256;
  void compress(const std::uint8_t* block) noexcept;

  std::uint32_t h_[8];
  std::uint8_t block_[kSha256Block];
  std::size_t block_len_;
  std::uint64_t total_bytes_;
};

void sha256(const std::uint8_t* data, std::size_t n, std::uint8_t (&digest)[kSha256Size]) noexcept;

// HMAC-SHA256 with the key's inner and outer pad states computed once (set_key), so that
// authenticating a short command costs two compressions plus one per 64 bytes of message.
class HmacSha256 {
 public:
  HmacSha256() noexcept = default;
  // A key longer than a block is hashed first (RFC 2104); any length works.
  void set_key(const std::uint8_t* key, std::size_t n) noexcept;
  void begin() noexcept;
  void update(const std::uint8_t* data, std::size_t n) noexcept;
  void finish(std::uint8_t (&mac)[kSha256Size]) noexcept;

 private:
  Sha256 inner_key_{};  // state after the key ^ ipad block
  Sha256 outer_key_{};  // state after the key ^ opad block
  Sha256 running_{};
};

void hmac_sha256(const std::uint8_t* key, std::size_t key_n, const std::uint8_t* data, std::size_t n,
                 std::uint8_t (&mac)[kSha256Size]) noexcept;

// Compares n bytes in time that does not depend on where they differ.
bool equal_constant_time(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept;

}  // namespace stewart::protocol
