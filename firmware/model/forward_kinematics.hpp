// Forward kinematics: the pose whose legs have the measured lengths, by Levenberg-Marquardt
// on the leg residuals s(q) - s_meas with the analytic Jacobian ds/dq = J T(r). The damping
// shrinks towards Gauss-Newton as the residual falls, so the last iterations converge
// quadratically; far from the solution it keeps every accepted step a descent step.
#pragma once

#include "model/geometry.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::model {

enum class FkStatus {
  converged,
  not_converged,    // iteration budget spent, or no step reduced the residual any more
  invalid_input,    // a length is not finite or not positive
  mirror_solution,  // the residual vanished at a pose below min_height (platform flipped)
};

struct FkResult {
  Vec6 pose;  // the last iterate (meaningful only when converged)
  FkStatus status;
  int iterations;
  double residual_m;  // max |s_i(pose) - s_meas_i|
  bool converged() const { return status == FkStatus::converged; }
};

FkResult forward_kinematics(const JointGeometry& g, const params::ForwardKinematics& opt, const Vec6& legs_m,
                            const Vec6& guess);

const char* to_string(FkStatus s);

}  // namespace stewart::model
