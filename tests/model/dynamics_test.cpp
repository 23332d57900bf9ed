// The analytic dynamics against quantities computed here, independently, from the bodies:
// the platform and, per leg, a top part (CoM l_t below the platform joint) and a bottom part
// (CoM l_b above the base joint), each with its mass and transverse inertia.
#include "model/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart::model;
using stewart::params::kDefault;
using stewart::params::kPaper;
using stewart::params::Profile;

// Body positions as the test understands the mechanism.
struct Bodies {
  Vec3 platform_com;
  Mat3 platform_rotation;
  Vec3 top_com[6], bottom_com[6], leg_dir[6];
};

Bodies bodies(const DynamicsModel& m, const Vec6& q) {
  Bodies b;
  b.platform_rotation = rotation(q.tail<3>());
  b.platform_com = q.head<3>() + b.platform_rotation * m.control_point_m;
  for (int i = 0; i < 6; ++i) {
    const Vec3 joint = q.head<3>() + b.platform_rotation * m.geometry.platform[i];
    const Vec3 n = (joint - m.geometry.base[i]).normalized();
    b.leg_dir[i] = n;
    b.top_com[i] = joint - m.top_com_m * n;
    b.bottom_com[i] = m.geometry.base[i] + m.bottom_com_m * n;
  }
  return b;
}

// Kinetic energy from body velocities by central differences along q(t) = q + t qdot.
double kinetic_energy(const DynamicsModel& m, const Profile& p, const Vec6& q, const Vec6& qdot) {
  constexpr double h = 1e-6;
  const Bodies a = bodies(m, q + h * qdot), b = bodies(m, q - h * qdot), c = bodies(m, q);
  const Vec3 v = (a.platform_com - b.platform_com) / (2 * h);
  const Mat3 w_x = (a.platform_rotation - b.platform_rotation) / (2 * h) * c.platform_rotation.transpose();
  const Vec3 w(w_x(2, 1), w_x(0, 2), w_x(1, 0));
  const Mat3 inertia = c.platform_rotation * m.platform_inertia_kg_m2 * c.platform_rotation.transpose();
  double t = 0.5 * m.platform_mass_kg * v.squaredNorm() + 0.5 * w.dot(inertia * w);
  for (int i = 0; i < 6; ++i) {
    const Vec3 vt = (a.top_com[i] - b.top_com[i]) / (2 * h);
    const Vec3 vb = (a.bottom_com[i] - b.bottom_com[i]) / (2 * h);
    const Vec3 ndot = (a.leg_dir[i] - b.leg_dir[i]) / (2 * h);
    const Vec3 wl = c.leg_dir[i].cross(ndot);  // the leg's angular velocity across its axis
    t += 0.5 * m.top_mass_kg * vt.squaredNorm() + 0.5 * p.mass.top_inertia_kg_m2 * wl.squaredNorm() +
         0.5 * p.mass.bottom_inertia_kg_m2 * wl.squaredNorm();
    if (p.mass.bottom_translational_energy) t += 0.5 * m.bottom_mass_kg * vb.squaredNorm();
  }
  return t;
}

double potential_energy(const DynamicsModel& m, const Vec6& q) {
  const Bodies b = bodies(m, q);
  double v = m.platform_mass_kg * b.platform_com.z();
  for (int i = 0; i < 6; ++i) v += m.top_mass_kg * b.top_com[i].z() + m.bottom_mass_kg * b.bottom_com[i].z();
  return m.gravity_m_s2 * v;
}

Dynamics eval(const DynamicsModel& m, const Vec6& q, const Vec6& nu) {
  Legs legs;
  inverse_kinematics(m.geometry, q, legs);
  Dynamics d;
  compute_dynamics(m, nu, legs, d);
  return d;
}

// M_q = T^T M T, the inertia in pose coordinates (Euler rates).
Mat6 pose_inertia(const DynamicsModel& m, const Vec6& q) {
  const Mat6 t = twist_from_pose_rate(q.tail<3>());
  return t.transpose() * eval(m, q, Vec6::Zero()).M * t;
}

class DynamicsProfiles : public ::testing::TestWithParam<const Profile*> {};

