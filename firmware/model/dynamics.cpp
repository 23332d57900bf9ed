#include "model/dynamics.hpp"

namespace stewart::model {

DynamicsModel make_dynamics_model(const params::Profile& p) {
  DynamicsModel m{};
  m.geometry = make_geometry(p.geometry);
  m.platform_mass_kg = p.mass.platform_mass_kg;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.platform_inertia_kg_m2(r, c) = p.mass.platform_inertia_kg_m2[r][c];
  }
  m.control_point_m = Vec3(p.mass.control_point_m[0], p.mass.control_point_m[1], p.mass.control_point_m[2]);
  m.top_mass_kg = p.mass.top_mass_kg;
  m.top_com_m = p.mass.top_com_m;
  m.bottom_mass_kg = p.mass.bottom_mass_kg;
  m.bottom_com_m = p.mass.bottom_com_m;
  m.leg_inertia_kg_m2 = p.mass.top_inertia_kg_m2 + p.mass.bottom_inertia_kg_m2;
  m.gravity_m_s2 = p.mass.gravity_m_s2;
  m.bottom_translational_energy = p.mass.bottom_translational_energy;
  return m;
}

void leg_inertia_coefficients(const DynamicsModel& m, double s, double& mu, double& dmu_ds) {
  const double inv = 1.0 / s;
  const double lever = 1.0 - m.top_com_m * inv;  // (s - l_t) / s
  mu = m.top_mass_kg * lever * lever + m.leg_inertia_kg_m2 * inv * inv;
  dmu_ds = 2.0 * m.top_mass_kg * lever * m.top_com_m * inv * inv - 2.0 * m.leg_inertia_kg_m2 * inv * inv * inv;
  if (m.bottom_translational_energy) {
    const double lb = m.bottom_com_m * inv;
    mu += m.bottom_mass_kg * lb * lb;
    dmu_ds -= 2.0 * m.bottom_mass_kg * lb * lb * inv;
  }
}

void compute_dynamics(const DynamicsModel& m, const Vec6& nu, const Legs& legs, Dynamics& out) {
  const Vec3 v = nu.head<3>();
  const Vec3 w = nu.tail<3>();
  const Vec3 ez = Vec3::UnitZ();
  const double g = m.gravity_m_s2;
  const Mat3& R = legs.rotation;

  // Platform, by Newton-Euler about its CoM c = t + R c_p, with v_c = Q_c nu,
  // Q_c = [I, -[R c_p]x], so that Q_c^T f = [f; (R c_p) x f].
  const Vec3 c = R * m.control_point_m;
  const Mat3 cx = skew(c);
  const Mat3 inertia_b = R * m.platform_inertia_kg_m2 * R.transpose();
  const double mp = m.platform_mass_kg;
  out.M.topLeftCorner<3, 3>() = mp * Mat3::Identity();
  out.M.topRightCorner<3, 3>() = -mp * cx;
  out.M.bottomLeftCorner<3, 3>() = mp * cx;
  out.M.bottomRightCorner<3, 3>() = -mp * cx * cx + inertia_b;
  const Vec3 centripetal_c = w.cross(w.cross(c));
  out.C_nu.head<3>() = mp * centripetal_c;
  out.C_nu.tail<3>() = c.cross(mp * centripetal_c) + w.cross(inertia_b * w);
  out.G.head<3>() = mp * g * ez;
  out.G.tail<3>() = c.cross(mp * g * ez);

  // Legs: each contributes through its platform joint, v_p = Q_i nu, Q_i = [I, -[a_i]x].
  for (int i = 0; i < params::kLegs; ++i) {
    const Vec3& a = legs.arm[i];
    const Vec3& n = legs.unit[i];
    const double s = legs.length_m(i);
    double mu = 0.0, dmu = 0.0;
    leg_inertia_coefficients(m, s, mu, dmu);
    const Mat3 proj = Mat3::Identity() - n * n.transpose();
    const Mat3 m_leg = m.top_mass_kg * n * n.transpose() + mu * proj;

    const Vec3 vp = v + w.cross(a);
    const double vn = n.dot(vp);
    const Vec3 vperp = vp - vn * n;
    const double vperp2 = vperp.squaredNorm();
    // Euler-Lagrange of the leg in its joint coordinates x_p: velocity-product terms...
    const Vec3 c_leg = n * (vperp2 * ((m.top_mass_kg - mu) / s - 0.5 * dmu)) + dmu * vn * vperp;
    // ...plus the leg inertia times the joint's centripetal acceleration omega x (omega x a).
    const Vec3 f_velocity = m_leg * w.cross(w.cross(a)) + c_leg;
    // Gravity on both parts: top CoM at x_p - l_t n, bottom CoM at b + l_b n.
    const Vec3 pez = proj * ez;
    const Vec3 f_gravity =
        g * (m.top_mass_kg * (ez - (m.top_com_m / s) * pez) + m.bottom_mass_kg * (m.bottom_com_m / s) * pez);

    const Mat3 ax = skew(a);
    out.M.topLeftCorner<3, 3>() += m_leg;
    out.M.topRightCorner<3, 3>() -= m_leg * ax;
    out.M.bottomLeftCorner<3, 3>() += ax * m_leg;
    out.M.bottomRightCorner<3, 3>() -= ax * m_leg * ax;
    out.C_nu.head<3>() += f_velocity;
    out.C_nu.tail<3>() += a.cross(f_velocity);
    out.G.head<3>() += f_gravity;
    out.G.tail<3>() += a.cross(f_gravity);
  }
  out.H = legs.jacobian.transpose();
}

}  // namespace stewart::model
