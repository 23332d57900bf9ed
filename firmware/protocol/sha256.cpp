#include "protocol/sha256.hpp"

namespace stewart::protocol {
namespace {

constexpr std::uint32_t kRound[64] = {
    0x428a2f98U, 0x71374491U, 0xb5c0fbcfU, 0xe9b5dba5U, 0x3956c25bU, 0x59f111f1U, 0x923f82a4U, 0xab1c5ed5U,
    0xd807aa98U, 0x12835b01U, 0x243185beU, 0x550c7dc3U, 0x72be5d74U, 0x80deb1feU, 0x9bdc06a7U, 0xc19bf174U,
    0xe49b69c1U, 0xefbe4786U, 0x0fc19dc6U, 0x240ca1ccU, 0x2de92c6fU, 0x4a7484aaU, 0x5cb0a9dcU, 0x76f988daU,
    0x983e5152U, 0xa831c66dU, 0xb00327c8U, 0xbf597fc7U, 0xc6e00bf3U, 0xd5a79147U, 0x06ca6351U, 0x14292967U,
    0x27b70a85U, 0x2e1b2138U, 0x4d2c6dfcU, 0x53380d13U, 0x650a7354U, 0x766a0abbU, 0x81c2c92eU, 0x92722c85U,
    0xa2bfe8a1U, 0xa81a664bU, 0xc24b8b70U, 0xc76c51a3U, 0xd192e819U, 0xd6990624U, 0xf40e3585U, 0x106aa070U,
    0x19a4c116U, 0x1e376c08U, 0x2748774cU, 0x34b0bcb5U, 0x391c0cb3U, 0x4ed8aa4aU, 0x5b9cca4fU, 0x682e6ff3U,
    0x748f82eeU, 0x78a5636fU, 0x84c87814U, 0x8cc70208U, 0x90befffaU, 0xa4506cebU, 0xbef9a3f7U, 0xc67178f2U};

constexpr std::uint32_t kInitial[8] = {0x6a09e667U, 0xbb67ae85U, 0x3c6ef372U, 0xa54ff53aU,
                                       0x510e527fU, 0x9b05688cU, 0x1f83d9abU, 0x5be0cd19U};

constexpr std::uint32_t rotr(std::uint32_t x, unsigned n) noexcept { return (x >> n) | (x << (32U - n)); }

}  // namespace

void Sha256::reset() noexcept {
  for (int i = 0; i < 8; ++i) h_[i] = kInitial[i];
  block_len_ = 0;
  total_bytes_ = 0;
}

void Sha256::compress(const std::uint8_t* b) noexcept {
  std::uint32_t w[64];
  for (int t = 0; t < 16; ++t) {
    w[t] = (static_cast<std::uint32_t>(b[4 * t]) << 24) | (static_cast<std::uint32_t>(b[4 * t + 1]) << 16) |
           (static_cast<std::uint32_t>(b[4 * t + 2]) << 8) | static_cast<std::uint32_t>(b[4 * t + 3]);
  }
  for (int t = 16; t < 64; ++t) {
    const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  std::uint32_t a = h_[0], bb = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6], h = h_[7];
  for (int t = 0; t < 64; ++t) {
    const std::uint32_t t1 = h + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + kRound[t] + w[t];
    const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & bb) ^ (a & c) ^ (bb & c));
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = bb;
    bb = a;
    a = t1 + t2;
  }
  h_[0] += a;
  h_[1] += bb;
  h_[2] += c;
  h_[3] += d;
  h_[4] += e;
  h_[5] += f;
  h_[6] += g;
  h_[7] += h;
}

void Sha256::update(const std::uint8_t* data, std::size_t n) noexcept {
  if (data == nullptr) return;
  total_bytes_ += n;
  std::size_t i = 0;
  if (block_len_ > 0) {
    while (i < n && block_len_ < kSha256Block) block_[block_len_++] = data[i++];
    if (block_len_ < kSha256Block) return;
    compress(block_);
    block_len_ = 0;
  }
  for (; n - i >= kSha256Block; i += kSha256Block) compress(data + i);
  while (i < n) block_[block_len_++] = data[i++];
}

void Sha256::finish(std::uint8_t (&digest)[kSha256Size]) noexcept {
  const std::uint64_t bits = total_bytes_ * 8U;
  block_[block_len_++] = 0x80U;
  if (block_len_ > kSha256Block - 8) {
    while (block_len_ < kSha256Block) block_[block_len_++] = 0;
    compress(block_);
    block_len_ = 0;
  }
  while (block_len_ < kSha256Block - 8) block_[block_len_++] = 0;
  for (int i = 7; i >= 0; --i) block_[block_len_++] = static_cast<std::uint8_t>(bits >> (8 * i));
  compress(block_);
  for (int i = 0; i < 8; ++i) {
    digest[4 * i] = static_cast<std::uint8_t>(h_[i] >> 24);
    digest[4 * i + 1] = static_cast<std::uint8_t>(h_[i] >> 16);
    digest[4 * i + 2] = static_cast<std::uint8_t>(h_[i] >> 8);
    digest[4 * i + 3] = static_cast<std::uint8_t>(h_[i]);
  }
  reset();
}

void sha256(const std::uint8_t* data, std::size_t n, std::uint8_t (&digest)[kSha256Size]) noexcept {
  Sha256 s;
  s.update(data, n);
  s.finish(digest);
}

void HmacSha256::set_key(const std::uint8_t* key, std::size_t n) noexcept {
  std::uint8_t k[kSha256Block] = {};
  if (n > kSha256Block) {
    std::uint8_t d[kSha256Size];
    sha256(key, n, d);
    for (std::size_t i = 0; i < kSha256Size; ++i) k[i] = d[i];
  } else {
    for (std::size_t i = 0; i < n; ++i) k[i] = key[i];
  }
  std::uint8_t pad[kSha256Block];
  for (std::size_t i = 0; i < kSha256Block; ++i) pad[i] = static_cast<std::uint8_t>(k[i] ^ 0x36U);
  inner_key_.reset();
  inner_key_.update(pad, kSha256Block);
  for (std::size_t i = 0; i < kSha256Block; ++i) pad[i] = static_cast<std::uint8_t>(k[i] ^ 0x5cU);
  outer_key_.reset();
  outer_key_.update(pad, kSha256Block);
  // The key leaves no copy on the stack.
  for (std::size_t i = 0; i < kSha256Block; ++i) {
    static_cast<volatile std::uint8_t*>(k)[i] = 0;
    static_cast<volatile std::uint8_t*>(pad)[i] = 0;
  }
  begin();
}

void HmacSha256::begin() noexcept { running_ = inner_key_; }

void HmacSha256::update(const std::uint8_t* data, std::size_t n) noexcept { running_.update(data, n); }

void HmacSha256::finish(std::uint8_t (&mac)[kSha256Size]) noexcept {
  std::uint8_t inner[kSha256Size];
  running_.finish(inner);
  running_ = outer_key_;
  running_.update(inner, kSha256Size);
  running_.finish(mac);
  begin();
}

void hmac_sha256(const std::uint8_t* key, std::size_t key_n, const std::uint8_t* data, std::size_t n,
                 std::uint8_t (&mac)[kSha256Size]) noexcept {
  HmacSha256 h;
  h.set_key(key, key_n);
  h.update(data, n);
  h.finish(mac);
}

bool equal_constant_time(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept {
  std::uint8_t diff = 0;
  for (std::size_t i = 0; i < n; ++i) diff = static_cast<std::uint8_t>(diff | (a[i] ^ b[i]));
  return diff == 0;
}

}  // namespace stewart::protocol
