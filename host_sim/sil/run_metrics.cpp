#include "sil/run_metrics.hpp"

#include <cmath>

#include "control/fl_lqr.hpp"

namespace stewart::sim {

using model::Vec12;
using model::Vec6;

namespace {
constexpr double kTick_s = 1e-3;
}  // namespace

ErrorMetrics::Sample ErrorMetrics::add(double ts, const Vec12& xi, const Vec12& xi_hat, const control::Reference& ref) {
  Sample s;
  s.e_t = control::state_error(xi, ref).norm();
  const Vec12 est_err = xi_hat - xi;
  s.e_l = est_err.norm();
  if (!xi.allFinite() || !xi_hat.allFinite()) non_finite_ = true;
  if (ts >= duration_s_ - kMetricWindow_s) {
    final_t_ += s.e_t;
    final_l_ += s.e_l;
    final_pose_ += est_err.head<6>().norm();
    final_linear_rate_ += est_err.segment<3>(6).norm();
    final_angular_rate_ += est_err.tail<3>().norm();
    ++n_final_;
  }
  if (ts >= kMetricWindow_s) {
    rms_t_ += s.e_t * s.e_t;
    rms_l_ += s.e_l * s.e_l;
    ++n_rms_;
    const Vec12 err = control::state_error(xi, ref);
    for (int a = 0; a < 6; ++a) max_error_[a] = std::fmax(max_error_[a], std::fabs(err(a)));
  }
  return s;
}

void ErrorMetrics::finish(SilResult& r) const {
  r.e_t_final = n_final_ > 0 ? final_t_ / n_final_ : 0.0;
  r.e_l_final = n_final_ > 0 ? final_l_ / n_final_ : 0.0;
  if (n_final_ > 0) {
    r.e_l_final_parts.pose = final_pose_ / n_final_;
    r.e_l_final_parts.linear_rate = final_linear_rate_ / n_final_;
    r.e_l_final_parts.angular_rate = final_angular_rate_ / n_final_;
  }
  r.e_t_rms = n_rms_ > 0 ? std::sqrt(rms_t_ / n_rms_) : 0.0;
  r.e_l_rms = n_rms_ > 0 ? std::sqrt(rms_l_ / n_rms_) : 0.0;
  for (int a = 0; a < 6; ++a) r.max_error[a] = max_error_[a];
  if (non_finite_) r.non_finite = true;
}

void HoldMeter::add(const control::Reference& ref, const PlantState& truth, const Vec6& duty, double ts) {
  const bool at_rest = ref.at_rest();
  if (!at_rest || !have_ref_ || ref.q != last_q_) rest_since_s_ = ts;
  have_ref_ = true;
  last_q_ = ref.q;
  if (!at_rest || ts - rest_since_s_ < kHoldSettle_s) {
    if (in_hold_) all_.end_stretch();
    in_hold_ = false;
    return;
  }
  if (!in_hold_) last_ = Sums{};  // a new stretch: the last one is this one
  in_hold_ = true;
  all_.add(truth, duty);
  last_.add(truth, duty);
}

void HoldMeter::finish(SilResult& r) const {
  all_.finish(r.holds);
  last_.finish(r.hold);
}

void HoldMeter::Sums::end_stretch() {
  for (int& sg : last_sign) sg = 0;
}

void HoldMeter::Sums::add(const PlantState& truth, const Vec6& duty) {
  ++ticks;
  for (int i = 0; i < 6; ++i) {
    const int sign = duty(i) > 0.0 ? 1 : (duty(i) < 0.0 ? -1 : 0);
    if (sign == 0) continue;  // a coasting tick is no reversal: the next push is compared
    if (last_sign[i] != 0 && sign != last_sign[i]) ++reversals[i];
    last_sign[i] = sign;
  }
  for (int a = 0; a < 6; ++a) rate_sq[a] += truth.qdot(a) * truth.qdot(a);
}

void HoldMeter::Sums::finish(SilResult::HoldFigures& h) const {
  if (ticks == 0) return;
  h.duration_s = static_cast<double>(ticks) * kTick_s;
  for (int i = 0; i < 6; ++i) h.sign_changes_per_s[i] = static_cast<double>(reversals[i]) / h.duration_s;
  for (int a = 0; a < 6; ++a) {
    const double rms = std::sqrt(rate_sq[a] / static_cast<double>(ticks));
    double& worst = a < 3 ? h.rate_rms_m_s : h.rate_rms_rad_s;
    worst = std::fmax(worst, rms);
  }
}

FaultTiming::FaultTiming(const std::vector<FaultEvent>& faults, const model::JointGeometry& joints)
    : faults_(faults), joints_(joints), detected_after_s_(faults.size(), -1.0), due_after_s_(faults.size(), -1.0),
      jammed_leg_m_(faults.size(), 0.0) {}

void FaultTiming::add(double ts, const PlantState& truth, const Target& fw, const control::Reference& ref) {
  // When each fault became detectable: any at once but a stall, which is due once the
  // firmware asks its leg to move stall_due_error_m (the fast loop's reference that far
  // from the leg), or, on a target that does not show its fast loop, once the scenario's
  // reference takes the leg that far from where it jammed.
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultEvent& e = faults_[i];
    if (due_after_s_[i] >= 0.0 || ts < e.start_s) continue;
    if (e.kind != FaultKind::stall) {
      due_after_s_[i] = 0.0;
      continue;
    }
    if (jammed_leg_m_[i] == 0.0) jammed_leg_m_[i] = truth.legs_m(e.channel);
    Vec6 leg_ref, leg_pos;
    double asked_m = 0.0;
    if (fw.leg_reference_m(leg_ref, leg_pos)) {
      asked_m = leg_ref(e.channel) - leg_pos(e.channel);
    } else {
      model::Legs asked;
      model::inverse_kinematics(joints_, ref.q, asked);
      asked_m = asked.length_m(e.channel) - jammed_leg_m_[i];
    }
    if (std::fabs(asked_m) >= stall_due_error_m()) due_after_s_[i] = ts - e.start_s;
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const int bit = expected_fault_bit(faults_[i]);
    if (bit >= 0 && detected_after_s_[i] < 0.0 && ts >= faults_[i].start_s && (fw.faults() & (1U << bit)) != 0U) {
      detected_after_s_[i] = ts - faults_[i].start_s;
    }
  }
}

void FaultTiming::finish(SilResult& r) const {
  r.injected = faults_;
  r.detected_after_s = detected_after_s_;
  r.due_after_s = due_after_s_;
}

}  // namespace stewart::sim
