#include "control/actuator_map.hpp"

#include <cmath>

#include "model/kinematics.hpp"
#include "model/rotation.hpp"

namespace stewart::control {

using model::Vec6;

ActuatorMap make_actuator_map(const params::Profile& p) {
  const params::Control& c = p.control;
  // A tolerance per axis: metres for x, y, z, radians for roll, pitch, yaw.
  const auto per_axis = [](double m, double rad) {
    Vec6 v;
    v << m, m, m, rad, rad, rad;
    return v;
  };
  const params::Actuator& a = p.actuator;
  return ActuatorMap{model::make_geometry(p.geometry),
                     a,
                     p.dt_s,
                     per_axis(c.command_lead_m, c.command_lead_rad),
                     per_axis(c.command_lead_m_s, c.command_lead_rad_s),
                     a.max_speed_m_s * (a.supply_v - a.bridge_drop_v) / a.supply_v,
                     per_axis(c.hold_enter_m, c.hold_enter_rad),
                     per_axis(c.hold_enter_m_s, c.hold_enter_rad_s),
                     per_axis(c.hold_leave_m, c.hold_leave_rad)};
}

bool update_hold(const ActuatorMap& m, CommandState& s, const model::Vec12& xi_hat, const Reference& ref) {
  if (!ref.at_rest() || !xi_hat.allFinite() || !ref.q.allFinite()) {
    s.holding = false;
    return false;
  }
  Vec6 off_hat = xi_hat.head<6>() - ref.q;
  Vec6 off_cmd = s.q - ref.q;
  for (int a = model::idx::kRoll; a <= model::idx::kYaw; ++a) {
    off_hat(a) = model::wrap_angle(off_hat(a));
    off_cmd(a) = model::wrap_angle(off_cmd(a));
  }
  const auto within = [](const Vec6& v, const Vec6& band) { return (v.cwiseAbs().array() <= band.array()).all(); };
  if (s.holding) {
    // A reference that jumps (a step, at rest on both sides) is a new target, not a hold.
    s.holding = s.q == ref.q && within(off_hat, m.hold_leave);
  } else {
    s.holding = within(off_hat, m.hold_enter) && within(off_cmd, m.hold_enter) && within(s.qdot, m.hold_enter_rate);
  }
  if (s.holding) {
    s.q = ref.q;
    s.qdot.setZero();
  }
  return s.holding;
}

LegCommand legs_for_pose(const ActuatorMap& m, const Vec6& q, const Vec6& qdot, const Vec6& force_n) {
  LegCommand out{Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), 0U, 0U, false};
  if (!q.allFinite() || !qdot.allFinite() || !force_n.allFinite()) return out;
  model::Legs legs;
  model::inverse_kinematics(m.geometry, q, legs);
  out.rate_m_s = legs.jacobian * (model::twist_from_pose_rate(q.tail<3>()) * qdot);
  const params::Actuator& a = m.actuator;
  const double volts = a.supply_v - a.bridge_drop_v;
  for (int i = 0; i < 6; ++i) {
    double s = legs.length_m(i);
    if (s < m.geometry.leg_min_m || s > m.geometry.leg_max_m) {
      s = s < m.geometry.leg_min_m ? m.geometry.leg_min_m : m.geometry.leg_max_m;
      out.stroke_limited = static_cast<std::uint8_t>(out.stroke_limited | (1U << i));
    }
    out.target_m(i) = s;
    // A load that pushes the way the leg moves cannot speed it up: the self-locking screw
    // lets the leg go only as fast as the motor turns it, at its free speed. Against the
    // load, the force-speed line.
    const double f = force_n(i);
    const bool carried = f * out.rate_m_s(i) < 0.0 && std::fabs(f) < a.backdrive_force_n;
    double duty =
        ((carried ? 0.0 : a.resistance_ohm * f / a.force_constant_n_a) + a.back_emf_v_s_m * out.rate_m_s(i)) / volts;
    if (duty > 1.0 || duty < -1.0) {
      duty = duty > 1.0 ? 1.0 : -1.0;
      out.duty_limited = static_cast<std::uint8_t>(out.duty_limited | (1U << i));
    }
    out.duty_ff(i) = duty;
  }
  out.valid = true;
  return out;
}

LegCommand kinematic_baseline(const ActuatorMap& m, const Vec6& q_next, const Vec6& qdot_next, Vec6& previous_target) {
  LegCommand c = legs_for_pose(m, q_next, qdot_next, Vec6::Zero());
  if (!c.valid || !previous_target.allFinite()) return c;
  const double step = m.max_leg_speed_m_s * m.dt_s;
  const params::Actuator& a = m.actuator;
  const double volts = a.supply_v - a.bridge_drop_v;
  for (int i = 0; i < 6; ++i) {
    const double lo = previous_target(i) - step;
    const double hi = previous_target(i) + step;
    if (c.target_m(i) < lo || c.target_m(i) > hi) {
      // Limited: the leg moves at full speed towards the target.
      c.target_m(i) = c.target_m(i) < lo ? lo : hi;
      c.rate_m_s(i) = (c.target_m(i) - previous_target(i)) / m.dt_s;
      c.duty_ff(i) = a.back_emf_v_s_m * c.rate_m_s(i) / volts;
      c.stroke_limited = static_cast<std::uint8_t>(c.stroke_limited | (1U << i));
    }
  }
  previous_target = c.target_m;
  return c;
}

void reset_command(CommandState& s, const model::Vec12& xi_hat) {
  s.q = xi_hat.head<6>();
  s.qdot = xi_hat.tail<6>();
  s.holding = false;
}

LegCommand legs_for_command(const ActuatorMap& m, CommandState& s, const model::Vec12& xi_hat, const Vec6& accel_cmd,
                            const Vec6& force_n) {
  if (!xi_hat.allFinite() || !accel_cmd.allFinite() || !s.q.allFinite() || !s.qdot.allFinite()) {
    return LegCommand{Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), 0U, 0U, false};
  }
  const double dt = m.dt_s;
  Vec6 q = s.q + dt * s.qdot + 0.5 * dt * dt * accel_cmd;
  Vec6 qdot = s.qdot + dt * accel_cmd;
  const Vec6 q_hat = xi_hat.head<6>();
  const Vec6 qdot_hat = xi_hat.tail<6>();
  q = q.cwiseMax(q_hat - m.lead_limit).cwiseMin(q_hat + m.lead_limit);
  qdot = qdot.cwiseMax(qdot_hat - m.lead_rate_limit).cwiseMin(qdot_hat + m.lead_rate_limit);
  s.q = q;
  s.qdot = qdot;
  return legs_for_pose(m, q, qdot, force_n);
}

}  // namespace stewart::control
