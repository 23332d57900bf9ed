// What sees a link's traffic besides its two ends: every byte and every whole payload, in
// both directions, with a time (recordings; the lockstep simulator taps its link too).
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::station {

enum class Direction : std::uint8_t { to_platform = 0, from_platform = 1 };

class LinkTap {
 public:
  virtual ~LinkTap() = default;
  virtual void on_bytes(Direction d, const std::uint8_t* data, std::size_t n, std::int64_t host_ns) = 0;
  // A whole payload (a good frame's contents), before it is decoded.
  virtual void on_payload(Direction d, const std::uint8_t* payload, std::size_t n, std::int64_t host_ns) = 0;
};

}  // namespace stewart::station
