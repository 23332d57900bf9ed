#include "protocol/link_frame.hpp"

#include "protocol/crc16.hpp"

namespace stewart::protocol {
namespace {

constexpr std::uint8_t kDelimiter = 0x00;
constexpr std::size_t kCrcBytes = 2;
constexpr std::uint8_t kMaxRun = 0xFF;  // a code byte of 0xFF: 254 data bytes, no zero after

// COBS-encodes src into dst; returns the encoded length (no delimiter). dst must hold
// n + n / 254 + 1 bytes.
std::size_t cobs_encode(const std::uint8_t* src, std::size_t n, std::uint8_t* dst) noexcept {
  std::size_t code_at = 0, w = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (src[i] == 0) {
      dst[code_at] = code;
      code_at = w++;
      code = 1;
      continue;
    }
    dst[w++] = src[i];
    if (++code == kMaxRun) {
      dst[code_at] = code;
      code_at = w++;
      code = 1;
    }
  }
  dst[code_at] = code;
  return w;
}

// Decodes n COBS bytes into dst (capacity cap); returns the decoded length, or -1 if the
// input is not valid COBS (a zero inside, a code running past the end) or does not fit.
long cobs_decode(const std::uint8_t* src, std::size_t n, std::uint8_t* dst, std::size_t cap) noexcept {
  std::size_t r = 0, w = 0;
  while (r < n) {
    const std::uint8_t code = src[r++];
    if (code == 0) return -1;
    const std::size_t run = static_cast<std::size_t>(code) - 1;
    if (r + run > n) return -1;
    for (std::size_t k = 0; k < run; ++k) {
      if (src[r] == 0 || w >= cap) return -1;
      dst[w++] = src[r++];
    }
    if (code != kMaxRun && r < n) {
      if (w >= cap) return -1;
      dst[w++] = 0;
    }
  }
  return static_cast<long>(w);
}

}  // namespace

std::size_t encode_link_frame(const std::uint8_t* payload, std::size_t n, std::uint8_t* out,
                              std::size_t size) noexcept {
  if (n > kLinkMaxPayload || (payload == nullptr && n > 0) || out == nullptr) return 0;
  std::uint8_t raw[kLinkMaxPayload + kCrcBytes];
  for (std::size_t i = 0; i < n; ++i) raw[i] = payload[i];
  const std::uint16_t crc = crc16_ccitt_false(raw, n);
  raw[n] = static_cast<std::uint8_t>(crc >> 8);
  raw[n + 1] = static_cast<std::uint8_t>(crc & 0xFFU);
  const std::size_t need = n + kCrcBytes + (n + kCrcBytes) / 254 + 1 + 1;
  if (size < need) return 0;
  const std::size_t len = cobs_encode(raw, n + kCrcBytes, out);
  out[len] = kDelimiter;
  return len + 1;
}

bool LinkDecoder::push(std::uint8_t byte) noexcept {
  if (byte != kDelimiter) {
    if (len_ < kLinkMaxFrame) {
      buf_[len_++] = byte;
    } else {
      overflow_ = true;  // keep discarding until the delimiter
    }
    return false;
  }
  const std::size_t len = len_;
  const bool overflow = overflow_;
  len_ = 0;
  overflow_ = false;
  if (overflow) {
    ++counters_.oversized;
    return false;
  }
  if (len == 0) {
    ++counters_.empty;
    return false;
  }
  const long n = cobs_decode(buf_, len, out_, sizeof out_);
  if (n < static_cast<long>(kCrcBytes)) {
    ++counters_.malformed;
    return false;
  }
  const std::size_t body = static_cast<std::size_t>(n) - kCrcBytes;
  if (body > kLinkMaxPayload) {
    ++counters_.oversized;
    return false;
  }
  const std::uint16_t want = static_cast<std::uint16_t>((out_[body] << 8) | out_[body + 1]);
  if (crc16_ccitt_false(out_, body) != want) {
    ++counters_.crc_errors;
    return false;
  }
  out_len_ = body;
  ++counters_.frames;
  return true;
}

}  // namespace stewart::protocol
