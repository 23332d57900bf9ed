// The tracking task of the Gymnasium environment (stewart/gym.py), one slow period a step:
// an action moves the pose setpoint, which travels to the firmware as a streamed point one
// step ahead of the stream's clock; the reward is the true tracking error of a moving target
// with the effort and the refusals. In C++ so that a step costs one call into the module and
// the environment keeps the simulation's speed (the firmware and the plant are ~90 % of it).
// The target's and the platform's draws stay in Python, once an episode.
#pragma once

#include <cmath>
#include <cstdint>

#include "model/types.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/command_check.hpp"
#include "sil/sil_session.hpp"

namespace stewart::python {

inline constexpr int kTargetTones = 2;

// Per axis a sum of sines about home, zero at t = 0: home + sum amp (sin(w t + p) - sin(p)).
struct TrackTarget {
  model::Vec6 home = model::Vec6::Zero();
  double amp[kTargetTones][6] = {};
  double omega_rad_s[kTargetTones][6] = {};
  double phase_rad[kTargetTones][6] = {};

  void at(double t_s, model::Vec6& pose, model::Vec6& rate) const {
    pose = home;
    rate.setZero();
    for (int k = 0; k < kTargetTones; ++k) {
      for (int i = 0; i < 6; ++i) {
        const double arg = omega_rad_s[k][i] * t_s + phase_rad[k][i];
        pose(i) += amp[k][i] * (std::sin(arg) - std::sin(phase_rad[k][i]));
        rate(i) += amp[k][i] * omega_rad_s[k][i] * std::cos(arg);
      }
    }
  }
};

struct TrackWeights {
  double error_m, error_rad, effort, refused, fault;
};

struct TrackStep {
  double reward;
  bool terminated;               // the firmware left RUN or raised a fault
  protocol::NackReason refused;  // none: the point was taken
  double error_m, error_rad;     // the true pose against the target, this step's end
};

class TrackTask {
 public:
  static constexpr std::uint32_t kTicksPerStep = 10;  // the slow loop's period
  static constexpr double kStepS = 0.01;
  // Observation: estimate 12, target pose and rate at the next step's end 12, setpoint 6,
  // legs 6; then, observing the truth, the true pose and rates 12.
  static constexpr int kObservation = 36;
  static constexpr int kObservationWithTruth = 48;

  TrackTask(sim::SilSession& s, const runtime::CommandLimits& limits, const TrackTarget& target,
            const model::Vec6& action_scale, const TrackWeights& w)
      : s_(s), limits_(limits), target_(target), scale_(action_scale), w_(w) {}

  // In RUN, holding: the stream's first point (its clock's 0) where the firmware holds, at
  // rest, then a step's ticks.
  protocol::NackReason begin() {
    setpoint_ = s_.firmware().estimate().head<6>();
    rate_.setZero();
    steps_ = 0;
    return stream(0, setpoint_, rate_, model::Vec6::Zero());
  }

