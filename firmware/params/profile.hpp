// Every number of the platform, in one place, as two parameter profiles:
//   paper    exactly the paper (values and design choices as printed, docs/architecture.md 5-6)
//   default  what this project recommends; each change from `paper` is marked and argued
//            in profiles.cpp beside the value.
// Values the paper does not give come from docs/hardware.md, with the
// source noted beside them. SI units throughout (m, rad, s, N, kg, V, ohm).
#pragma once

#include <cstddef>

namespace stewart::params {

inline constexpr int kLegs = 6;

struct Geometry {
  double base_radius_m;                    // r_b
  double platform_radius_m;                // r_p
  double base_joint_angle_deg[kLegs];      // b_i on {B}
  double platform_joint_angle_deg[kLegs];  // p_i on {P}
  double home_z_m;                         // home pose: platform parallel, centred, at this height
  double leg_min_m;                        // joint to joint, fully retracted
  double leg_max_m;                        // fully extended
  // The largest angle a leg may make with its direction at home, at each end: the universal
  // joint's on the base (in {B}), the spherical joint's on the platform (in {P}). The joints
  // are taken as mounted along the leg at home, each a cone about that direction.
  double base_joint_max_deg;
  double platform_joint_max_deg;
};

struct MassProperties {
  double platform_mass_kg;              // m_p
  double platform_inertia_kg_m2[3][3];  // I_p about the platform origin, in {P}
  double control_point_m[3];            // c_p in {P}
  double bottom_mass_kg;                // m_b, leg part fixed to the base joint
  double bottom_com_m;                  // l_b, from the base joint
  double top_mass_kg;                   // m_t, leg part fixed to the platform joint
  double top_com_m;                     // l_t, from the platform joint
  double bottom_inertia_kg_m2;          // transverse inertia of each part about its CoM
  double top_inertia_kg_m2;             //   (axial inertia is zero in the model)
  double gravity_m_s2;
  // The paper's printed leg kinetic energy omits 1/2 m_b v_b^T v_b (docs/architecture.md 5).
  bool bottom_translational_energy;
};

struct Control {
  double state_weight[12];     // N = diag(...), over [q, qdot] with Euler rates
  double input_weight[6];      // O = diag(...)
  bool discrete_lqr;           // DARE on the sampled double integrator, else CARE
  bool reference_feedforward;  // add qddot_des to the virtual input
  double force_limit_n;        // |F_i| the actuator can deliver
  // The commanded state (what the legs are told to do, integrated from the virtual input)
  // may lead the estimate by at most this much: the anti-windup of that integrator.
  double command_lead_m;    // x, y, z
  double command_lead_rad;  // roll, pitch, yaw
  double command_lead_m_s;  // their rates
  double command_lead_rad_s;
  // Holding a reference at rest: once the estimate and the commanded state are within
  // hold_enter of the reference's pose (per axis) and the commanded rates within
  // hold_enter_rate, the command is the reference's pose itself, at rest, and the legs may
  // hold (the fast loop's hold band); a hold ends when the reference moves or the estimate
  // leaves hold_leave of it.
  double hold_enter_m;
  double hold_enter_rad;
  double hold_enter_m_s;
  double hold_enter_rad_s;
  double hold_leave_m;
  double hold_leave_rad;
};

// The gyro's rate noise the estimator accepts, as a multiple of its configured standard
// deviation (rate_variance_rad2_s2): measured at rest while the gyro bias is learned, a
// spread beyond this raises imu_noisy instead of an estimate that cannot hold its figures.
// Over the learning window's 100 samples the measured deviation is good to ~7 %. On the
// simulator (stewart_sim --scenario hold --noise-scale K, seeds 1-40) the datasheet's gyro
// measures ~1.15 of the configured figure, and imu_noisy is raised at K = 1 and 2 (the
// default campaign's spread) in 0 of 40 boots, at 2.5 in 2, at 3 (the wide one's) in 35.
inline constexpr double kMaxRateNoiseRatio = 3.0;

struct Estimation {
  // Process noise Q = diag(process_diag) + white-noise-acceleration blocks with the
  // per-axis sigma (m/s^2, rad/s^2): [dt^4/4 dt^3/2; dt^3/2 dt^2] sigma^2. The sigma is
  // scheduled on motion: process_accel_sigma with the legs at rest, rising linearly to
  // process_accel_sigma_moving as the fastest estimated leg speed reaches moving_leg_speed
  // (and staying there above it). Equal sigmas (or a zero speed) make Q constant.
  double process_diag[12];
  double process_accel_sigma[6];
  double process_accel_sigma_moving[6];
  double moving_leg_speed_m_s;
  double leg_variance_m2;           // R of the leg-length block (each leg)
  double euler_variance_rad2[3];    // R of the Euler-angle block
  double rate_variance_rad2_s2[3];  // R of the body-rate block
  double initial_variance[12];      // P_0 = diag(...)
  double gate_legs;                 // chi-square gate, 6 degrees of freedom
  double gate_euler;                // 3 degrees of freedom
  double gate_rates;                // 3 degrees of freedom
};

struct Actuator {
  double supply_v;            // H-bridge supply
  double bridge_drop_v;       // L298N saturation drop at about 1 A
  double resistance_ohm;      // motor terminal resistance R
  double back_emf_v_s_m;      // k_e, volts per (m/s) of leg speed
  double force_constant_n_a;  // k_f, newtons per ampere
  double max_speed_m_s;       // no-load speed at the supply voltage
  double backdrive_force_n;   // axial load that turns the lead screw; below it the screw
                              //   is self-locking: a load never moves the leg by itself
};

struct ForwardKinematics {
  int max_iterations;
  double tolerance_m;   // converged when every |residual| is below this
  double min_height_m;  // a solution below this z is the mirror pose: rejected
};

struct Profile {
  const char* name;
  double dt_s;  // slow-loop period
  Geometry geometry;
  MassProperties mass;
  Control control;
  Estimation estimation;
  Actuator actuator;
  ForwardKinematics fk;
};

extern const Profile kPaper;
extern const Profile kDefault;

// The profile called `name` ("paper" or "default"), or nullptr.
const Profile* find_profile(const char* name) noexcept;

}  // namespace stewart::params
