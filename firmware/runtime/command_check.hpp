// Whether a commanded pose or motion is one the platform can do: every value finite, every
// leg of the pose inside the stroke less the fast loop's soft-limit margin, and no leg
// faster than the actuator. A refused command is answered with the reason and changes
// nothing (the caller applies a command only after its check says none).
#pragma once

#include "model/geometry.hpp"
#include "model/types.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::runtime {

struct CommandLimits {
  model::JointGeometry geometry;
  double leg_min_m;  // inner limits: the stroke less the soft-limit margin
  double leg_max_m;
  double max_leg_speed_m_s;  // loaded speed at full duty (supply less the bridge drop)
};

// `soft_limit_margin_m`: the fast loop's (a runtime parameter; the compiled-in default).
CommandLimits make_command_limits(const params::Profile& p,
                                  double soft_limit_margin_m = params::kFastLoop.soft_limit_margin_m);

// A pose the platform can be held at.
protocol::NackReason check_pose(const CommandLimits& l, const model::Vec6& q) noexcept;

// Moving from `from` to `to` in `duration_s` along a cubic at rest at both ends, whose
// peak speed is 1.5 times the mean: every leg's 1.5 |delta| / duration within the speed.
protocol::NackReason check_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to,
                                double duration_s) noexcept;

// A streamed point: its pose, and its leg rates J(q) qdot within the speed.
protocol::NackReason check_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                                        const model::Vec6& qddot) noexcept;

}  // namespace stewart::runtime
