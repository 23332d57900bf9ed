#include "runtime/offboard.hpp"

#include <cmath>

namespace stewart::runtime {

using protocol::MsgType;
using protocol::NackReason;

namespace {

bool finite(const float (&v)[6]) noexcept {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

model::Vec6 vec6(const float (&v)[6]) noexcept {
  model::Vec6 out;
  for (int i = 0; i < 6; ++i) out(i) = static_cast<double>(v[i]);
  return out;
}

// Each leg's target inside the stroke less the margin, its rate within the speed, and no
// further from where the leg is than it can travel in the timeout (a jump the fast loop
// would meet at full duty and its stall watchdog would take for a stall).
NackReason check_legs(const OffboardLimits& l, const model::Vec6& target_m, const model::Vec6& rate_m_s,
                      const model::Vec6& legs_m) noexcept {
  const double reach_m = l.command.max_leg_speed_m_s * static_cast<double>(l.timeout_ms) * 1e-3;
  for (int i = 0; i < 6; ++i) {
    if (!(target_m(i) >= l.command.leg_min_m && target_m(i) <= l.command.leg_max_m)) {
      return NackReason::leg_out_of_range;
    }
    if (std::fabs(rate_m_s(i)) > l.command.max_leg_speed_m_s || std::fabs(target_m(i) - legs_m(i)) > reach_m) {
      return NackReason::too_fast;
    }
  }
  return NackReason::none;
}

}  // namespace

NackReason Offboard::take(const protocol::Command& c, std::uint32_t now_ms, const OffboardLimits& l,
                          const control::ActuatorMap& map, const model::Vec6& legs_m) noexcept {
  const bool task = c.type == MsgType::offboard_pose;
  if (!task && c.type != MsgType::offboard_legs) return NackReason::bad_argument;
  if (task ? !(finite(c.pose) && finite(c.rate) && finite(c.force_n))
           : !(finite(c.legs_m) && finite(c.leg_rate) && finite(c.duty_ff))) {
    return NackReason::not_finite;
  }
  // From the platform's future, or older than the age allowed: late. The same frame again,
  // or an earlier one than the last taken: out of order.
  if (c.frame_ms > now_ms || now_ms - c.frame_ms > l.max_age_ms) return NackReason::late;
  if (active_ && c.frame_ms <= frame_ms_) return NackReason::not_in_order;
  control::LegCommand legs{model::Vec6::Zero(), model::Vec6::Zero(), model::Vec6::Zero(), 0U, 0U, false};
  model::Vec6 q = model::Vec6::Zero(), qdot = model::Vec6::Zero(), force = model::Vec6::Zero();
  if (task) {
    q = vec6(c.pose);
    qdot = vec6(c.rate);
    force = vec6(c.force_n);
    for (int i = 0; i < 6; ++i) {
      if (std::fabs(force(i)) > l.force_limit_n) return NackReason::too_strong;
    }
    const NackReason r = check_stream_point(l.command, q, qdot, model::Vec6::Zero());
    if (r != NackReason::none) return r;
    legs = control::legs_for_pose(map, q, qdot, force);
    if (!legs.valid) return NackReason::not_finite;
    if (legs.duty_limited != 0U) return NackReason::too_strong;
    const NackReason reach = check_legs(l, legs.target_m, legs.rate_m_s, legs_m);
    if (reach != NackReason::none) return reach;
  } else {
    legs.target_m = vec6(c.legs_m);
    legs.rate_m_s = vec6(c.leg_rate);
    legs.duty_ff = vec6(c.duty_ff);
    for (int i = 0; i < 6; ++i) {
      if (std::fabs(legs.duty_ff(i)) > 1.0) return NackReason::too_strong;
    }
    const NackReason r = check_legs(l, legs.target_m, legs.rate_m_s, legs_m);
    if (r != NackReason::none) return r;
    legs.valid = true;
  }
  active_ = true;
  task_space_ = task;
  pending_ = true;
  frame_ms_ = c.frame_ms;
  taken_ms_ = now_ms;
  legs_ = legs;
  q_ = q;
  qdot_ = qdot;
  force_n_ = force;
  return NackReason::none;
}

void Offboard::applied(std::uint32_t tick) noexcept {
  if (!pending_) return;
  pending_ = false;
  applied_frame_ms_ = frame_ms_;
  arrival_ms_ = taken_ms_ - frame_ms_;
  latency_ms_ = tick + 1U - frame_ms_;
}

bool Offboard::pose(model::Vec6& q, model::Vec6& qdot) const noexcept {
  if (!task_space_) return false;
  q = q_;
  qdot = qdot_;
  return true;
}

void Offboard::reset() noexcept {
  active_ = false;
  task_space_ = false;
  pending_ = false;
  frame_ms_ = taken_ms_ = applied_frame_ms_ = latency_ms_ = arrival_ms_ = 0U;
}

}  // namespace stewart::runtime
