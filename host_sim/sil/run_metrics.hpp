// The figures of a SIL run (SilResult), gathered while it runs: the tracking and estimation
// errors of docs/architecture.md 9 at every slow step, how still the platform holds, and
// when each injected fault became detectable and was detected.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "control/reference.hpp"
#include "model/kinematics.hpp"
#include "plant/ode_plant.hpp"
#include "sil/fault_spec.hpp"
#include "sil/sil_run.hpp"
#include "sil/target.hpp"

namespace stewart::sim {

// The errors over the run: means over its last kMetricWindow_s (the "final" figures), rms
// and per-axis maxima after its first kMetricWindow_s.
class ErrorMetrics {
 public:
  static constexpr double kMetricWindow_s = 1.0;  // docs/architecture.md 9

  struct Sample {
    double e_t = 0.0, e_l = 0.0;
  };

  explicit ErrorMetrics(double duration_s) : duration_s_(duration_s) {}
  // One slow step at scenario time ts: the true state xi, the firmware's estimate and the
  // scenario's reference.
  Sample add(double ts, const model::Vec12& xi, const model::Vec12& xi_hat, const control::Reference& ref);
  void finish(SilResult& r) const;

 private:
  double duration_s_;
  double final_t_ = 0, final_l_ = 0, rms_t_ = 0, rms_l_ = 0;
  double final_pose_ = 0, final_linear_rate_ = 0, final_angular_rate_ = 0;
  int n_final_ = 0, n_rms_ = 0;
  double max_error_[6] = {};
  bool non_finite_ = false;
};

// The hold figures of SilResult: how still the platform stands where it should. Fed every
// tick with the scenario's reference, the true state and the duties applied.
class HoldMeter {
 public:
  void add(const control::Reference& ref, const PlantState& truth, const model::Vec6& duty, double ts);
  void finish(SilResult& r) const;

 private:
  struct Sums {
    long ticks = 0;
    int last_sign[6] = {};  // 0 at the start of a stretch: its first push is no reversal
    long reversals[6] = {};
    double rate_sq[6] = {};

    void end_stretch();
    void add(const PlantState& truth, const model::Vec6& duty);
    void finish(SilResult::HoldFigures& h) const;
  };
  bool have_ref_ = false;
  bool in_hold_ = false;
  model::Vec6 last_q_ = model::Vec6::Zero();
  double rest_since_s_ = 0.0;
  Sums all_, last_;
};

// The control effort: the rms of the six duties applied, over every tick of the scenario
// (the duty is what the supply delivers: a controller that asks less of it wears the drives
// and the screws less and leaves more headroom).
class EffortMeter {
 public:
  void add(const model::Vec6& duty) {
    sum_sq_ += duty.squaredNorm();
    ++ticks_;
  }
  void finish(SilResult& r) const {
    r.duty_rms = ticks_ > 0 ? std::sqrt(sum_sq_ / (6.0 * static_cast<double>(ticks_))) : 0.0;
  }

 private:
  double sum_sq_ = 0.0;
  long ticks_ = 0;
};

// Per injected fault: when it became detectable (fault_spec.hpp: a stall once the firmware
// asks its leg to move, the others at once) and when the firmware raised its bit.
class FaultTiming {
 public:
  FaultTiming(const std::vector<FaultEvent>& faults, const model::JointGeometry& joints);
  // Every tick of the scenario, with the scenario's reference then.
  void add(double ts, const PlantState& truth, const Target& fw, const control::Reference& ref);
  void finish(SilResult& r) const;

 private:
  const std::vector<FaultEvent>& faults_;
  const model::JointGeometry& joints_;
  std::vector<double> detected_after_s_, due_after_s_, jammed_leg_m_;
};

}  // namespace stewart::sim
