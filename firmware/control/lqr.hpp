// The LQR gain of the feedback-linearised platform, a double integrator per axis:
//   xi = [q; qdot], xidot = A xi + B v, A = [0 I; 0 0], B = [0; I]   (paper eq. 13-14)
// continuous: CARE with weights N, O;
// discrete:   the paper's sampled model (eq. 15) A_d = I + dt A, B_d = dt B, with the cost
//             sum_k (xi^T N xi + v^T O v) dt, i.e. DARE with Q = N dt, R = O dt, so the
//             gain tends to the continuous one as dt -> 0.
// N and O are diagonal (the profile's and the parameters' weights are their diagonals), so
// the axes do not couple: the 12-state equation is six 2-state ones, one per axis, whose
// solutions are the blocks of its solution. The gain is designed so, an axis at a time:
// K(i, i) = k_p and K(i, i + 6) = k_v of axis i, every other entry 0. That is a few thousand
// instructions an axis, where the 12-state equation is a slow step's budget an iteration.
#pragma once

#include <cstdint>

#include "control/riccati.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::control {

using Gain = model::Mat6x12;  // v = -K (xi - xi_des)

// The diagonals of N (the pose's six, then the rates') and of O: what a gain is designed for.
struct LqrWeights {
  double state[12];
  double input[6];
};
inline bool operator==(const LqrWeights& a, const LqrWeights& b) noexcept {
  for (int i = 0; i < 12; ++i) {
    if (a.state[i] != b.state[i]) return false;
  }
  for (int i = 0; i < 6; ++i) {
    if (a.input[i] != b.input[i]) return false;
  }
  return true;
}
inline bool operator!=(const LqrWeights& a, const LqrWeights& b) noexcept { return !(a == b); }

struct LqrDesign {
  Gain K;
  RiccatiStatus status;  // the worst axis's
  int iterations;        // the most an axis took
  double residual;       // the largest of the axes' (the 12-state equation's)
  bool discrete;
  bool ok() const { return status == RiccatiStatus::converged; }
};

enum class LqrKind { continuous, discrete, profile };

LqrDesign design_lqr(const params::Profile& p, LqrKind kind = LqrKind::profile);

// The same with explicit weights and period (for tests and tools).
LqrDesign design_lqr(const double (&state_weight)[12], const double (&input_weight)[6], double dt_s, bool discrete);

// One axis of it: the weights on its pose error, its rate error and its input.
RiccatiResult<2, 1> design_lqr_axis(double pose_weight, double rate_weight, double input_weight, double dt_s,
                                    bool discrete);

// A design an axis per call, for a period to keep: the slow step redesigns FL-LQR's gain
// after a weight is set, an axis per step. The same arithmetic as design_lqr: the same
// weights give the same gain, bit for bit.
class LqrRedesign {
 public:
  enum class State : std::uint8_t { idle, designing, done, failed };

  // Begins a design for these weights (idle, done or failed before: it starts again).
  void start(const LqrWeights& weights, double dt_s, bool discrete) noexcept;
  // The next axis; the state after it (done after the sixth, failed at an axis that fails).
  State step() noexcept;
  State state() const noexcept { return state_; }
  // The weights of the design begun last.
  const LqrWeights& weights() const noexcept { return weights_; }
  bool busy() const noexcept { return state_ == State::designing; }
  // After done: the design (ok()); after failed: why not, the gain incomplete.
  const LqrDesign& result() const noexcept { return result_; }
  // Nothing to do any more (idle), the result kept.
  void cancel() noexcept { state_ = State::idle; }

 private:
  LqrWeights weights_ = {};
  double dt_s_ = 0.0;
  State state_ = State::idle;
  int axis_ = 0;  // the next axis step() designs
  LqrDesign result_{Gain::Zero(), RiccatiStatus::invalid_input, 0, 0.0, true};
};

}  // namespace stewart::control
