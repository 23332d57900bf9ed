#include "control/lqr.hpp"

#include <cmath>

namespace stewart::control {
namespace {

using Mat2 = Eigen::Matrix<double, 2, 2>;
using Vec2 = Eigen::Matrix<double, 2, 1>;
using Mat1 = Eigen::Matrix<double, 1, 1>;

// An axis's result into the whole design: its two gains, and the worst status, the most
// iterations and the largest residual so far.
void merge_axis(const RiccatiResult<2, 1>& r, int axis, LqrDesign& d) {
  d.K(axis, axis) = r.K(0, 0);
  d.K(axis, axis + 6) = r.K(0, 1);
  if (r.status != RiccatiStatus::converged && d.status == RiccatiStatus::converged) d.status = r.status;
  if (r.iterations > d.iterations) d.iterations = r.iterations;
  d.residual = std::fmax(d.residual, r.residual);
}

LqrDesign empty_design(bool discrete) { return LqrDesign{Gain::Zero(), RiccatiStatus::converged, 0, 0.0, discrete}; }

}  // namespace

RiccatiResult<2, 1> design_lqr_axis(double pose_weight, double rate_weight, double input_weight, double dt_s,
                                    bool discrete) {
  Mat2 a = Mat2::Zero();
  a(0, 1) = 1.0;
  const Vec2 b(0.0, 1.0);
  Mat2 n = Mat2::Zero();
  n(0, 0) = pose_weight;
  n(1, 1) = rate_weight;
  Mat1 o;
  o(0, 0) = input_weight;
  if (discrete) return solve_dare<2, 1>(Mat2::Identity() + dt_s * a, dt_s * b, n * dt_s, o * dt_s);
  return solve_care<2, 1>(a, b, n, o);
}

LqrDesign design_lqr(const double (&state_weight)[12], const double (&input_weight)[6], double dt_s, bool discrete) {
  LqrDesign d = empty_design(discrete);
  for (int i = 0; i < 6; ++i) {
    merge_axis(design_lqr_axis(state_weight[i], state_weight[i + 6], input_weight[i], dt_s, discrete), i, d);
  }
  return d;
}

LqrDesign design_lqr(const params::Profile& p, LqrKind kind) {
  const bool discrete = kind == LqrKind::profile ? p.control.discrete_lqr : kind == LqrKind::discrete;
  return design_lqr(p.control.state_weight, p.control.input_weight, p.dt_s, discrete);
}

void LqrRedesign::start(const LqrWeights& weights, double dt_s, bool discrete) noexcept {
  weights_ = weights;
  dt_s_ = dt_s;
  axis_ = 0;
  result_ = empty_design(discrete);
  state_ = State::designing;
}

LqrRedesign::State LqrRedesign::step() noexcept {
  if (state_ != State::designing) return state_;
  const int i = axis_++;
  merge_axis(design_lqr_axis(weights_.state[i], weights_.state[i + 6], weights_.input[i], dt_s_, result_.discrete), i,
             result_);
  if (!result_.ok()) {
    state_ = State::failed;
  } else if (axis_ == 6) {
    state_ = State::done;
  }
  return state_;
}

}  // namespace stewart::control
