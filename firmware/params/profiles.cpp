#include "params/profile.hpp"

#include "params/controllers/fl_lqr.hpp"

#include <cstring>

namespace stewart::params {
namespace {

// Shared by both profiles: the platform as the paper describes it (section II, eq. 1) and
// docs/architecture.md section 5, plus the assumed values of docs/hardware.md.
constexpr Geometry kGeometry{
    0.20,                                       // r_b, paper
    0.16,                                       // r_p, paper
    {-20.0, 20.0, 100.0, 140.0, 220.0, 260.0},  // docs/architecture.md 5
    {-40.0, 40.0, 80.0, 160.0, 200.0, 280.0},   // docs/architecture.md 5
    0.32,                                       // paper section V, xi_0
    0.30,                                       // assumed: docs/hardware.md (retracted length)
    0.50,                                       // assumed: retracted + 200 mm stroke
    40.0,                                       // assumed: the 10 mm universal joint's working angle (docs/hardware.md)
    45.0,                                       // assumed: the spherical joint's tilt, as a cone (docs/hardware.md)
};

constexpr double kBottomMass = 0.1187;  // paper
constexpr double kBottomCom = 0.13861;  // paper
constexpr double kTopMass = 0.027;      // paper
constexpr double kTopCom = 0.1;         // paper

constexpr MassProperties mass_properties(bool bottom_translational_energy) {
  return MassProperties{
      0.528,                                                         // m_p, paper
      {{0.03, 0.01, 0.01}, {0.01, 0.03, 0.01}, {0.01, 0.01, 0.02}},  // I_p, paper eq. 1
      {0.0, 0.0, 0.0},                                               // c_p: assumed, docs/hardware.md
      kBottomMass,
      kBottomCom,
      kTopMass,
      kTopCom,
      kBottomMass * kBottomCom * kBottomCom / 3.0,  // I_b = diag(m l^2/3, m l^2/3, 0), eq. 1
      kTopMass * kTopCom * kTopCom / 3.0,           // I_t, same form
      9.81,
      bottom_translational_energy,
  };
}

constexpr Actuator kActuator{
    12.0,   // supply: the actuator's rated voltage (paper BoM: 6-16 V supply)
    2.5,    // L298N drop at 1 A (1.35 V source + 1.2 V sink), docs/hardware.md
    12.0,   // R = 12 V / 1 A stall current, docs/hardware.md
    261.0,  // k_e = 12 V / 0.046 m/s, docs/hardware.md
    100.0,  // k_f = 100 N / 1 A, docs/hardware.md
    0.046,  // no-load speed at 12 V, P16 datasheet 22:1
    35.0,   // back-drive force, docs/hardware.md (assumed there)
};

// Holding still, the same in both profiles. Within hold_enter of the reference the command
// becomes the reference's pose at rest (the legs go there and stop), so the band sets only
// when the feedback hands over, not how close the platform ends up. 0.6 mm and 3 mrad, with
// the command's rates below 1 mm/s and 5 mrad/s: the step's last yaw step is then held
// from 1-2 s after it settles (seeds 1-5; 0.3 mm and 1.5 mrad left seeds 1, 4 and 5 still
// hunting 5 s after it, 1.0 mm and 4.5 mrad with 3 mm/s handed over mid-move and doubled
// e_t_final). Leaving at 1 mm and 5 mrad: far beyond the estimate's noise at rest (~30 um
// and ~0.2 mrad), so only a real disturbance (a payload set down, a push) ends a hold.
struct HoldTolerances {
  double enter_m, enter_rad, enter_m_s, enter_rad_s, leave_m, leave_rad;
};
constexpr HoldTolerances kHold{0.6e-3, 3e-3, 1e-3, 5e-3, 1e-3, 5e-3};

constexpr ForwardKinematics kFk{
    50,     // Newton converges in < 10 from the home guess; 50 covers far guesses
    1e-11,  // leg residual, m: three orders below the 1e-9 m the tests demand
    0.10,   // z below 10 cm cannot be reached (legs >= 0.30 m): the mirror solution
};

}  // namespace

const Profile kPaper{
    "paper",
    0.01,  // paper section V
    kGeometry,
    mass_properties(false),  // the printed leg energy
    Control{
        {30, 30, 5, 30, 30, 200, 3, 3, 1, 3, 3, 20},  // N, paper section V-A
        {10, 10, 10, 10, 10, 10},                     // O = 10 I
        false,                                        // continuous LQR (CARE), paper
        false,                                        // eq. 12 has no feed-forward
        100.0,                                        // stall force at 12 V, docs/hardware.md (assumed)
        // The paper drove force (LabVIEW); our lead-screw legs are velocity sources, so
        // the commanded state is integrated (docs/model.md) and bounded: 5 mm / 0.02 rad
        // of lead (together at most ~8 mm on a leg, inside the 10 mm tracking watchdog),
        // 20 mm/s / 0.1 rad/s in rate.
        0.005,
        0.02,
        0.020,
        0.10,
        kHold.enter_m,
        kHold.enter_rad,
        kHold.enter_m_s,
        kHold.enter_rad_s,
        kHold.leave_m,
        kHold.leave_rad,
    },
    Estimation{
        // The paper's pseudo-code uses V as the process noise and W as the measurement
        // noise (docs/architecture.md 5): Q = V, R = W.
        {1, 1, 1, 1, 1, 1, 5, 5, 5, 5, 5, 5},
        {0, 0, 0, 0, 0, 0},
        {0, 0, 0, 0, 0, 0},  // the paper's Q is constant
        0.0,
        10.0,
        {1, 1, 1},
        {3, 3, 3},
        {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01},  // 1e-2 diag(100.., 1..)
        // Gates are this project's (the paper has none); with the paper's R they
        // practically never fire. 99.9 % chi-square quantiles.
        22.458,
        16.266,
        16.266,
    },
    kActuator,
    kFk,
};

const Profile kDefault{
    "default",
    0.01,
    kGeometry,
    // Changed: the complete leg energy, with the bottom part's translation.
    mass_properties(true),
    Control{
        // Changed: rate weights about a fifth of the pose's (params/controllers/fl_lqr.hpp).
        {kLqrPoseWeight[0], kLqrPoseWeight[1], kLqrPoseWeight[2], kLqrPoseWeight[3], kLqrPoseWeight[4],
         kLqrPoseWeight[5], kLqrRateWeight[0], kLqrRateWeight[1], kLqrRateWeight[2], kLqrRateWeight[3],
         kLqrRateWeight[4], kLqrRateWeight[5]},
        {kLqrInputWeight[0], kLqrInputWeight[1], kLqrInputWeight[2], kLqrInputWeight[3], kLqrInputWeight[4],
         kLqrInputWeight[5]},
        // Changed: the gain is designed for the sampled system the controller really is
        // (paper eq. 15), so it stays stabilising however the period changes.
        true,
        // Changed: qddot_des feed-forward, so a moving reference is tracked without the
        // lag eq. 12 leaves (the paper's 0.13 tracking error on the sinusoid).
        true,
        100.0,
        0.005,
        0.02,
        0.020,
        0.10,  // as paper
        kHold.enter_m,
        kHold.enter_rad,
        kHold.enter_m_s,
        kHold.enter_rad_s,
        kHold.leave_m,
        kHold.leave_rad,
    },
    Estimation{
        // Changed: noise matched to the sensors instead of the paper's unit-scale values.
        // Process: unmodelled acceleration as white noise; a small floor keeps P well
        // conditioned. At rest little moves the platform but the legs' own position
        // loops (0.02 m/s^2, 0.005 rad/s^2; 0.02 rad/s^2 gave the step's e_l_final 0.0017
        // against 0.0015): the filter averages the gyro's 1.75 mrad/s noise down instead
        // of passing it on. Moving, the lead screws' friction and
        // backlash shake the platform at 2-10 Hz (on the ODE plant ~8 mrad/s of yaw rate
        // on the sinusoid, with either controller), which the gyro sees and the model
        // does not: 0.5 m/s^2 and 3 rad/s^2 from 20 mm/s of leg speed on (the sinusoid's
        // legs reach 15-25 mm/s; a hold's jitter is ~0.3 mm/s).
        {1e-12, 1e-12, 1e-12, 1e-12, 1e-12, 1e-12, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10, 1e-10},
        {0.02, 0.02, 0.02, 0.005, 0.005, 0.005},
        {0.5, 0.5, 0.5, 3.0, 3.0, 3.0},
        0.020,
        // Legs: 1 LSB (54 um) of ADC noise plus quantisation and the 100 Hz sampling of a
        // leg the fast loop moves: sigma 0.1 mm. With 0.5 mm the filter leaned on the
        // IMU's biased angles (0.35 mrad of pitch error on the ODE plant). A bench whose
        // potentiometers keep their 1 % nonlinearity (docs/hardware.md, up to 2 mm) after the
        // two-point calibration needs 0.5 mm here, or a calibration table.
        0.1e-3 * 0.1e-3,
        // Euler: sigma 0.05 deg plus a bias of up to 0.1 deg (docs/hardware.md): sigma 0.1 deg.
        {3.046e-6, 3.046e-6, 3.046e-6},
        // Rates: sigma 0.1 deg/s; the bias (up to 0.05 deg/s) is learned at init and its
        // remaining uncertainty added by the filter.
        {3.046e-6, 3.046e-6, 3.046e-6},
        // The initial pose comes from forward kinematics of the measured legs: 1 cm and
        // 0.02 rad; the platform starts at rest: 0.05 m/s and 0.1 rad/s.
        {1e-4, 1e-4, 1e-4, 4e-4, 4e-4, 4e-4, 2.5e-3, 2.5e-3, 2.5e-3, 1e-2, 1e-2, 1e-2},
        22.458,
        16.266,
        16.266,
    },
    kActuator,
    kFk,
};

const Profile* find_profile(const char* name) noexcept {
  if (name == nullptr) return nullptr;
  if (std::strcmp(name, kPaper.name) == 0) return &kPaper;
  if (std::strcmp(name, kDefault.name) == 0) return &kDefault;
  return nullptr;
}

}  // namespace stewart::params
