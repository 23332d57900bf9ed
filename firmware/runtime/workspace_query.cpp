#include "runtime/workspace_query.hpp"

#include <cmath>

namespace stewart::runtime {

using protocol::NackReason;

namespace {

PoseFinding judged(const CommandLimits& l, const model::Vec6& q, const model::UserFrames* frames) noexcept {
  return explain_pose(l, frames != nullptr ? frames->to_platform(q) : q);
}

}  // namespace

Reach reach_along(const CommandLimits& l, const model::Vec6& from, const model::Vec6& direction, double max_distance,
                  double step, double tolerance, const model::UserFrames* frames) noexcept {
  Reach r;
  if (!direction.allFinite() || !std::isfinite(max_distance) || !std::isfinite(step) || !std::isfinite(tolerance)) {
    r.stop.reason = NackReason::not_finite;
    r.stop.limit = PoseLimit::not_finite;
    return r;
  }
  const double norm = direction.norm();
  if (norm <= 0.0 || max_distance <= 0.0 || step <= 0.0 || tolerance <= 0.0) {
    r.stop.reason = NackReason::bad_argument;
    return r;
  }
  r.valid = true;
  const model::Vec6 unit = direction / norm;
  r.stop = judged(l, from, frames);
  if (!r.stop.ok()) {
    r.limited = true;
    return r;
  }
  if (max_distance / step > kMaxReachSteps) step = max_distance / kMaxReachSteps;
  double ok = 0.0, bad = -1.0;
  for (int k = 1; k <= kMaxReachSteps; ++k) {
    const double d = std::fmin(k * step, max_distance);
    if (!judged(l, from + d * unit, frames).ok()) {
      bad = d;
      break;
    }
    ok = d;
    if (d >= max_distance) break;
  }
  if (bad < 0.0) {
    r.distance = ok;
    r.stop = PoseFinding{};
    return r;
  }
  for (int k = 0; k < kMaxBisections && bad - ok > tolerance; ++k) {
    const double mid = 0.5 * (ok + bad);
    (judged(l, from + mid * unit, frames).ok() ? ok : bad) = mid;
  }
  r.distance = ok;
  r.limited = true;
  r.stop = judged(l, from + bad * unit, frames);
  return r;
}

}  // namespace stewart::runtime
