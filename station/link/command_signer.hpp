// The host's side of signed commands (firmware/protocol/signed_command.hpp): encodes a
// command and signs it with the platform's key, as one sender, for the platform's boot
// session it last heard (every reply carries it), with a stamp that always increases. Every
// host program that commands the platform (the simulator's runner, the twin's tests,
// stewartctl) signs through this one class.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"

namespace stewart::station {

class CommandSigner {
 public:
  CommandSigner(const std::uint8_t (&key)[protocol::kKeySize], std::uint8_t key_id, std::uint8_t sender) noexcept
      : key_id_(key_id), sender_(sender) {
    mac_.set_key(key, protocol::kKeySize);
  }

  // The payload of `c`, signed, stamped with `stamp_now` or, if the clock has not moved on
  // (or went back), one more than the last stamp. Returns its length, 0 if it does not fit.
  std::size_t encode(const protocol::Command& c, std::uint64_t stamp_now, std::uint8_t* out,
                     std::size_t size) noexcept {
    const std::size_t n = protocol::encode_command(c, out, size);
    if (n == 0) return 0;
    const std::uint64_t stamp = stamp_now > last_stamp_ ? stamp_now : last_stamp_ + 1U;
    const std::size_t len = protocol::sign_payload(out, n, size, mac_, key_id_, sender_, session_, stamp);
    if (len != 0) last_stamp_ = stamp;
    return len;
  }

  // The system clock in the stamps' unit: 10 us since 2015-01-01 00:00 UTC (MAVLink's).
  static std::uint64_t wall_stamp() noexcept {
    constexpr std::int64_t kEpoch2015_s = 1420070400;
    const auto us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    const std::int64_t since = us / 10 - kEpoch2015_s * 100000;
    return since > 0 ? static_cast<std::uint64_t>(since) : 0U;
  }

  std::uint64_t last_stamp() const noexcept { return last_stamp_; }
  // The session the next commands are signed for: the platform's, from its last reply.
  void set_session(std::uint32_t session) noexcept { session_ = session; }
  std::uint32_t session() const noexcept { return session_; }

 private:
  protocol::HmacSha256 mac_;
  std::uint8_t key_id_;
  std::uint8_t sender_;
  std::uint64_t last_stamp_ = 0;
  std::uint32_t session_ = 0;
};

}  // namespace stewart::station
