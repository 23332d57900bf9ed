#include "runtime/workspace_query.hpp"

#include <cmath>

namespace stewart::runtime {

using protocol::NackReason;

Reach reach_along(const CommandLimits& l, const model::Vec6& from, const model::Vec6& direction, double max_distance,
                  double step, double tolerance) noexcept {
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
  r.stop = explain_pose(l, from);
  if (!r.stop.ok()) {
    r.limited = true;
    return r;
  }
  if (max_distance / step > kMaxReachSteps) step = max_distance / kMaxReachSteps;
  double ok = 0.0, bad = -1.0;
  for (int k = 1; k <= kMaxReachSteps; ++k) {
    const double d = std::fmin(k * step, max_distance);
    if (!explain_pose(l, from + d * unit).ok()) {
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
    (explain_pose(l, from + mid * unit).ok() ? ok : bad) = mid;
  }
  r.distance = ok;
  r.limited = true;
  r.stop = explain_pose(l, from + bad * unit);
  return r;
}

}  // namespace stewart::runtime
