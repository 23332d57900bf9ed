#include "model/forward_kinematics.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "model/kinematics.hpp"

namespace stewart::model {
namespace {

// Levenberg-Marquardt damping: relative to diag(J^T J), from nearly Gauss-Newton up to a
// gradient step. A failed trial multiplies it by 10; kMaxTrials failures in a row mean no
// descent direction is left.
constexpr double kLambdaStart = 1e-6;
constexpr double kLambdaMin = 1e-12;
constexpr double kLambdaMax = 1e8;
constexpr int kMaxTrials = 12;

double residual(const JointGeometry& g, const Vec6& q, const Vec6& target, Legs& legs, Vec6& f) {
  inverse_kinematics(g, q, legs);
  f = legs.length_m - target;
  return f.squaredNorm();
}

}  // namespace

FkResult forward_kinematics(const JointGeometry& g, const params::ForwardKinematics& opt, const Vec6& legs_m,
                            const Vec6& guess) {
  FkResult result{guess, FkStatus::invalid_input, 0, 0.0};
  if (!legs_m.allFinite() || !guess.allFinite() || (legs_m.array() <= 0.0).any()) {
    result.residual_m = INFINITY;
    return result;
  }
  Legs legs;
  Vec6 f;
  Vec6 q = guess;
  double cost = residual(g, q, legs_m, legs, f);
  double lambda = kLambdaStart;
  result.status = FkStatus::not_converged;
  for (int it = 0; it <= opt.max_iterations; ++it) {
    result.iterations = it;
    if (f.cwiseAbs().maxCoeff() < opt.tolerance_m) {
      result.status = FkStatus::converged;
      break;
    }
    if (it == opt.max_iterations) break;
    const Mat6 jq = leg_pose_jacobian(legs, q.tail<3>());
    const Mat6 jtj = jq.transpose() * jq;
    const Vec6 grad = jq.transpose() * f;
    bool accepted = false;
    for (int trial = 0; trial < kMaxTrials && !accepted; ++trial) {
      Mat6 a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-12).matrix();
      const Eigen::LDLT<Mat6> ldlt(a);
      const Vec6 step = -ldlt.solve(grad);
      const Vec6 q_try = q + step;
      Legs legs_try;
      Vec6 f_try;
      const double cost_try = residual(g, q_try, legs_m, legs_try, f_try);
      if (ldlt.info() == Eigen::Success && std::isfinite(cost_try) && cost_try < cost) {
        q = q_try;
        legs = legs_try;
        f = f_try;
        cost = cost_try;
        lambda = std::fmax(lambda * 0.1, kLambdaMin);
        accepted = true;
      } else {
        lambda = std::fmin(lambda * 10.0, kLambdaMax);
      }
    }
    if (!accepted) break;  // a local minimum with a residual: no pose has these lengths
  }
  result.pose = q;
  result.residual_m = f.cwiseAbs().maxCoeff();
  if (result.status == FkStatus::converged && q(idx::kZ) < opt.min_height_m) {
    result.status = FkStatus::mirror_solution;
  }
  return result;
}

const char* to_string(FkStatus s) {
  switch (s) {
    case FkStatus::converged: return "converged";
    case FkStatus::not_converged: return "not_converged";
    case FkStatus::invalid_input: return "invalid_input";
    case FkStatus::mirror_solution: return "mirror_solution";
  }
  return "unknown";
}

}  // namespace stewart::model
