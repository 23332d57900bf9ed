// Closed loop on the analytic model with ideal actuators: the plant is the default profile's
// dynamics (complete leg energy) integrated with RK4 at 1 ms, the controller runs at 100 Hz
// on the true state and its output is held for the period.
//
// FL-LQR drives that plant with its forces. The kinematic baseline makes the legs follow
// inverse kinematics of the reference; its ideal actuator is the lead-screw motor as a
// speed source (its back-EMF damping, k_f k_e / R ~ 2 kN s/m, dwarfs the load), driven by
// a proportional duty loop that saturates at 5 mm of error (a stand-in for the fast loop of
// the next issue):  sdot = clamp(V duty / k_e, +-v_max), duty = clamp(kp (s_target - s)).
// Its pose is forward kinematics of the legs. The comparison is made after the initial
// transient (the paper starts at z = 0.32 m below the 0.40 m reference), over the last
// 10 s, where it measures how each law tracks the moving reference.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>

#include "control/actuator_map.hpp"
#include "control/fl_lqr.hpp"
#include "control/reference.hpp"
#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "model/rotation.hpp"

namespace {

using namespace stewart;
using control::Reference;
using model::Vec12;
using model::Vec3;
using model::Vec6;

constexpr double kPlantDt = 1e-3;
constexpr double kServoSaturation_m = 5e-3;

struct Plant {
  model::DynamicsModel m = model::make_dynamics_model(params::kDefault);
  Vec12 xi = Vec12::Zero();  // true [q, qdot]

