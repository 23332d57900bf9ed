// "How far can I go?": from a pose along a direction in pose space, the furthest distance
// the command check still accepts, and the limit met there. The answer comes from the
// firmware's own check (command_check), so the host's queries and the platform's refusals
// can never disagree.
#pragma once

#include "model/frames.hpp"
#include "runtime/command_check.hpp"

namespace stewart::runtime {

// Bounds of the search: it marches in steps, then bisects the last one.
inline constexpr int kMaxReachSteps = 10000;
inline constexpr int kMaxBisections = 60;

struct Reach {
  bool valid = false;     // the arguments made sense (else stop says why)
  double distance = 0.0;  // along the direction (m for a translation, rad for a rotation)
  bool limited = false;   // a limit was met before max_distance
  PoseFinding stop;       // the limit met just past `distance` (reason none when not limited)
};

// From `from` along `direction` (normalised here: a unit vector of pose space, so a mixed
// direction's distance is in mixed units), at most `max_distance`. Steps of `step` find the
// first refusal (a workspace slice may be entered again further on: the search stops at the
// first edge, where a straight move would); bisection then places it within `tolerance`.
// When the steps would exceed kMaxReachSteps they are lengthened to fit. A start the check
// refuses gives distance 0 and its finding; a zero, non-finite or non-positive argument is not
// valid, with stop.reason bad_argument or not_finite. With `frames`, `from` and the direction
// are in the user's frames (model/frames.hpp), and each pose is judged where the platform
// would be.
Reach reach_along(const CommandLimits& l, const model::Vec6& from, const model::Vec6& direction, double max_distance,
                  double step, double tolerance, const model::UserFrames* frames = nullptr) noexcept;

}  // namespace stewart::runtime
