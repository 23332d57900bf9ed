// The link-loss failsafe (docs/architecture.md 11): the firmware trusts no peer to stay. While
// running, a valid signed heartbeat must arrive at least every link_loss_timeout_ms
// (params/param_table.hpp); when none has, the firmware stops softly instead of dropping
// the drives:
//
//   RUN, watching --timeout--> stopping: the reference decelerates from its pose and rate
//                              to rest over kStopRampMs, then holds for kStopSettleMs
//   stopping --done--> the supervisor disarms and raises link_loss (runtime/faults.hpp),
//                      recording when the link was lost
//
// A heartbeat that comes back during the stop does not resume it: the operator sees the
// fault and arms again. Arming counts as traffic (the watch starts then). Pure logic on
// the firmware's millisecond clock; the Firmware applies the actions.
#pragma once

#include <cstdint>

namespace stewart::runtime {

class LinkWatchdog {
 public:
  static constexpr std::uint32_t kStopRampMs = 500;
  static constexpr std::uint32_t kStopSettleMs = 500;

  enum class Action : std::uint8_t { none, begin_stop, finish_stop };

  void arm(std::uint32_t now_ms) noexcept {
    watching_ = true;
    stopping_ = false;
    last_ms_ = now_ms;
  }
  void disarm() noexcept {
    watching_ = false;
    stopping_ = false;
  }
  void heartbeat(std::uint32_t now_ms) noexcept {
    seen_ = true;
    last_ms_ = now_ms;
  }

  // Once per slow step while running.
  Action step(std::uint32_t now_ms, std::uint32_t timeout_ms) noexcept {
    if (!watching_) return Action::none;
    if (stopping_) {
      if (now_ms - lost_ms_ < kStopRampMs + kStopSettleMs) return Action::none;
      watching_ = false;
      stopping_ = false;
      return Action::finish_stop;
    }
    if (now_ms - last_ms_ <= timeout_ms) return Action::none;
    stopping_ = true;
    lost_ms_ = now_ms;
    return Action::begin_stop;
  }

  bool stopping() const noexcept { return stopping_; }
  // When the last stop began (0 before the first).
  std::uint32_t lost_at_ms() const noexcept { return lost_ms_; }
  // Milliseconds since the last heartbeat (or arm); 0xFFFFFFFF if none was ever seen.
  std::uint32_t age_ms(std::uint32_t now_ms) const noexcept {
    return seen_ || watching_ ? now_ms - last_ms_ : 0xFFFFFFFFU;
  }

 private:
  bool watching_ = false;
  bool stopping_ = false;
  bool seen_ = false;
  std::uint32_t last_ms_ = 0;
  std::uint32_t lost_ms_ = 0;
};

}  // namespace stewart::runtime