  Vec12 derivative(const Vec12& x, const Vec6& f) const {
    model::Legs legs;
    model::inverse_kinematics(m.geometry, x.head<6>(), legs);
    const Vec3 r = x.segment<3>(3), rdot = x.segment<3>(9);
    const model::Mat3 eb = model::euler_to_omega_base(r);
    Vec6 nu;
    nu << x.segment<3>(6), eb * rdot;
    model::Dynamics d;
    model::compute_dynamics(m, nu, legs, d);
    const Vec6 nudot = d.M.ldlt().solve(d.H * f - d.C_nu - d.G);
    Vec12 dx;
    dx.head<6>() = x.tail<6>();
    dx.segment<3>(6) = nudot.head<3>();
    dx.tail<3>() = eb.inverse() * (nudot.tail<3>() - model::euler_to_omega_base_rate(r, rdot) * rdot);
    return dx;
  }
  void step(const Vec6& f) {
    const Vec12 k1 = derivative(xi, f), k2 = derivative(xi + 0.5 * kPlantDt * k1, f),
                k3 = derivative(xi + 0.5 * kPlantDt * k2, f), k4 = derivative(xi + kPlantDt * k3, f);
    xi += kPlantDt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

enum class Law { fl_lqr, kinematic };

struct RunMetrics {
  double e_t_final;     // mean of e_t over the last second
  double e_t_rms;       // after the first second
  double e_t_rms_late;  // over the last 10 s
  double max_force;
};

RunMetrics run(const params::Profile& p, Law law, control::Scenario scenario) {
  Plant plant;
  plant.xi.head<6>() = model::home_pose(p.geometry);  // paper: xi_0 at z = 0.32
  const control::LqrDesign lqr = control::design_lqr(p);
  const control::FlLqrConfig cfg = control::make_fl_lqr_config(p, lqr.K);
  const model::DynamicsModel ctrl_model = model::make_dynamics_model(p);
  const control::ActuatorMap map = control::make_actuator_map(p);
  const params::Actuator& a = p.actuator;
  const double volts = a.supply_v - a.bridge_drop_v;
  const double kp_duty = 1.0 / kServoSaturation_m;
  control::ReferenceGenerator gen;
  gen.start(scenario, model::home_pose(p.geometry));
  const double duration = gen.duration_s();
  const int periods = static_cast<int>(std::lround(duration / p.dt_s));
  const int substeps = static_cast<int>(std::lround(p.dt_s / kPlantDt));
  RunMetrics out{0.0, 0.0, 0.0, 0.0};
  int n_final = 0, n_rms = 0, n_late = 0;
  Vec6 legs_s;  // the kinematic plant's leg lengths
  {
    model::Legs legs;
    model::inverse_kinematics(plant.m.geometry, plant.xi.head<6>(), legs);
    legs_s = legs.length_m;
  }
  Vec6 kinematic_target = legs_s;  // the baseline's speed-limited leg targets start at the legs
  for (int k = 0; k < periods; ++k) {
    const double t = k * p.dt_s;
    const Reference ref = gen.sample(t);
    const double e_t = control::state_error(plant.xi, ref).norm();
    if (t >= duration - 1.0) {
      out.e_t_final += e_t;
      ++n_final;
    }
    if (t >= 1.0) {
      out.e_t_rms += e_t * e_t;
      ++n_rms;
    }
    if (t >= duration - 10.0) {
      out.e_t_rms_late += e_t * e_t;
      ++n_late;
    }
    Vec6 force = Vec6::Zero();
    control::LegCommand legs_cmd{};
    if (law == Law::fl_lqr) {
      model::Legs legs;
      model::inverse_kinematics(ctrl_model.geometry, plant.xi.head<6>(), legs);
      const control::ForceCommand c = control::fl_lqr(cfg, ctrl_model, plant.xi, ref, legs);
      EXPECT_TRUE(c.valid);
      force = c.force_n;
    } else {
      const Reference next = gen.sample(t + p.dt_s);
      legs_cmd = control::kinematic_baseline(map, next.q, next.qdot, kinematic_target);
    }
    for (int j = 0; j < substeps; ++j) {
      if (law == Law::fl_lqr) {
        out.max_force = std::fmax(out.max_force, force.cwiseAbs().maxCoeff());
        plant.step(force);
        continue;
      }
      Vec6 sdot;
      for (int i = 0; i < 6; ++i) {
        double duty = kp_duty * (legs_cmd.target_m(i) - legs_s(i));
        duty = duty > 1.0 ? 1.0 : (duty < -1.0 ? -1.0 : duty);
        const double v = volts * duty / a.back_emf_v_s_m;
        sdot(i) = v > a.max_speed_m_s ? a.max_speed_m_s : (v < -a.max_speed_m_s ? -a.max_speed_m_s : v);
      }
      legs_s += kPlantDt * sdot;
      const model::FkResult fk = model::forward_kinematics(plant.m.geometry, p.fk, legs_s, plant.xi.head<6>());
      EXPECT_TRUE(fk.converged());
      model::Legs legs;
      model::inverse_kinematics(plant.m.geometry, fk.pose, legs);
      plant.xi.head<6>() = fk.pose;
      plant.xi.tail<6>() = model::leg_pose_jacobian(legs, fk.pose.tail<3>()).partialPivLu().solve(sdot);
    }
  }
  out.e_t_final /= n_final;
  out.e_t_rms = std::sqrt(out.e_t_rms / n_rms);
  out.e_t_rms_late = std::sqrt(out.e_t_rms_late / n_late);
  return out;
}

void print(const char* what, const RunMetrics& m) {
  std::printf("%-24s e_t_final %.5f  e_t_rms %.5f  last 10 s %.5f  max |F| %.1f N\n", what, m.e_t_final, m.e_t_rms,
              m.e_t_rms_late, m.max_force);
}

TEST(ClosedLoop, FlLqrTracksTheStepScenario) {
  const RunMetrics d = run(params::kDefault, Law::fl_lqr, control::Scenario::step);
  const RunMetrics p = run(params::kPaper, Law::fl_lqr, control::Scenario::step);
  print("step fl-lqr default", d);
  print("step fl-lqr paper", p);
  // The paper's bound on the final tracking error, r_t = 0.02.
  EXPECT_LT(d.e_t_final, 0.02);
  EXPECT_LT(p.e_t_final, 0.02);
  EXPECT_LE(d.max_force, params::kDefault.control.force_limit_n);
}

TEST(ClosedLoop, FlLqrClearlyBeatsTheKinematicBaselineOnTheSinusoid) {
  const RunMetrics fl = run(params::kDefault, Law::fl_lqr, control::Scenario::sine);
  const RunMetrics fl_paper = run(params::kPaper, Law::fl_lqr, control::Scenario::sine);
  const RunMetrics kin = run(params::kDefault, Law::kinematic, control::Scenario::sine);
  print("sine fl-lqr default", fl);
  print("sine fl-lqr paper", fl_paper);
  print("sine kinematic", kin);
  EXPECT_LT(fl.e_t_rms_late, 0.5 * kin.e_t_rms_late);
  EXPECT_LT(fl.e_t_final, 0.5 * kin.e_t_final);
  EXPECT_LT(fl.e_t_final, 0.02);
  // Without feed-forward the paper's law lags the moving reference, but stays bounded.
  EXPECT_LT(fl_paper.e_t_final, 0.2);
  EXPECT_GT(fl_paper.e_t_rms, fl.e_t_rms);
}

}  // namespace
