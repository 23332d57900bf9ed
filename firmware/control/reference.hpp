// The reference the controller tracks: pose, Euler rates and accelerations at time t.
// Built-in scenarios are closed-form (paper section V); a host streams anything else as
// points into a fixed-size queue (a trajectory is never held whole in firmware).
#pragma once

#include <cstdint>

#include "model/frames.hpp"
#include "model/types.hpp"

namespace stewart::control {

struct Reference {
  double t_s;
  model::Vec6 q;
  model::Vec6 qdot;
  model::Vec6 qddot;
  // Exactly still: no rate and no acceleration (a hold, or a step's plateau).
  bool at_rest() const { return qdot.isZero(0.0) && qddot.isZero(0.0); }
};

// A reference given in the user's frames (model/frames.hpp) as the platform's; a copy with
// every frame at its default.
Reference to_platform(const model::UserFrames& frames, const Reference& user) noexcept;

enum class Scenario {
  hold,        // stay at the hold pose
  step,        // paper eq. 16, 60 s
  sine,        // paper eq. 17 with the consistent derivative (zdot_des = 0), 20 s
  sine_paper,  // paper eq. 17 as printed (zdot_des = 0.4 with z_des constant), 20 s
  stream,      // points pushed by the host
};

const char* to_string(Scenario s);
// Parses "hold", "step", "sine", "sine-paper", "stream"; false if unknown.
bool parse_scenario(const char* name, Scenario& out);

class ReferenceGenerator {
 public:
  static constexpr int kStreamCapacity = 64;

  // Starts a scenario; `hold_pose` is where `hold` stays and where `stream` waits for its
  // first point.
  void start(Scenario s, const model::Vec6& hold_pose);

  // The reference at t (seconds since start). Never fails: outside a stream's points it
  // holds the nearest pose at rest and reports starvation.
  Reference sample(double t_s);

  // Appends a streamed point. Rejected (false, nothing changes) unless the scenario is
  // `stream`, the point is finite, later than the last one, and there is room.
  bool push(const Reference& point);

  Scenario scenario() const { return scenario_; }
  double duration_s() const;  // the scenario's length; infinite for hold and stream
  bool starved() const { return starved_; }
  int queued() const { return count_; }

 private:
  const Reference& at(int k) const { return queue_[(head_ + k) % kStreamCapacity]; }
  Reference sample_stream(double t_s);

  Scenario scenario_ = Scenario::hold;
  model::Vec6 hold_pose_ = model::Vec6::Zero();
  Reference queue_[kStreamCapacity] = {};
  int head_ = 0;
  int count_ = 0;
  bool starved_ = false;
};

}  // namespace stewart::control
