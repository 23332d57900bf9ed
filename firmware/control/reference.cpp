#include "control/reference.hpp"

#include <cmath>
#include <cstring>

namespace stewart::control {
namespace {

using model::Vec6;
namespace idx = model::idx;

// Paper section V: z_des = 0.4 m throughout; each axis steps for ten seconds in turn.
constexpr double kScenarioHeight = 0.4;
constexpr double kStepSize = 0.075;  // m, x and y
constexpr double kStepAngle = 0.15;  // rad, roll, pitch, yaw
constexpr double kStepDuration = 60.0;
constexpr double kSineAmplitude = 0.1;  // rad
constexpr double kSineDuration = 20.0;
constexpr double kPrintedZRate = 0.4;  // the printed zdot_des of eq. 17

Reference step(double t) {
  Reference r{t, Vec6::Zero(), Vec6::Zero(), Vec6::Zero()};
  r.q(idx::kZ) = kScenarioHeight;
  const auto window = [t](double from, double to) { return t >= from && t < to; };
  if (window(10, 20)) r.q(idx::kX) = kStepSize;
  if (window(20, 30)) r.q(idx::kY) = kStepSize;
  if (window(30, 40)) r.q(idx::kRoll) = kStepAngle;
  if (window(40, 50)) r.q(idx::kPitch) = kStepAngle;
  if (t >= 50 && t <= kStepDuration) r.q(idx::kYaw) = kStepAngle;
  return r;
}

Reference sine(double t, bool printed) {
  Reference r{t, Vec6::Zero(), Vec6::Zero(), Vec6::Zero()};
  const double s = std::sin(t), c = std::cos(t);
  r.q(idx::kZ) = kScenarioHeight;
  r.q(idx::kRoll) = kSineAmplitude * s;
  r.q(idx::kPitch) = kSineAmplitude * c;
  r.qdot(idx::kRoll) = kSineAmplitude * c;
  r.qdot(idx::kPitch) = -kSineAmplitude * s;
  r.qddot(idx::kRoll) = -kSineAmplitude * s;
  r.qddot(idx::kPitch) = -kSineAmplitude * c;
  if (printed) r.qdot(idx::kZ) = kPrintedZRate;
  return r;
}

}  // namespace

Reference to_platform(const model::UserFrames& frames, const Reference& user) noexcept {
  if (frames.identity()) return user;
  const model::PoseMotion m = frames.to_platform(model::PoseMotion{user.q, user.qdot, user.qddot});
  return Reference{user.t_s, m.q, m.qdot, m.qddot};
}

const char* to_string(Scenario s) {
  switch (s) {
    case Scenario::hold: return "hold";
    case Scenario::step: return "step";
    case Scenario::sine: return "sine";
    case Scenario::sine_paper: return "sine-paper";
    case Scenario::stream: return "stream";
  }
  return "unknown";
}

bool parse_scenario(const char* name, Scenario& out) {
  if (name == nullptr) return false;
  const Scenario all[] = {Scenario::hold, Scenario::step, Scenario::sine, Scenario::sine_paper, Scenario::stream};
  for (Scenario s : all) {
    if (std::strcmp(name, to_string(s)) == 0) {
      out = s;
      return true;
    }
  }
  return false;
}

void ReferenceGenerator::start(Scenario s, const Vec6& hold_pose) {
  scenario_ = s;
  hold_pose_ = hold_pose;
  head_ = 0;
  count_ = 0;
  starved_ = false;
}

double ReferenceGenerator::duration_s() const {
  switch (scenario_) {
    case Scenario::step: return kStepDuration;
    case Scenario::sine:
    case Scenario::sine_paper: return kSineDuration;
    default: return INFINITY;
  }
}

bool ReferenceGenerator::push(const Reference& point) {
  if (scenario_ != Scenario::stream || count_ == kStreamCapacity) return false;
  if (!std::isfinite(point.t_s) || !point.q.allFinite() || !point.qdot.allFinite() || !point.qddot.allFinite()) {
    return false;
  }
  if (count_ > 0 && !(point.t_s > at(count_ - 1).t_s)) return false;
  queue_[(head_ + count_) % kStreamCapacity] = point;
  ++count_;
  return true;
}

Reference ReferenceGenerator::sample(double t_s) {
  starved_ = false;
  switch (scenario_) {
    case Scenario::step: return step(t_s);
    case Scenario::sine: return sine(t_s, false);
    case Scenario::sine_paper: return sine(t_s, true);
    case Scenario::stream: return sample_stream(t_s);
    case Scenario::hold: break;
  }
  return Reference{t_s, hold_pose_, Vec6::Zero(), Vec6::Zero()};
}

Reference ReferenceGenerator::sample_stream(double t_s) {
  // Drop points the reference has passed, keeping the one that starts the current span.
  while (count_ >= 2 && at(1).t_s <= t_s) {
    head_ = (head_ + 1) % kStreamCapacity;
    --count_;
  }
  if (count_ == 0) {
    starved_ = true;
    return Reference{t_s, hold_pose_, Vec6::Zero(), Vec6::Zero()};
  }
  const Reference& a = at(0);
  if (t_s < a.t_s) return Reference{t_s, a.q, Vec6::Zero(), Vec6::Zero()};  // not started
  if (t_s == a.t_s) return a;
  if (count_ == 1) {
    starved_ = true;  // past the last point: hold it, at rest
    hold_pose_ = a.q;
    return Reference{t_s, a.q, Vec6::Zero(), Vec6::Zero()};
  }
  // Cubic Hermite on the pose from the two end poses and rates; accelerations linear.
  const Reference& b = at(1);
  const double h = b.t_s - a.t_s;
  const double u = (t_s - a.t_s) / h;
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  Reference r{t_s, Vec6::Zero(), Vec6::Zero(), Vec6::Zero()};
  r.q = h00 * a.q + h10 * h * a.qdot + h01 * b.q + h11 * h * b.qdot;
  r.qdot = (d00 * a.q + d01 * b.q) / h + d10 * a.qdot + d11 * b.qdot;
  r.qddot = (1 - u) * a.qddot + u * b.qddot;
  return r;
}

}  // namespace stewart::control
