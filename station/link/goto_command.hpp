// A goto as every host program makes it (stewartctl goto, the Python client, the Python
// simulation): six finite values, a duration in (0, 600] s, rounded to the millisecond.
// What it asks of the platform (the workspace, the legs' speed) the firmware judges.
#pragma once

#include <cmath>
#include <cstdint>

#include "protocol/link_messages.hpp"

namespace stewart::station {

inline constexpr double kGotoMaxDuration_s = 600.0;

// A goto_pose to `pose` (x y z m, roll pitch yaw rad) in `duration_s`; false, with `error`
// saying what is wrong and `out` untouched, for a value that is not finite or a duration
// out of range.
inline bool make_goto(const double (&pose)[6], double duration_s, protocol::Command& out, const char*& error) {
  if (!(duration_s > 0.0) || duration_s > kGotoMaxDuration_s) {
    error = "goto wants 0 < duration <= 600 s";
    return false;
  }
  protocol::Command g = protocol::make_command(protocol::MsgType::goto_pose);
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(pose[i])) {
      error = "goto: a pose that is not finite";
      return false;
    }
    g.pose[i] = static_cast<float>(pose[i]);
  }
  g.duration_ms = static_cast<std::uint32_t>(std::llround(duration_s * 1000.0));
  out = g;
  return true;
}

}  // namespace stewart::station
