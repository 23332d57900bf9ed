// Offboard control: a host's own controller closes the loop over the link, a setpoint per
// slow period, in joint space (offboard_legs: leg targets, rates, duty feed-forward) or task
// space (offboard_pose: a pose, its rate, the legs' force feed-forward, mapped as the
// kinematic baseline maps its reference). Each setpoint answers a telemetry frame (its
// frame_ms) and is judged as every command is: finite, later than the last one taken, not
// late, every leg inside its stroke less the soft-limit margin and within its speed, no
// leg asked to jump further than it can travel in the timeout, duty and force within the
// actuator's. The slow step applies the latest; without a new one for the timeout it ends in
// a soft stop (the firmware's), never in a jump. The fast loop's watchdogs and the link-loss
// stop stay as they are.
#pragma once

#include <cstdint>

#include "control/actuator_map.hpp"
#include "model/types.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/command_check.hpp"

namespace stewart::runtime {

struct OffboardLimits {
  CommandLimits command;     // the stroke less the soft-limit margin, the leg speed
  double force_limit_n;      // |F_i| the actuator can deliver
  std::uint32_t max_age_ms;  // a setpoint for an older frame is late
  std::uint32_t timeout_ms;  // no setpoint for this long: the soft stop
};

class Offboard {
 public:
  // Judges `c` (offboard_legs or offboard_pose) at `now_ms` (the tick count, telemetry's
  // time_ms), with the legs measured at `legs_m`; takes it when the answer is none, and
  // changes nothing otherwise.
  protocol::NackReason take(const protocol::Command& c, std::uint32_t now_ms, const OffboardLimits& l,
                            const control::ActuatorMap& map, const model::Vec6& legs_m) noexcept;

  bool active() const noexcept { return active_; }
  // The platform's controller has it back (another motion command, disarm, a fault).
  void end() noexcept { active_ = false; }
  // The slow step at `now_ms`: false once the last setpoint is older than the timeout (the
  // caller then stops softly and ends offboard control).
  bool fresh(std::uint32_t now_ms, std::uint32_t timeout_ms) const noexcept { return now_ms - taken_ms_ <= timeout_ms; }
  // Applied at `tick` (the fast loop takes it the tick after): telemetry's round trip.
  void applied(std::uint32_t tick) noexcept;

  const control::LegCommand& legs() const noexcept { return legs_; }
  // The commanded pose and rate (offboard_pose), else false.
  bool pose(model::Vec6& q, model::Vec6& qdot) const noexcept;
  const model::Vec6& force_n() const noexcept { return force_n_; }
  std::uint32_t applied_frame_ms() const noexcept { return applied_frame_ms_; }
  std::uint32_t latency_ms() const noexcept { return latency_ms_; }
  std::uint32_t arrival_ms() const noexcept { return arrival_ms_; }
  // Since arming: the round trip's fields start again.
  void reset() noexcept;

 private:
  bool active_ = false;
  bool task_space_ = false;
  bool pending_ = false;        // taken, not yet applied
  std::uint32_t frame_ms_ = 0;  // of the last setpoint taken
  std::uint32_t taken_ms_ = 0;
  std::uint32_t applied_frame_ms_ = 0;
  std::uint32_t latency_ms_ = 0;
  std::uint32_t arrival_ms_ = 0;
  control::LegCommand legs_{model::Vec6::Zero(), model::Vec6::Zero(), model::Vec6::Zero(), 0U, 0U, false};
  model::Vec6 q_ = model::Vec6::Zero();
  model::Vec6 qdot_ = model::Vec6::Zero();
  model::Vec6 force_n_ = model::Vec6::Zero();
};

}  // namespace stewart::runtime