TEST_P(DynamicsProfiles, InertiaIsSymmetricPositiveDefiniteOverTheWorkspace) {
  const DynamicsModel m = make_dynamics_model(*GetParam());
  std::mt19937_64 rng(5);
  double min_eig = 1e9;
  for (int k = 0; k < 2000; ++k) {
    const Dynamics d = eval(m, stewart::test::random_pose(rng), Vec6::Zero());
    EXPECT_LT((d.M - d.M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::SelfAdjointEigenSolver<Mat6> eig(d.M);
    min_eig = std::fmin(min_eig, eig.eigenvalues().minCoeff());
  }
  // The smallest eigenvalue is a rotational inertia of the platform (~0.01 kg m^2).
  EXPECT_GT(min_eig, 1e-3);
}

TEST_P(DynamicsProfiles, KineticEnergyMatchesTheBodies) {
  const Profile& p = *GetParam();
  const DynamicsModel m = make_dynamics_model(p);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 500; ++k) {
    const Vec6 q = stewart::test::random_pose(rng);
    const Vec6 qdot = stewart::test::random_twist(rng, 0.2, 1.0);
    const Vec6 nu = twist_from_pose_rate(q.tail<3>()) * qdot;
    const double model_t = 0.5 * nu.dot(eval(m, q, nu).M * nu);
    const double body_t = kinetic_energy(m, p, q, qdot);
    // Finite-difference velocities are accurate to ~1e-10 relative.
    EXPECT_NEAR(model_t, body_t, 1e-8 * body_t + 1e-12) << "pose " << q.transpose();
  }
}

TEST(Dynamics, PaperProfileLacksOnlyTheBottomTranslation) {
  const DynamicsModel full = make_dynamics_model(kDefault);
  const DynamicsModel printed = make_dynamics_model(kPaper);
  std::mt19937_64 rng(7);
  const Vec6 q = stewart::test::random_pose(rng);
  const Vec6 nu = stewart::test::random_twist(rng, 0.2, 1.0);
  const double diff = 0.5 * nu.dot((eval(full, q, nu).M - eval(printed, q, nu).M) * nu);
  // The bottom parts' translational energy, computed from their CoM velocities.
  const Vec6 qdot = twist_from_pose_rate(q.tail<3>()).inverse() * nu;
  constexpr double h = 1e-6;
  const Bodies a = bodies(full, q + h * qdot), b = bodies(full, q - h * qdot);
  double tb = 0.0;
  for (int i = 0; i < 6; ++i)
    tb += 0.5 * full.bottom_mass_kg * ((a.bottom_com[i] - b.bottom_com[i]) / (2 * h)).squaredNorm();
  EXPECT_NEAR(diff, tb, 1e-10 + 1e-8 * tb);
  EXPECT_GT(tb, 0.0);
}

TEST_P(DynamicsProfiles, GravityIsTheGradientOfThePotential) {
  const DynamicsModel m = make_dynamics_model(*GetParam());
  std::mt19937_64 rng(8);
  for (int k = 0; k < 500; ++k) {
    const Vec6 q = stewart::test::random_pose(rng);
    Vec6 grad;
    for (int j = 0; j < 6; ++j) {
      Vec6 dq = Vec6::Zero();
      dq(j) = 1e-6;
      grad(j) = (potential_energy(m, q + dq) - potential_energy(m, q - dq)) / 2e-6;
    }
    // dV/dq = T^T G (G is the generalised force in twist coordinates).
    const Vec6 g_pose = twist_from_pose_rate(q.tail<3>()).transpose() * eval(m, q, Vec6::Zero()).G;
    EXPECT_LT((g_pose - grad).cwiseAbs().maxCoeff(), 1e-7);
  }
  // At home, G is the weight of what the legs carry: positive z, no torque.
  const Dynamics d = eval(m, home_pose(GetParam()->geometry), Vec6::Zero());
  EXPECT_GT(d.G(2), m.platform_mass_kg * m.gravity_m_s2);
  EXPECT_LT(d.G.tail<3>().norm(), 1e-12);
}

TEST_P(DynamicsProfiles, HIsTheTransposedLegJacobianAndDoesVirtualWork) {
  const DynamicsModel m = make_dynamics_model(*GetParam());
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    const Vec6 q = stewart::test::random_pose(rng);
    const Vec6 nu = stewart::test::random_twist(rng, 0.2, 1.0);
    Legs legs;
    inverse_kinematics(m.geometry, q, legs);
    Dynamics d;
    compute_dynamics(m, nu, legs, d);
    EXPECT_EQ(d.H, legs.jacobian.transpose());
    const Vec6 f = stewart::test::random_twist(rng, 50.0, 50.0);
    EXPECT_NEAR((d.H * f).dot(nu), f.dot(legs.jacobian * nu), 1e-12);
  }
}

