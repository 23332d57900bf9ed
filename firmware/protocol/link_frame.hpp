// Link framing between the firmware and a host: each message is
//   COBS( payload || CRC-16/CCITT-FALSE(payload), high byte first ) || 0x00
// COBS removes every zero from the frame, so the zero delimiter resynchronises the stream
// after any corruption: a broken frame costs that frame only. Payloads are at most
// kLinkMaxPayload bytes; the decoder keeps one frame in a fixed buffer and drops anything
// longer (counted) up to the next delimiter.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

inline constexpr std::size_t kLinkMaxPayload = 512;
// COBS adds one byte per started 254 bytes of data, plus the CRC and the delimiter.
inline constexpr std::size_t kLinkMaxFrame = kLinkMaxPayload + 2 + (kLinkMaxPayload + 2) / 254 + 1 + 1;

// Encodes one frame (delimiter included). Returns its length, or 0 if the payload is longer
// than kLinkMaxPayload or `size` is too small.
std::size_t encode_link_frame(const std::uint8_t* payload, std::size_t n, std::uint8_t* out, std::size_t size) noexcept;

struct LinkCounters {
  std::uint32_t frames = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t malformed = 0;  // COBS that cannot be decoded, or shorter than the CRC
  std::uint32_t oversized = 0;  // more bytes than a frame can have before the delimiter
  std::uint32_t empty = 0;      // delimiters with nothing before them (idle line)
};

class LinkDecoder {
 public:
  // Feeds one byte; true when it completes a frame with a good CRC, whose payload is then
  // available through payload()/payload_size() until the next push.
  bool push(std::uint8_t byte) noexcept;
  template <class Sink>
  void feed(const std::uint8_t* data, std::size_t n, Sink&& sink) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      if (push(data[i])) sink(payload(), payload_size());
    }
  }
  const std::uint8_t* payload() const noexcept { return out_; }
  std::size_t payload_size() const noexcept { return out_len_; }
  const LinkCounters& counters() const noexcept { return counters_; }

 private:
  std::uint8_t buf_[kLinkMaxFrame] = {};
  std::size_t len_ = 0;
  bool overflow_ = false;
  std::uint8_t out_[kLinkMaxPayload + 2] = {};
  std::size_t out_len_ = 0;
  LinkCounters counters_;
};

}  // namespace stewart::protocol
