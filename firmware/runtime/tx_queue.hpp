// The link's outgoing bytes: messages framed (protocol/link_frame.hpp) and queued by the slow
// step and the command handler, taken by the board's shell as its transport has room. A
// message that does not fit is dropped whole, never half a frame: the host's decoder then
// loses one message, not its framing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_frame.hpp"

namespace stewart::runtime {

// push and take are inlined into the Firmware's one sender and one taker (Firmware::send,
// take_link_bytes): the code the slow step runs is then what it was before this room, and
// `make pil` counts the same instructions.
class TxQueue {
 public:
  static constexpr std::size_t kCapacity = 2048;

  // Frames one payload and queues it; false (nothing queued) when it cannot be framed or does
  // not fit.
  [[gnu::always_inline]] bool push(const std::uint8_t* payload, std::size_t n) noexcept {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
    if (len == 0 || kCapacity - len_ < len) return false;
    for (std::size_t i = 0; i < len; ++i) buf_[(head_ + len_ + i) % kCapacity] = frame[i];
    len_ += len;
    return true;
  }

  // Up to `size` of the oldest bytes into out; their count.
  [[gnu::always_inline]] std::size_t take(std::uint8_t* out, std::size_t size) noexcept {
    if (out == nullptr) return 0;
    const std::size_t n = size < len_ ? size : len_;
    for (std::size_t i = 0; i < n; ++i) out[i] = buf_[(head_ + i) % kCapacity];
    head_ = (head_ + n) % kCapacity;
    len_ -= n;
    return n;
  }

  std::size_t queued() const noexcept { return len_; }

 private:
  std::uint8_t buf_[kCapacity] = {};
  std::size_t head_ = 0;  // next byte to take
  std::size_t len_ = 0;
};

}  // namespace stewart::runtime
