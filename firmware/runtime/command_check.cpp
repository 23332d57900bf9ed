#include "runtime/command_check.hpp"

#include <cmath>

#include "model/kinematics.hpp"
#include "params/fastloop.hpp"

namespace stewart::runtime {

using protocol::NackReason;

CommandLimits make_command_limits(const params::Profile& p, double soft_limit_margin_m) {
  const double margin = soft_limit_margin_m;
  const params::Actuator& a = p.actuator;
  return CommandLimits{model::make_geometry(p.geometry), p.geometry.leg_min_m + margin, p.geometry.leg_max_m - margin,
                       a.max_speed_m_s * (a.supply_v - a.bridge_drop_v) / a.supply_v};
}

namespace {

NackReason legs_of(const CommandLimits& l, const model::Vec6& q, model::Legs& legs) noexcept {
  if (!q.allFinite()) return NackReason::not_finite;
  // Below the base plane, or tilted past 90 degrees, there is no platform pose.
  if (q(model::idx::kZ) <= 0.0 || std::fabs(q(model::idx::kRoll)) >= model::kPi / 2 ||
      std::fabs(q(model::idx::kPitch)) >= model::kPi / 2) {
    return NackReason::outside_workspace;
  }
  model::inverse_kinematics(l.geometry, q, legs);
  if (!legs.length_m.allFinite()) return NackReason::outside_workspace;
  for (int i = 0; i < 6; ++i) {
    if (legs.length_m(i) < l.leg_min_m || legs.length_m(i) > l.leg_max_m) {
      return NackReason::leg_out_of_range;
    }
  }
  return NackReason::none;
}

}  // namespace

NackReason check_pose(const CommandLimits& l, const model::Vec6& q) noexcept {
  model::Legs legs;
  return legs_of(l, q, legs);
}

NackReason check_goto(const CommandLimits& l, const model::Vec6& from, const model::Vec6& to,
                      double duration_s) noexcept {
  if (!std::isfinite(duration_s) || !from.allFinite()) return NackReason::not_finite;
  if (duration_s <= 0.0) return NackReason::bad_argument;
  model::Legs a, b;
  const NackReason rb = legs_of(l, to, b);
  if (rb != NackReason::none) return rb;
  // The start is where the platform is: judged only for the speed.
  model::inverse_kinematics(l.geometry, from, a);
  const double peak = 1.5 * (b.length_m - a.length_m).cwiseAbs().maxCoeff() / duration_s;
  return peak <= l.max_leg_speed_m_s ? NackReason::none : NackReason::too_fast;
}

NackReason check_stream_point(const CommandLimits& l, const model::Vec6& q, const model::Vec6& qdot,
                              const model::Vec6& qddot) noexcept {
  if (!qdot.allFinite() || !qddot.allFinite()) return NackReason::not_finite;
  model::Legs legs;
  const NackReason r = legs_of(l, q, legs);
  if (r != NackReason::none) return r;
  const model::Vec6 leg_rate = model::leg_pose_jacobian(legs, q.tail<3>()) * qdot;
  return leg_rate.cwiseAbs().maxCoeff() <= l.max_leg_speed_m_s ? NackReason::none : NackReason::too_fast;
}

}  // namespace stewart::runtime
