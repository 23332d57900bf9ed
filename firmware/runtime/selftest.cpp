#include "runtime/selftest.hpp"

#include <cmath>

#include "control/fl_lqr.hpp"
#include "control/lqr.hpp"
#include "estimation/ekf.hpp"
#include "fastloop/pi_trace.hpp"
#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "protocol/text_writer.hpp"

namespace stewart::runtime {
namespace {
// A pose away from home on every axis, inside the workspace.
constexpr double kPose[6] = {0.02, -0.03, 0.38, 0.10, -0.05, 0.20};
constexpr int kEkfSteps = 50;
constexpr double kFkTolerance = 1e-9;   // m / rad
constexpr double kEkfTolerance = 1e-4;  // m / rad after kEkfSteps on exact data
constexpr double kNanometresPerMetre = 1e9;
}  // namespace

SlowLoopSelfTest run_slow_loop_selftest(const params::Profile& p) noexcept {
  SlowLoopSelfTest r{false, 0U, 0U, false, 0U, false, false};
  model::Vec6 q;
  q << kPose[0], kPose[1], kPose[2], kPose[3], kPose[4], kPose[5];
  const model::JointGeometry g = model::make_geometry(p.geometry);
  model::Legs legs;
  model::inverse_kinematics(g, q, legs);

  const model::FkResult fk = model::forward_kinematics(g, p.fk, legs.length_m, model::home_pose(p.geometry));
  const double fk_error = (fk.pose - q).cwiseAbs().maxCoeff();
  r.fk_iterations = static_cast<std::uint32_t>(fk.iterations);
  r.fk_error_nm = std::isfinite(fk_error) && fk_error < 4.0
                      ? static_cast<std::uint32_t>(std::lround(fk_error * kNanometresPerMetre))
                      : 0xFFFFFFFFU;
  r.fk_ok = fk.converged() && fk_error < kFkTolerance;

  const control::LqrDesign lqr = control::design_lqr(p);
  r.lqr_iterations = static_cast<std::uint32_t>(lqr.iterations);
  r.lqr_ok = lqr.ok() && lqr.K.allFinite() && lqr.K(0, 0) > 0.0;

  estimation::Ekf ekf(estimation::make_ekf_config(p));
  estimation::Measurements z;
  z.legs_m = legs.length_m;
  z.euler_rad = q.tail<3>();
  z.body_rate_rad_s = model::Vec3::Zero();
  z.has_legs = z.has_euler = z.has_rates = true;
  bool ekf_ok = ekf.init(z.legs_m, z.euler_rad) == estimation::EstimatorInit::ok;
  for (int k = 0; k < kEkfSteps && ekf_ok; ++k) {
    ekf.predict(model::Vec6::Zero());
    ekf.update(z);
    ekf_ok = !ekf.fault();
  }
  r.ekf_ok = ekf_ok && (ekf.state().head<6>() - q).cwiseAbs().maxCoeff() < kEkfTolerance &&
             ekf.state().tail<6>().cwiseAbs().maxCoeff() < kEkfTolerance;

  const model::DynamicsModel m = model::make_dynamics_model(p);
  const control::FlLqrConfig cfg = control::make_fl_lqr_config(p, lqr.K);
  model::Vec12 xi = model::Vec12::Zero();
  xi.head<6>() = q;
  const control::Reference hold{0.0, q, model::Vec6::Zero(), model::Vec6::Zero()};
  const control::ForceCommand f = control::fl_lqr(cfg, m, xi, hold, legs);
  r.control_ok = f.valid && f.clamped_legs == 0U && f.force_n.sum() > 0.0;
  return r;
}

std::size_t format_slow_loop_report(const SlowLoopSelfTest& t, char* out, std::size_t size) noexcept {
  protocol::TextWriter w(out, size);
  w.text("slow_loop fk_iterations=").decimal(t.fk_iterations).text(" fk_error_nm=").decimal(t.fk_error_nm);
  w.text(" lqr_iterations=").decimal(t.lqr_iterations);
  w.text(t.ekf_ok ? " ekf=ok" : " ekf=FAIL").text(t.control_ok ? " control=ok" : " control=FAIL");
  w.text(t.pass() ? " selftest=pass\n" : " selftest=FAIL\n");
  return w.finish();
}

BootSelfTest run_boot_selftests(const params::Profile& p, std::uint32_t golden_crc32, char* out,
                                std::size_t size) noexcept {
  BootSelfTest r{false, 0};
  if (out == nullptr || size == 0) return r;
  const fastloop::PiTrace trace = fastloop::run_pi_trace(fastloop::kPiTraceSteps);
  r.length = fastloop::format_pi_trace_report(trace, golden_crc32, out, size);
  const SlowLoopSelfTest slow = run_slow_loop_selftest(p);
  r.length += format_slow_loop_report(slow, out + r.length, size - r.length);
  r.pass = trace.crc32 == golden_crc32 && slow.pass();
  return r;
}

}  // namespace stewart::runtime
