#include "control/lqr.hpp"

namespace stewart::control {

LqrDesign design_lqr(const double (&state_weight)[12], const double (&input_weight)[6],
                     double dt_s, bool discrete) {
  using model::Mat12;
  using Mat12x6 = Eigen::Matrix<double, 12, 6>;
  Mat12 a = Mat12::Zero();
  a.topRightCorner<6, 6>().setIdentity();
  Mat12x6 b = Mat12x6::Zero();
  b.bottomRows<6>().setIdentity();
  Mat12 n = Mat12::Zero();
  model::Mat6 o = model::Mat6::Zero();
  for (int i = 0; i < 12; ++i) n(i, i) = state_weight[i];
  for (int i = 0; i < 6; ++i) o(i, i) = input_weight[i];

  RiccatiResult<12, 6> r;
  if (discrete) {
    r = solve_dare<12, 6>(Mat12::Identity() + dt_s * a, dt_s * b, n * dt_s, o * dt_s);
  } else {
    r = solve_care<12, 6>(a, b, n, o);
  }
  return LqrDesign{r.K, r.status, r.iterations, r.residual, discrete};
}

LqrDesign design_lqr(const params::Profile& p, LqrKind kind) {
  const bool discrete =
      kind == LqrKind::profile ? p.control.discrete_lqr : kind == LqrKind::discrete;
  return design_lqr(p.control.state_weight, p.control.input_weight, p.dt_s, discrete);
}

}  // namespace stewart::control
