// Whether a goto has arrived: standing still within a tolerance of its target. Still is
// every leg held (zero duty: the self-locking screws hold it), or the estimated pose staying
// for kStillFor_ms within what the campaign's hold limits let it move in that time (its mean
// rate, not the estimated rates, which carry the gyro's noise). stewartctl goto and the
// Python package's goto wait on it.
#pragma once

#include <cstdint>

#include "protocol/link_messages.hpp"

namespace stewart::station {

class Arrival {
 public:
  static constexpr double kArrivedM = 0.002, kArrivedRad = 0.0035;
  static constexpr double kStillM_s = 0.001, kStillRad_s = 0.005;
  static constexpr std::uint32_t kStillFor_ms = 500;
  // A goto is waited for up to its time plus this: on the twin a 50 mm goto in 4 s
  // overshoots ~7 mm and is back and still ~5 s after its end (docs/campaigns.md).
  static constexpr double kSettle_s = 10.0;

  explicit Arrival(const float (&target)[6]);
  // The latest telemetry; true once it stands still within the tolerance. Still but far off
  // is a platform on its way (a goto starts from rest) or stuck: only standing within the
  // tolerance counts.
  bool update(const protocol::Telemetry& t);
  bool still() const { return still_now_; }
  // The largest error along the position axes (m) and the rotation axes (rad) of `t`.
  void error_of(const protocol::Telemetry& t, double& m, double& rad) const;

 private:
  float target_[6];
  float still_from_[6] = {};  // the pose at the start of the still window
  std::uint32_t still_since_ms_ = 0;
  bool window_open_ = false;
  bool still_now_ = false;
};

}  // namespace stewart::station
