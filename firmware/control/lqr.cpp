#include "control/lqr.hpp"

namespace stewart::control {
namespace {

using model::Mat12;
using Mat12x6 = Eigen::Matrix<double, 12, 6>;

// The double integrator and its weights, for either design. Each design is out of line so
// that its operands live only in its own frame (the boot-time design is the deepest stack
// of the Zynq image, make firmware).
struct Plant {
  Mat12 a;
  Mat12x6 b;
  Mat12 n;
  model::Mat6 o;
};

void make_plant(const double (&state_weight)[12], const double (&input_weight)[6], Plant& p) {
  p.a = Mat12::Zero();
  p.a.topRightCorner<6, 6>().setIdentity();
  p.b = Mat12x6::Zero();
  p.b.bottomRows<6>().setIdentity();
  p.n = Mat12::Zero();
  p.o = model::Mat6::Zero();
  for (int i = 0; i < 12; ++i) p.n(i, i) = state_weight[i];
  for (int i = 0; i < 6; ++i) p.o(i, i) = input_weight[i];
}

__attribute__((noinline)) LqrDesign design_discrete(const double (&state_weight)[12], const double (&input_weight)[6],
                                                    double dt_s) {
  Plant p;
  make_plant(state_weight, input_weight, p);
  const RiccatiResult<12, 6> r = solve_dare<12, 6>(Mat12::Identity() + dt_s * p.a, dt_s * p.b, p.n * dt_s, p.o * dt_s);
  return LqrDesign{r.K, r.status, r.iterations, r.residual, true};
}

__attribute__((noinline)) LqrDesign design_continuous(const double (&state_weight)[12],
                                                      const double (&input_weight)[6]) {
  Plant p;
  make_plant(state_weight, input_weight, p);
  const RiccatiResult<12, 6> r = solve_care<12, 6>(p.a, p.b, p.n, p.o);
  return LqrDesign{r.K, r.status, r.iterations, r.residual, false};
}

}  // namespace

LqrDesign design_lqr(const double (&state_weight)[12], const double (&input_weight)[6], double dt_s, bool discrete) {
  return discrete ? design_discrete(state_weight, input_weight, dt_s) : design_continuous(state_weight, input_weight);
}

LqrDesign design_lqr(const params::Profile& p, LqrKind kind) {
  const bool discrete = kind == LqrKind::profile ? p.control.discrete_lqr : kind == LqrKind::discrete;
  return design_lqr(p.control.state_weight, p.control.input_weight, p.dt_s, discrete);
}

}  // namespace stewart::control
