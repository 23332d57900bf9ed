#include "link/arrival.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "link/telemetry_view.hpp"

namespace stewart::station {

Arrival::Arrival(const float (&target)[6]) { std::copy(std::begin(target), std::end(target), target_); }

void Arrival::error_of(const protocol::Telemetry& t, double& m, double& rad) const {
  m = 0.0;
  rad = 0.0;
  // The target is a user pose (model/frames.hpp): compared in the user's frames (the
  // estimate itself with the default frames).
  const model::Vec6 user = pose_user(t);
  for (int i = 0; i < 6; ++i) {
    double& worst = i < 3 ? m : rad;
    worst = std::fmax(worst, std::fabs(user(i) - target_[i]));
  }
}

bool Arrival::update(const protocol::Telemetry& t) {
  bool held = true;
  for (std::int16_t d : t.duty_q15) held = held && d == 0;
  bool within = window_open_;
  for (int i = 0; i < 6 && within; ++i) {
    const double band = (i < 3 ? kStillM_s : kStillRad_s) * kStillFor_ms * 1e-3;
    within = std::fabs(static_cast<double>(t.estimate[i]) - still_from_[i]) <= band;
  }
  if (!within) {
    std::copy(std::begin(t.estimate), std::begin(t.estimate) + 6, still_from_);
    still_since_ms_ = t.time_ms;
    window_open_ = true;
  }
  still_now_ = held || (within && t.time_ms - still_since_ms_ >= kStillFor_ms);
  double m = 0.0, rad = 0.0;
  error_of(t, m, rad);
  return still_now_ && m <= kArrivedM && rad <= kArrivedRad;
}

}  // namespace stewart::station
