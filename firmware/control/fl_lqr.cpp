#include "control/fl_lqr.hpp"

#include <Eigen/LU>
#include <cmath>

#include "model/rotation.hpp"

namespace stewart::control {

using model::Vec12;
using model::Vec3;
using model::Vec6;

FlLqrConfig make_fl_lqr_config(const params::Profile& p, const Gain& K) {
  return FlLqrConfig{K, p.control.reference_feedforward, p.control.force_limit_n, kSingularRcond};
}

Vec12 state_error(const Vec12& xi, const Reference& ref) {
  Vec12 e;
  e.head<6>() = xi.head<6>() - ref.q;
  e.tail<6>() = xi.tail<6>() - ref.qdot;
  for (int k = model::idx::kRoll; k <= model::idx::kYaw; ++k) e(k) = model::wrap_angle(e(k));
  return e;
}

ForceCommand inverse_dynamics(double force_limit_n, double min_rcond, const model::DynamicsModel& m,
                              const Vec12& xi_hat, const Vec6& v, const model::Legs& legs) {
  ForceCommand out{Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), 0U, false};
  const Vec3 r = xi_hat.segment<3>(model::idx::kRoll);
  const Vec3 rdot = xi_hat.segment<3>(model::idx::kRate + model::idx::kRoll);
  const model::Mat3 eb = model::euler_to_omega_base(r);
  Vec6 nu;
  nu << xi_hat.segment<3>(model::idx::kRate), eb * rdot;
  Vec6 a;
  a << v.head<3>(), eb * v.tail<3>() + model::euler_to_omega_base_rate(r, rdot) * rdot;

  model::Dynamics d;
  model::compute_dynamics(m, nu, legs, d);
  const Eigen::PartialPivLU<model::Mat6> lu(d.H);
  if (!(lu.rcond() >= min_rcond)) return out;
  const Vec6 f = lu.solve(d.M * a + d.C_nu + d.G);
  if (!f.allFinite()) return out;

  out.accel_cmd = v;
  out.force_request_n = f;
  for (int i = 0; i < 6; ++i) {
    const double lim = force_limit_n;
    out.force_n(i) = f(i) > lim ? lim : (f(i) < -lim ? -lim : f(i));
    if (out.force_n(i) != f(i)) out.clamped_legs = static_cast<std::uint8_t>(out.clamped_legs | (1U << i));
  }
  out.valid = true;
  return out;
}

ForceCommand fl_lqr(const FlLqrConfig& c, const model::DynamicsModel& m, const Vec12& xi_hat, const Reference& ref,
                    const model::Legs& legs) {
  if (!xi_hat.allFinite() || !ref.q.allFinite() || !ref.qdot.allFinite() || !ref.qddot.allFinite()) {
    return ForceCommand{Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), 0U, false};
  }
  Vec6 v = -c.K * state_error(xi_hat, ref);
  if (c.feedforward) v += ref.qddot;
  return inverse_dynamics(c.force_limit_n, c.min_rcond, m, xi_hat, v, legs);
}

}  // namespace stewart::control
