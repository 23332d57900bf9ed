// The rigid-body dynamics of Appendix B (Guo and Li) in twist coordinates:
//   M(q) nudot + C(q, nu) nu + G(q) = H(q) F,   nu = [tdot; omega], omega in {B}, H = J^T,
// G the gradient of the potential (positive z under gravity), F the leg forces (positive
// when a leg pushes the platform away from the base).
//
// Each leg is two rigid parts joined by the slider: a bottom part (mass m_b, CoM at l_b from
// the base joint) and a top part (m_t, CoM at l_t from the platform joint), turning with the
// leg's angular velocity n x v_p / s; axial inertia is zero. With v_p the platform joint's
// velocity, v_n = n . v_p and v_perp = v_p - v_n n, the leg's kinetic energy is
//   T = 1/2 (m_t v_n^2 + mu(s) |v_perp|^2),
//   mu(s) = m_t (1 - l_t/s)^2 + m_b (l_b/s)^2 + (I_t + I_b) / s^2
// where the m_b term is the bottom part's translation, which the paper's printed energy
// leaves out (profile `paper` reproduces that; docs/architecture.md 5).
#pragma once

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::model {

struct DynamicsModel {
  JointGeometry geometry;
  double platform_mass_kg;
  Mat3 platform_inertia_kg_m2;  // about the platform CoM, in {P}
  Vec3 control_point_m;         // platform CoM in {P}
  double top_mass_kg, top_com_m;
  double bottom_mass_kg, bottom_com_m;
  double leg_inertia_kg_m2;  // I_t + I_b, transverse
  double gravity_m_s2;
  bool bottom_translational_energy;
};

DynamicsModel make_dynamics_model(const params::Profile& p);

struct Dynamics {
  Mat6 M;     // inertia, symmetric positive definite
  Vec6 C_nu;  // Coriolis and centrifugal terms, C(q, nu) nu
  Vec6 G;     // gravity
  Mat6 H;     // J^T
};

// Evaluates the terms at pose q and twist nu. `legs` must be inverse_kinematics(q).
void compute_dynamics(const DynamicsModel& m, const Vec6& nu, const Legs& legs, Dynamics& out);

// The leg's mu(s) and dmu/ds (see above).
void leg_inertia_coefficients(const DynamicsModel& m, double s, double& mu, double& dmu_ds);

}  // namespace stewart::model
