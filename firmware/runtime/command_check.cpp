#include "runtime/command_check.hpp"

#include <cmath>

#include "model/kinematics.hpp"
#include "params/fastloop.hpp"

namespace stewart::runtime {

using protocol::NackReason;

CommandLimits make_command_limits(const params::Profile& p, double soft_limit_margin_m) {
  const double margin = soft_limit_margin_m;
  const params::Actuator& a = p.actuator;
  CommandLimits l{};
  l.geometry = model::make_geometry(p.geometry);
  l.leg_min_m = p.geometry.leg_min_m + margin;
  l.leg_max_m = p.geometry.leg_max_m - margin;
  l.max_leg_speed_m_s = a.max_speed_m_s * (a.supply_v - a.bridge_drop_v) / a.supply_v;
  // At home R = I, so a leg's direction is the same in {B} and in {P}.
  model::Legs home;
  model::inverse_kinematics(l.geometry, model::home_pose(p.geometry), home);
  for (int i = 0; i < params::kLegs; ++i) {
    l.base_axis[i] = home.unit[i];
    l.platform_axis[i] = home.unit[i];
  }
  l.base_joint_max_rad = p.geometry.base_joint_max_deg * model::kDegToRad;
  l.platform_joint_max_rad = p.geometry.platform_joint_max_deg * model::kDegToRad;
  return l;
}

const char* to_string(PoseLimit l) noexcept {
  switch (l) {
    case PoseLimit::none: return "none";
    case PoseLimit::not_finite: return "not_finite";
    case PoseLimit::workspace: return "workspace";
    case PoseLimit::leg_short: return "leg_short";
    case PoseLimit::leg_long: return "leg_long";
    case PoseLimit::base_joint: return "base_joint";
    case PoseLimit::platform_joint: return "platform_joint";
    case PoseLimit::leg_speed: return "leg_speed";
    case PoseLimit::duration: return "duration";
  }
  return "unknown";
}

namespace {

PoseFinding refused(NackReason r, PoseLimit limit) noexcept {
  PoseFinding f;
  f.reason = r;
  f.limit = limit;
  return f;
}

// The angle between two unit vectors, well conditioned near zero (where acos is not).
double angle_between(const model::Vec3& a, const model::Vec3& b) noexcept {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Of the candidates the one furthest past its bound; `f` keeps the worst so far.
void keep_worst(PoseFinding& f, NackReason r, PoseLimit limit, int leg, double value, double bound) noexcept {
  const double over = std::fabs(value - bound);
  if (f.ok() || over > f.over) {
    f.reason = r;
    f.limit = limit;
    f.leg = leg;
    f.value = value;
    f.bound = bound;
    f.over = over;
  }
}

PoseFinding legs_of(const CommandLimits& l, const model::Vec6& q, model::Legs& legs) noexcept {
  if (!q.allFinite()) return refused(NackReason::not_finite, PoseLimit::not_finite);
  // Below the base plane, or tilted past 90 degrees, there is no platform pose.
  if (q(model::idx::kZ) <= 0.0 || std::fabs(q(model::idx::kRoll)) >= model::kPi / 2 ||
      std::fabs(q(model::idx::kPitch)) >= model::kPi / 2) {
    return refused(NackReason::outside_workspace, PoseLimit::workspace);
  }
  model::inverse_kinematics(l.geometry, q, legs);
  if (!legs.length_m.allFinite()) return refused(NackReason::outside_workspace, PoseLimit::workspace);
  PoseFinding f;
  for (int i = 0; i < params::kLegs; ++i) {
    const double s = legs.length_m(i);
    if (s < l.leg_min_m) keep_worst(f, NackReason::leg_out_of_range, PoseLimit::leg_short, i, s, l.leg_min_m);
    if (s > l.leg_max_m) keep_worst(f, NackReason::leg_out_of_range, PoseLimit::leg_long, i, s, l.leg_max_m);
  }
  if (!f.ok()) return f;
  for (int i = 0; i < params::kLegs; ++i) {
    const double base = angle_between(legs.unit[i], l.base_axis[i]);
    // The platform joint turns with the platform: the leg's direction in {P} is R^T n_i.
    const double platform = angle_between(legs.rotation.transpose() * legs.unit[i], l.platform_axis[i]);
    if (base > l.base_joint_max_rad) {
      keep_worst(f, NackReason::joint_out_of_range, PoseLimit::base_joint, i, base, l.base_joint_max_rad);
    }
    if (platform > l.platform_joint_max_rad) {
      keep_worst(f, NackReason::joint_out_of_range, PoseLimit::platform_joint, i, platform, l.platform_joint_max_rad);
    }
  }
  return f;
}

}  // namespace

PoseFinding explain_pose(const CommandLimits& l, const model::Vec6& q) noexcept {
  model::Legs legs;
  return legs_of(l, q, legs);
}

NackReason check_pose(const CommandLimits& l, const model::Vec6& q) noexcept { return explain_pose(l, q).reason; }

void joint_angles(const CommandLimits& l, const model::Vec6& q, double (&base_rad)[params::kLegs],
                  double (&platform_rad)[params::kLegs]) noexcept {
  model::Legs legs;
  model::inverse_kinematics(l.geometry, q, legs);
  for (int i = 0; i < params::kLegs; ++i) {
    base_rad[i] = angle_between(legs.unit[i], l.base_axis[i]);
    platform_rad[i] = angle_between(legs.rotation.transpose() * legs.unit[i], l.platform_axis[i]);
  }
}

PoseFinding explain_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to, double duration_s,
                         const model::UserFrames* frames) noexcept {
  if (!std::isfinite(duration_s) || !from.allFinite()) return refused(NackReason::not_finite, PoseLimit::not_finite);
  if (duration_s <= 0.0) return refused(NackReason::bad_argument, PoseLimit::duration);
  const auto platform = [frames](const model::Vec6& q) { return frames == nullptr ? q : frames->to_platform(q); };
  model::Legs a, b;
  PoseFinding f = legs_of(l, platform(to), b);
  if (!f.ok()) return f;
  model::Legs start;
  if (legs_of(l, platform(from), start).ok()) {
    for (int k = 1; k < kGotoPathSamples; ++k) {
      const double s = static_cast<double>(k) / kGotoPathSamples;
      model::Legs on_the_way;
      f = legs_of(l, platform(from + s * (to - from)), on_the_way);
      if (!f.ok()) {
        f.at = s;
        return f;
      }
    }
  }
  // The start is where the platform is: judged only for the speed.
  model::inverse_kinematics(l.geometry, platform(from), a);
  f = PoseFinding{};
  for (int i = 0; i < params::kLegs; ++i) {
    const double peak = 1.5 * std::fabs(b.length_m(i) - a.length_m(i)) / duration_s;
    if (peak > l.max_leg_speed_m_s)
      keep_worst(f, NackReason::too_fast, PoseLimit::leg_speed, i, peak, l.max_leg_speed_m_s);
  }
  return f;
}

NackReason check_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to, double duration_s,
                      const model::UserFrames* frames) noexcept {
  return explain_goto(l, from, to, duration_s, frames).reason;
}

PoseFinding explain_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                                 double* fastest_m_s) noexcept {
  if (fastest_m_s != nullptr) *fastest_m_s = 0.0;
  if (!qdot.allFinite()) return refused(NackReason::not_finite, PoseLimit::not_finite);
  model::Legs legs;
  PoseFinding f = legs_of(l, q, legs);
  if (!f.ok()) return f;
  const model::Vec6 leg_rate = model::leg_pose_jacobian(legs, q.tail<3>()) * qdot;
  if (fastest_m_s != nullptr) *fastest_m_s = leg_rate.cwiseAbs().maxCoeff();
  for (int i = 0; i < params::kLegs; ++i) {
    const double speed = std::fabs(leg_rate(i));
    if (speed > l.max_leg_speed_m_s)
      keep_worst(f, NackReason::too_fast, PoseLimit::leg_speed, i, speed, l.max_leg_speed_m_s);
  }
  return f;
}

NackReason check_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                              const model::Vec6& qddot) noexcept {
  if (!qddot.allFinite()) return NackReason::not_finite;
  return explain_stream_point(l, q, qdot).reason;
}

}  // namespace stewart::runtime
