// The LQR gain of the feedback-linearised platform, a double integrator per axis:
//   xi = [q; qdot], xidot = A xi + B v, A = [0 I; 0 0], B = [0; I]   (paper eq. 13-14)
// continuous: CARE with weights N, O;
// discrete:   the paper's sampled model (eq. 15) A_d = I + dt A, B_d = dt B, with the cost
//             sum_k (xi^T N xi + v^T O v) dt, i.e. DARE with Q = N dt, R = O dt, so the
//             gain tends to the continuous one as dt -> 0.
#pragma once

#include "control/riccati.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::control {

using Gain = model::Mat6x12;  // v = -K (xi - xi_des)

struct LqrDesign {
  Gain K;
  RiccatiStatus status;
  int iterations;
  double residual;
  bool discrete;
  bool ok() const { return status == RiccatiStatus::converged; }
};

enum class LqrKind { continuous, discrete, profile };

LqrDesign design_lqr(const params::Profile& p, LqrKind kind = LqrKind::profile);

// The same with explicit weights and period (for tests and tools).
LqrDesign design_lqr(const double (&state_weight)[12], const double (&input_weight)[6], double dt_s, bool discrete);

}  // namespace stewart::control