// Euler-Lagrange in pose coordinates from finite differences of M_q = T^T M T and of the
// potential, against the model's T^T (M nudot + C nu + G) with nudot = T qddot + Tdot qdot.
TEST_P(DynamicsProfiles, CoriolisMatchesTheFiniteDifferenceLagrangian) {
  const DynamicsModel m = make_dynamics_model(*GetParam());
  std::mt19937_64 rng(10);
  constexpr double h = 1e-5;
  for (int k = 0; k < 200; ++k) {
    const Vec6 q = stewart::test::random_pose(rng);
    const Vec6 qdot = stewart::test::random_twist(rng, 0.2, 1.0);
    const Vec6 qddot = stewart::test::random_twist(rng, 1.0, 5.0);
    Mat6 dm[6];
    for (int j = 0; j < 6; ++j) {
      Vec6 dq = Vec6::Zero();
      dq(j) = h;
      dm[j] = (pose_inertia(m, q + dq) - pose_inertia(m, q - dq)) / (2 * h);
    }
    Mat6 mdot = Mat6::Zero();
    Vec6 dtdq;
    for (int j = 0; j < 6; ++j) {
      mdot += dm[j] * qdot(j);
      dtdq(j) = 0.5 * qdot.dot(dm[j] * qdot);
    }
    Vec6 dvdq;
    for (int j = 0; j < 6; ++j) {
      Vec6 dq = Vec6::Zero();
      dq(j) = h;
      dvdq(j) = (potential_energy(m, q + dq) - potential_energy(m, q - dq)) / (2 * h);
    }
    const Vec6 lagrange = pose_inertia(m, q) * qddot + mdot * qdot - dtdq + dvdq;

    const Vec3 r = q.tail<3>(), rdot = qdot.tail<3>();
    const Mat6 t = twist_from_pose_rate(r);
    const Vec6 nu = t * qdot;
    Vec6 nudot = t * qddot;
    nudot.tail<3>() += euler_to_omega_base_rate(r, rdot) * rdot;
    const Dynamics d = eval(m, q, nu);
    const Vec6 model = t.transpose() * (d.M * nudot + d.C_nu + d.G);
    EXPECT_LT((model - lagrange).cwiseAbs().maxCoeff(), 1e-6) << "pose " << q.transpose();
  }
}

TEST_P(DynamicsProfiles, UnforcedGravityFreeMotionConservesEnergy) {
  DynamicsModel m = make_dynamics_model(*GetParam());
  m.gravity_m_s2 = 0.0;
  Vec6 q = home_pose(GetParam()->geometry);
  q(0) = 0.01;
  q(3) = 0.05;
  Vec6 nu;
  nu << 0.02, -0.01, 0.015, 0.3, -0.2, 0.4;
  const auto deriv = [&](const Vec6& qq, const Vec6& vv, Vec6& dq, Vec6& dv) {
    const Dynamics d = eval(m, qq, vv);
    dq.head<3>() = vv.head<3>();
    dq.tail<3>() = euler_to_omega_base(qq.tail<3>()).inverse() * vv.tail<3>();
    dv = d.M.ldlt().solve(-d.C_nu);
  };
  const double e0 = 0.5 * nu.dot(eval(m, q, nu).M * nu);
  constexpr double dt = 1e-3;
  for (int k = 0; k < 500; ++k) {  // 0.5 s, RK4
    Vec6 k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
    deriv(q, nu, k1q, k1v);
    deriv(q + 0.5 * dt * k1q, nu + 0.5 * dt * k1v, k2q, k2v);
    deriv(q + 0.5 * dt * k2q, nu + 0.5 * dt * k2v, k3q, k3v);
    deriv(q + dt * k3q, nu + dt * k3v, k4q, k4v);
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    nu += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const double e1 = 0.5 * nu.dot(eval(m, q, nu).M * nu);
  // RK4 at 1 ms on motions with ~1 s time scales: drift far below 1e-8 relative if C nu is
  // right; a wrong Coriolis term changes the energy at first order.
  EXPECT_NEAR(e1, e0, 1e-8 * e0);
  EXPECT_GT((q - home_pose(GetParam()->geometry)).norm(), 0.05) << "the platform did move";
}

TEST(Dynamics, AllocatesNothing) {
  const DynamicsModel m = make_dynamics_model(kDefault);
  Legs legs;
  inverse_kinematics(m.geometry, home_pose(kDefault.geometry), legs);
  Dynamics d;
  stewart::test::AllocGuard guard;
  compute_dynamics(m, Vec6::Constant(0.1), legs, d);
  EXPECT_EQ(guard.count(), 0U);
}

INSTANTIATE_TEST_SUITE_P(Profiles, DynamicsProfiles, ::testing::Values(&kPaper, &kDefault),
                         [](const auto& param_info) { return std::string(param_info.param->name); });

}  // namespace
