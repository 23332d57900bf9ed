// Whether a commanded pose or motion is one the platform can do: every value finite, every
// leg of the pose inside the stroke less the fast loop's soft-limit margin, every joint
// inside its tilt, and no leg faster than the actuator. A refused command is answered with
// the reason and changes nothing (the caller applies a command only after its check says
// none). The host's workspace queries (stewart_model check, reach, slice; the HMI; Python)
// ask these same functions, so that the two can never disagree.
#pragma once

#include <cstdint>

#include "model/frames.hpp"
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
  // Each joint's neutral direction, the leg's at home: base joints in {B}, platform joints in
  // {P}; and the cosines of their largest tilts.
  model::Vec3 base_axis[params::kLegs];
  model::Vec3 platform_axis[params::kLegs];
  double base_joint_max_rad;
  double platform_joint_max_rad;
};

// Which limit a pose or motion meets first, and by how much.
enum class PoseLimit : std::uint8_t {
  none,
  not_finite,      // a value is NaN or infinite
  workspace,       // below the base, tilted past 90 degrees, or no leg geometry
  leg_short,       // a leg below its soft minimum (m)
  leg_long,        // a leg above its soft maximum (m)
  base_joint,      // a universal joint past its tilt (rad)
  platform_joint,  // a spherical joint past its tilt (rad)
  leg_speed,       // a leg faster than its actuator (m/s)
  duration,        // a goto's duration not positive
};
const char* to_string(PoseLimit l) noexcept;

struct PoseFinding {
  protocol::NackReason reason = protocol::NackReason::none;
  PoseLimit limit = PoseLimit::none;
  int leg = -1;        // 0..5 for a leg's or a joint's limit, else -1
  double value = 0.0;  // the leg's length (m), the joint's angle (rad) or the leg's speed (m/s)
  double bound = 0.0;  // the limit it passes, in the same unit
  double over = 0.0;   // how far past it: |value - bound|
  double at = 1.0;     // along a goto's path, the fraction of the way where it was found
  bool ok() const noexcept { return reason == protocol::NackReason::none; }
};

// `soft_limit_margin_m`: the fast loop's (a runtime parameter; the compiled-in default).
CommandLimits make_command_limits(const params::Profile& p,
                                  double soft_limit_margin_m = params::kFastLoop.soft_limit_margin_m);

// A pose the platform can be held at: of the legs outside their stroke the one furthest
// out, else of the joints past their tilt the one furthest past.
PoseFinding explain_pose(const CommandLimits& l, const model::Vec6& q) noexcept;
protocol::NackReason check_pose(const CommandLimits& l, const model::Vec6& q) noexcept;

// Every joint's angle from its neutral direction at pose q (rad), for display.
void joint_angles(const CommandLimits& l, const model::Vec6& q, double (&base_rad)[params::kLegs],
                  double (&platform_rad)[params::kLegs]) noexcept;

// Moving from `from` to `to` in `duration_s` along a cubic at rest at both ends, whose
// peak speed is 1.5 times the mean: every leg's 1.5 |delta| / duration within the speed,
// the target a pose the platform can hold, and so is every pose on the way (the straight
// line in pose space, sampled at kGotoPathSamples points; the workspace is not convex). The
// start is where the platform is: when it is itself outside (a platform left just past a
// soft limit), only the target and the speed are judged, so that a goto can bring it back.
// With `frames`, `from` and `to` are user poses (model/frames.hpp) and the line is theirs: a
// rotation about an off-centre pivot swings the platform's origin along an arc, and every
// sample is judged where the platform would be.
inline constexpr int kGotoPathSamples = 16;
PoseFinding explain_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to, double duration_s,
                         const model::UserFrames* frames = nullptr) noexcept;
protocol::NackReason check_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to,
                                double duration_s, const model::UserFrames* frames = nullptr) noexcept;

// A streamed point: its pose, and its leg rates J(q) qdot within the speed (the fastest leg
// named when one is not). `fastest_m_s`, when given, gets the fastest leg's speed of a pose
// inside the workspace (0 otherwise), for a host that judges a whole plan.
PoseFinding explain_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                                 double* fastest_m_s = nullptr) noexcept;
protocol::NackReason check_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                                        const model::Vec6& qddot) noexcept;

}  // namespace stewart::runtime