  // `action`: 6 values, clipped to [-1, 1] (the caller has refused non-finite ones).
  // False when the firmware stopped (the session's error says why).
  bool step(const double* action, TrackStep& out) {
    model::Vec6 delta;
    for (int i = 0; i < 6; ++i) delta(i) = std::fmax(-1.0, std::fmin(1.0, action[i])) * scale_(i);
    model::Vec6 pose = setpoint_ + delta;
    model::Vec6 rate = delta / kStepS;
    // Judged as the firmware judges it; a point it would refuse is not sent (the stream keeps
    // its clock with the setpoint at rest instead).
    out.refused = runtime::check_stream_point(limits_, pose, rate, (rate - rate_) / kStepS);
    if (out.refused != protocol::NackReason::none) {
      pose = setpoint_;
      rate.setZero();
    }
    const std::uint64_t before = s_.ticks();
    // The point is for the end of this step, so that it is in the firmware before any slow
    // step samples its span.
    // The rate's change over the step is the point's acceleration: model-based controllers
    // take it as their feed-forward, and without it follow on their feedback's lag alone
    // (FL-LQR: 0.67 of a 0.3 Hz sine, 0.6 s late).
    const model::Vec6 accel = (rate - rate_) / kStepS;
    const protocol::NackReason said = stream(clock_ms() + kTicksPerStep, pose, rate, accel);
    if (s_.ticks() != before + kTicksPerStep) return false;
    if (said != protocol::NackReason::none) {
      if (out.refused == protocol::NackReason::none) out.refused = said;
      rate_.setZero();
    } else {
      setpoint_ = pose;
      rate_ = rate;
    }
    ++steps_;
    model::Vec6 goal, goal_rate;
    target_.at(clock_ms() * 1e-3, goal, goal_rate);
    const sim::PlantState truth = s_.truth();
    out.error_m = (truth.q.head<3>() - goal.head<3>()).norm();
    out.error_rad = (truth.q.tail<3>() - goal.tail<3>()).norm();
    const model::Vec6& duty = s_.duty();
    out.reward = -(out.error_m / w_.error_m + out.error_rad / w_.error_rad) - w_.effort * duty.squaredNorm() / 6.0;
    if (out.refused != protocol::NackReason::none) out.reward -= w_.refused;
    out.terminated = s_.firmware().mode() != runtime::Mode::run || s_.firmware().faults() != 0U;
    if (out.terminated) out.reward -= w_.fault;
    return true;
  }

  void observe(float* o, bool truth) const {
    const model::Vec12 e = s_.firmware().estimate();
    model::Vec6 goal, goal_rate;
    target_.at((clock_ms() + kTicksPerStep) * 1e-3, goal, goal_rate);  // where the next point lands
    const model::Vec6 legs = s_.firmware().legs_measured_m();
    for (int i = 0; i < 12; ++i) o[i] = static_cast<float>(e(i));
    for (int i = 0; i < 6; ++i) {
      o[12 + i] = static_cast<float>(goal(i));
      o[18 + i] = static_cast<float>(goal_rate(i));
      o[24 + i] = static_cast<float>(setpoint_(i));
      o[30 + i] = static_cast<float>(legs(i));
    }
    if (!truth) return;
    const sim::PlantState t = s_.truth();
    for (int i = 0; i < 6; ++i) {
      o[36 + i] = static_cast<float>(t.q(i));
      o[42 + i] = static_cast<float>(t.qdot(i));
    }
  }

  std::uint32_t steps() const { return steps_; }
  const model::Vec6& setpoint() const { return setpoint_; }

 private:
  // The stream's clock now (ms since its first point): begin's step and steps_ since.
  std::uint32_t clock_ms() const { return (steps_ + 1) * kTicksPerStep; }

  // A point for t_ms, then the step's ticks: the firmware's answer.
  protocol::NackReason stream(std::uint32_t t_ms, const model::Vec6& pose, const model::Vec6& rate,
                              const model::Vec6& accel) {
    protocol::Command p = protocol::make_command(protocol::MsgType::stream_point);
    p.t_ms = t_ms;
    for (int i = 0; i < 6; ++i) {
      p.pose[i] = static_cast<float>(pose(i));
      p.rate[i] = static_cast<float>(rate(i));
      p.accel[i] = static_cast<float>(accel(i));
    }
    const std::uint16_t seq = s_.send(p);
    if (!s_.advance(kTicksPerStep)) return protocol::NackReason::none;
    const protocol::Reply* r = s_.reply_to(seq);
    if (r == nullptr) return protocol::NackReason::bad_argument;
    return r->type == protocol::MsgType::ack ? protocol::NackReason::none : r->reason;
  }

  sim::SilSession& s_;
  runtime::CommandLimits limits_;
  TrackTarget target_;
  model::Vec6 scale_;
  TrackWeights w_;
  model::Vec6 setpoint_ = model::Vec6::Zero();
  model::Vec6 rate_ = model::Vec6::Zero();  // the last point's
  std::uint32_t steps_ = 0;
};

}  // namespace stewart::python
