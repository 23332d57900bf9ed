#include "plant/ode_plant.hpp"

#include <ode/ode.h>

#include <cmath>
#include <mutex>

#include "model/rotation.hpp"

namespace stewart::sim {
namespace {

using model::Mat3;
using model::Vec3;
using model::Vec6;

// ODE's global state once per process, its per-thread caches once per thread (soak runs
// plants on several threads).
void ensure_ode() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  // Released when the thread ends (a soak worker), so nothing leaks.
  struct ThreadData {
    ThreadData() { dAllocateODEDataForThread(dAllocateMaskAll); }
    ~ThreadData() { dCleanupODEAllDataForThread(); }
  };
  thread_local ThreadData thread_data;
  (void)thread_data;
}

void to_ode(const Mat3& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0.0;
  }
}

Mat3 from_ode(const dReal* R) {
  Mat3 m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = R[4 * r + c];
  }
  return m;
}

Vec3 vec(const dReal* v) { return Vec3(v[0], v[1], v[2]); }

// A frame whose z axis is n (for the legs' inertia, diagonal in it).
Mat3 frame_along(const Vec3& n) {
  const Vec3 helper = std::fabs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = helper.cross(n).normalized();
  const Vec3 y = n.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = n;
  return R;
}

}  // namespace

Vec3 euler_from_rotation(const Mat3& R) {
  const double pitch = std::asin(std::fmax(-1.0, std::fmin(1.0, -R(2, 0))));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

struct OdePlant::Impl {
  const params::Profile& profile;
  PlantParams pp;
  model::JointGeometry geometry;
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  dBodyID platform = nullptr;
  Vec3 com_offset = Vec3::Zero();  // platform CoM in {P} (payload included)
  // The leg: the one body of a leg, or with two_body_legs its top part (and bottom[] its
  // bottom part, universal[] the base joint, slider[] a slider instead of the PU joint).
  dBodyID leg[6] = {};
  dBodyID bottom[6] = {};
  dJointID universal[6] = {};
  dJointID slider[6] = {};
  dJointID ball[6] = {};
  dJointID screw[6] = {};
  Vec6 force_n = Vec6::Zero();
  bool pure_forces = false;
  // What holds each leg this step. The lead screw is self-locking (docs/hardware.md: 35 N
  // back-drive force): the load never turns it, so a leg moves only when the motor turns
  // the screw, and the motor turns it only once it has crossed the gear train's backlash.
  //   kLocked  the motor is inside the backlash (or undriven): the screw holds the leg still
  //   kDriving the motor drives the leg against its load: the datasheet's force-speed line
  //   kCarried the motor drives the leg the way its load pushes: the screw lets the leg go
  //            only as fast as it turns, the motor's free speed
  //   kJammed  a stalled gearbox (fault injection): no motion whatever the drive
  enum class Hold : std::uint8_t { kLocked, kDriving, kCarried, kJammed };
  Hold hold[6] = {};
  // The motor's side of the backlash, in slider coordinates, and the motor's free speed
  // (the datasheet's no-load speed scaled with the voltage) for the current duty.
  double nut[6] = {};
  double v_free[6] = {};
  double f_stall[6] = {};  // the motor's force at zero speed for the current duty
  std::uint8_t stalled = 0;
  // The motor row is unbounded (solved with the joints, far cheaper for ODE's LCP than a
  // bounded row) while its force is within the bridge's limit, and bounded at that limit
  // from the step after it went past until the load eases. The screw row likewise, at the
  // back-drive force: past it the load does turn the screw, from one 1 ms step late.
  bool limited[6] = {};
  bool slipping[6] = {};
  dJointFeedback feedback[6] = {};
  dJointFeedback screw_feedback[6] = {};
  std::uint32_t limited_steps = 0;
  std::uint64_t rest_steps = 0;
  bool settled = false;  // a step of ODE since the velocities or the forces were last set

  Impl(const params::Profile& p, const PlantParams& plant, const Payload& payload, const Vec6& q)
      : profile(p), pp(plant), geometry(model::make_geometry(p.geometry)) {
    ensure_ode();
    world = dWorldCreate();
    // ODE's default step threading is one object shared by every world of the process;
    // worlds stepped on several threads (soak workers) each need their own.
    threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    dWorldSetGravity(world, 0, 0, -p.mass.gravity_m_s2);
    dWorldSetERP(world, pp.erp);
    dWorldSetCFM(world, pp.cfm);
    dWorldSetQuickStepNumIterations(world, pp.quickstep_iterations);

    const Mat3 R = model::rotation(q.tail<3>());
    const Vec3 origin = q.head<3>();

    // Platform (and payload): ODE wants the body origin at the centre of mass.
    dMass m;
    const double(&I)[3][3] = p.mass.platform_inertia_kg_m2;
    dMassSetParameters(&m, p.mass.platform_mass_kg, 0, 0, 0, I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]);
    const Vec3 cp(p.mass.control_point_m[0], p.mass.control_point_m[1], p.mass.control_point_m[2]);
    dMassTranslate(&m, cp.x(), cp.y(), cp.z());
    if (payload.mass_kg > 0.0) {
      dMass mp;
      dMassSetSphereTotal(&mp, payload.mass_kg, payload.radius_m);
      dMassTranslate(&mp, payload.offset_m.x(), payload.offset_m.y(), payload.offset_m.z());
      dMassAdd(&m, &mp);
    }
    com_offset = Vec3(m.c[0], m.c[1], m.c[2]);
    dMassTranslate(&m, -m.c[0], -m.c[1], -m.c[2]);
    platform = dBodyCreate(world);
    dBodySetMass(platform, &m);
    dMatrix3 Rode;
    to_ode(R, Rode);
    dBodySetRotation(platform, Rode);
    const Vec3 com = origin + R * com_offset;
    dBodySetPosition(platform, com.x(), com.y(), com.z());

    const params::MassProperties& mp = p.mass;
    for (int i = 0; i < 6; ++i) {
      const Vec3 b = geometry.base[i];
      const Vec3 pj = origin + R * geometry.platform[i];
      const double s = (pj - b).norm();
      const Vec3 n = (pj - b) / s;
      const Mat3 Rl = frame_along(n);
      dMatrix3 Rl_ode;
      to_ode(Rl, Rl_ode);

      // The universal joint's axes: across the leg.
      const Vec3 a1 = Vec3::UnitZ().cross(n).normalized();
      const Vec3 a2 = n.cross(a1);
      if (pp.two_body_legs) {
        // Each part: its CoM on the leg axis, its inertia diagonal in the leg frame.
        bottom[i] = leg_body(mp.bottom_mass_kg, mp.bottom_inertia_kg_m2, Rl_ode, b + mp.bottom_com_m * n);
        leg[i] = leg_body(mp.top_mass_kg, mp.top_inertia_kg_m2, Rl_ode, pj - mp.top_com_m * n);
        universal[i] = dJointCreateUniversal(world, nullptr);
        dJointAttach(universal[i], bottom[i], nullptr);
        dJointSetUniversalAnchor(universal[i], b.x(), b.y(), b.z());
        dJointSetUniversalAxis1(universal[i], a1.x(), a1.y(), a1.z());
        dJointSetUniversalAxis2(universal[i], a2.x(), a2.y(), a2.z());
        // body1 = top, so its position grows as the leg extends and a positive force
        // pushes the top part out.
        slider[i] = dJointCreateSlider(world, nullptr);
        dJointAttach(slider[i], leg[i], bottom[i]);
        dJointSetSliderAxis(slider[i], n.x(), n.y(), n.z());
      } else {
        // One body per leg (see the top of ode_plant.hpp): the top part's mass at its CoM,
        // and as its inertia the top part's about that CoM plus the bottom part's about the
        // base joint. The bottom part only turns about the base joint, with the leg's
        // angular velocity, so this is its whole kinetic energy; its weight is a torque
        // (weight_torque).
        const double transverse_kg_m2 =
            mp.top_inertia_kg_m2 + mp.bottom_inertia_kg_m2 + mp.bottom_mass_kg * mp.bottom_com_m * mp.bottom_com_m;
        leg[i] = leg_body(mp.top_mass_kg, transverse_kg_m2, Rl_ode, pj - mp.top_com_m * n);
        // The base joint and the slide in one (prismatic-universal): the universal joint's
        // axes across the leg, the prismatic along it. body1 = the leg, so its position
        // grows as the leg extends and a positive force pushes it out.
        slider[i] = dJointCreatePU(world, nullptr);
        dJointAttach(slider[i], leg[i], nullptr);
        dJointSetPUAnchor(slider[i], b.x(), b.y(), b.z());
        dJointSetPUAxis1(slider[i], a1.x(), a1.y(), a1.z());
        dJointSetPUAxis2(slider[i], a2.x(), a2.y(), a2.z());
        dJointSetPUAxisP(slider[i], n.x(), n.y(), n.z());
      }
      set_slide(i, dParamLoStop, geometry.leg_min_m - s);
      set_slide(i, dParamHiStop, geometry.leg_max_m - s);
      set_slide(i, dParamStopERP, pp.stop_erp);
      set_slide(i, dParamStopCFM, pp.stop_cfm);
      dJointSetFeedback(slider[i], &feedback[i]);

      // The lead screw: a motor row on the leg's slide at the screw's speed (zero while it
      // is locked), up to the back-drive force. Set per step (drive()). Its own joint, not
      // the slide's motor: at an end stop ODE turns a motor into a plain force.
      screw[i] = dJointCreateLMotor(world, nullptr);
      dJointAttach(screw[i], leg[i], bottom[i]);
      dJointSetLMotorNumAxes(screw[i], 1);
      dJointSetLMotorAxis(screw[i], 0, 1, n.x(), n.y(), n.z());
      dJointSetLMotorParam(screw[i], dParamVel, 0.0);
      dJointSetLMotorParam(screw[i], dParamFMax, dInfinity);
      dJointSetFeedback(screw[i], &screw_feedback[i]);

      ball[i] = dJointCreateBall(world, nullptr);
      dJointAttach(ball[i], leg[i], platform);
      dJointSetBallAnchor(ball[i], pj.x(), pj.y(), pj.z());
    }
  }

  dBodyID leg_body(double mass_kg, double transverse_kg_m2, const dMatrix3 R, const Vec3& com) {
    dBodyID body = dBodyCreate(world);
    dMass m;
    dMassSetParameters(&m, mass_kg, 0, 0, 0, transverse_kg_m2, transverse_kg_m2,
                       pp.axial_inertia_fraction * transverse_kg_m2, 0, 0, 0);
    dBodySetMass(body, &m);
    dBodySetRotation(body, R);
    dBodySetPosition(body, com.x(), com.y(), com.z());
    return body;
  }

  // The slide's parameters, position and axis, on either joint.
  void set_slide(int i, int param, double v) {
    if (pp.two_body_legs) {
      dJointSetSliderParam(slider[i], param, v);
    } else {
      dJointSetPUParam(slider[i], param + dParamGroup3, v);
    }
  }
  double get_slide(int i, int param) const {
    return pp.two_body_legs ? dJointGetSliderParam(slider[i], param)
                            : dJointGetPUParam(slider[i], param + dParamGroup3);
  }
  double slide_position(int i) const {
    return pp.two_body_legs ? dJointGetSliderPosition(slider[i]) : dJointGetPUPosition(slider[i]);
  }
  void slide_axis(int i, dVector3 axis) const {
    if (pp.two_body_legs) {
      dJointGetSliderAxis(slider[i], axis);
    } else {
      dJointGetPUAxisP(slider[i], axis);
    }
  }

  ~Impl() {
    dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
    dThreadingFreeImplementation(threading);
    dWorldDestroy(world);  // destroys its bodies and joints
  }

  void set_velocity(const Vec6& nu) {
    settled = false;
    const Vec3 tdot = nu.head<3>();
    const Vec3 w = nu.tail<3>();
    const Mat3 R = from_ode(dBodyGetRotation(platform));
    const Vec3 rc = R * com_offset;
    const Vec3 v_com = tdot + w.cross(rc);
    dBodySetLinearVel(platform, v_com.x(), v_com.y(), v_com.z());
    dBodySetAngularVel(platform, w.x(), w.y(), w.z());
    const Vec3 origin = vec(dBodyGetPosition(platform)) - rc;
    const params::MassProperties& mp = profile.mass;
    for (int i = 0; i < 6; ++i) {
      const Vec3 arm = R * geometry.platform[i];
      const Vec3 pj = origin + arm;
      const Vec3 d = pj - geometry.base[i];
      const double s = d.norm();
      const Vec3 n = d / s;
      const Vec3 vp = tdot + w.cross(arm);
      const double sdot = n.dot(vp);
      const Vec3 wl = n.cross(vp) / s;
      const Vec3 vt = sdot * n + wl.cross((s - mp.top_com_m) * n);
      dBodySetLinearVel(leg[i], vt.x(), vt.y(), vt.z());
      dBodySetAngularVel(leg[i], wl.x(), wl.y(), wl.z());
      if (bottom[i] != nullptr) {
        const Vec3 vb = wl.cross(mp.bottom_com_m * n);
        dBodySetLinearVel(bottom[i], vb.x(), vb.y(), vb.z());
        dBodySetAngularVel(bottom[i], wl.x(), wl.y(), wl.z());
      }
    }
  }

  void set_duties(const Vec6& duty, std::uint8_t stalled_mask) {
    pure_forces = false;
    stalled = stalled_mask;
    const params::Actuator& a = profile.actuator;
    const double stall_n = a.force_constant_n_a * a.supply_v / a.resistance_ohm;  // at rated V
    for (int i = 0; i < 6; ++i) {
      const double d = std::fmax(-1.0, std::fmin(1.0, duty(i)));
      const double volts = d * (a.supply_v - a.bridge_drop_v);
      // The datasheet line (46 mm/s free, 100 N stalled at 12 V) is the actuator's, the
      // screw's friction included; both ends scale with the voltage.
      const double scale = volts / a.supply_v;
      // Extra friction takes its force off both ends of the line: the free speed drops by
      // the slope times it, and a motor weaker than it does not move the leg at all.
      const double lost_m_s = std::fmin(std::fabs(scale) * a.max_speed_m_s, slope() * pp.extra_friction_n);
      v_free[i] = scale * a.max_speed_m_s - std::copysign(lost_m_s, scale);
      f_stall[i] = std::fmax(0.0, std::fabs(scale) * stall_n - pp.extra_friction_n);
    }
  }

  // Closer than this to an end stop at the start of a step, the motor row is bounded.
  static constexpr double kStopMargin_m = 1e-4;
  // A bounded motor row is released once its force falls below this fraction of the limit.
  static constexpr double kLimitRelease = 0.95;

  double bridge_force_n() const { return profile.actuator.force_constant_n_a * pp.bridge_limit_a; }

  // A joint's force on its first body (the leg's top) along an axis, from ODE's feedback of
  // the last step.
  static double along(const dJointFeedback& fb, const dVector3 axis) {
    return fb.f1[0] * axis[0] + fb.f1[1] * axis[1] + fb.f1[2] * axis[2];
  }
  double axial_force(int i) const {
    dVector3 axis;
    slide_axis(i, axis);
    return along(feedback[i], axis);
  }
  double screw_force(int i) const {
    dVector3 axis;
    dJointGetLMotorAxis(screw[i], 0, axis);
    return along(screw_feedback[i], axis);
  }

  // After a step, from the forces of the rows that held each leg: which way the load
  // pushed decides between driving and carrying, and a row past its limit is bounded.
  void update_limits() {
    for (int i = 0; i < 6; ++i) {
      const double k = v_free[i] > 0.0 ? 1.0 : -1.0;  // the way the motor turns the screw
      switch (hold[i]) {
        case Hold::kDriving: {
          const double f = axial_force(i);
          // Pulling the leg back means the load runs ahead of the motor: the screw carries it.
          if (k * f < 0.0) hold[i] = Hold::kCarried;
          limited[i] = limited[i] ? std::fabs(f) > kLimitRelease * bridge_force_n() : std::fabs(f) > bridge_force_n();
          if (limited[i]) ++limited_steps;
          break;
        }
        case Hold::kCarried: {
          const double f = screw_force(i);
          // The screw pushing the leg on means the load now resists: the motor drives it.
          if (k * f > 0.0) hold[i] = Hold::kDriving;
          limited[i] = false;
          break;
        }
        case Hold::kLocked:
        case Hold::kJammed: limited[i] = false; break;
      }
      if (hold[i] == Hold::kLocked || hold[i] == Hold::kCarried) {
        const double f = std::fabs(screw_force(i));
        slipping[i] = slipping[i] ? f > kLimitRelease * profile.actuator.backdrive_force_n
                                  : f > profile.actuator.backdrive_force_n;
      } else {
        slipping[i] = false;
      }
    }
  }

  double slope() const {
    const params::Actuator& a = profile.actuator;
    return a.resistance_ohm / (a.force_constant_n_a * a.back_emf_v_s_m);  // (m/s)/N
  }

  // Per physics step: the motor crosses the backlash at its free speed with the leg locked;
  // at the far side it turns the screw and moves the leg (driving or carrying).
  void drive(double dt) {
    const double h = 0.5 * pp.backlash_m;
    for (int i = 0; i < 6; ++i) {
      const double s = slide_position(i);
      const double lock_n = slipping[i] ? profile.actuator.backdrive_force_n : dInfinity;
      if ((stalled >> i) & 1U) {
        hold[i] = Hold::kJammed;
        set_slide(i, dParamVel, 0.0);
        set_slide(i, dParamFMax, 1e4);
        set_slide(i, dParamCFM, pp.cfm);
        dJointSetLMotorParam(screw[i], dParamFMax, 0.0);
        nut[i] = std::fmax(s - h, std::fmin(s + h, nut[i]));
        continue;
      }
      const double gap = nut[i] - s;  // in [-h, h]: at +h the motor turns the screw outwards
      const bool engaged = (v_free[i] > 0.0 && gap >= h - 1e-12) || (v_free[i] < 0.0 && gap <= -h + 1e-12);
      if (!engaged) {
        hold[i] = Hold::kLocked;
      } else if (hold[i] != Hold::kDriving && hold[i] != Hold::kCarried) {
        hold[i] = Hold::kDriving;  // from the next step's forces on, whichever it is
      }
      switch (hold[i]) {
        case Hold::kDriving: {
          // The force-speed line holds up to what the bridge can deliver (a leg pushed back
          // against its drive draws more than the stall current). At an end stop ODE merges
          // motor and stop into one row and pushes the motor's FMax into the stop as a plain
          // force: there it must be the stall force.
          const double lo = get_slide(i, dParamLoStop);
          const double hi = get_slide(i, dParamHiStop);
          const bool near_stop = s <= lo + kStopMargin_m || s >= hi - kStopMargin_m;
          const double f = near_stop ? f_stall[i] : limited[i] ? bridge_force_n() : dInfinity;
          set_slide(i, dParamVel, v_free[i]);
          set_slide(i, dParamFMax, f);
          set_slide(i, dParamCFM, slope());
          dJointSetLMotorParam(screw[i], dParamFMax, 0.0);
          break;
        }
        case Hold::kCarried:
          set_slide(i, dParamFMax, 0.0);
          dJointSetLMotorParam(screw[i], dParamVel, v_free[i]);
          dJointSetLMotorParam(screw[i], dParamFMax, lock_n);
          break;
        case Hold::kLocked:
        case Hold::kJammed:
          set_slide(i, dParamFMax, 0.0);
          dJointSetLMotorParam(screw[i], dParamVel, 0.0);
          dJointSetLMotorParam(screw[i], dParamFMax, lock_n);
          nut[i] += v_free[i] * dt;
          break;
      }
    }
  }

  // After a step the motor's side stays in contact with a leg it moved, and never passes
  // through it (a load past the back-drive force drags it along).
  void follow_nuts() {
    const double h = 0.5 * pp.backlash_m;
    for (int i = 0; i < 6; ++i) {
      const double s = slide_position(i);
      if (hold[i] == Hold::kDriving || hold[i] == Hold::kCarried) {
        nut[i] = v_free[i] > 0.0 ? s + h : s - h;
      } else {
        nut[i] = std::fmax(s - h, std::fmin(s + h, nut[i]));
      }
    }
  }

  void set_leg_forces(const Vec6& f) {
    settled = false;
    pure_forces = true;
    force_n = f;
    for (int i = 0; i < 6; ++i) {
      set_slide(i, dParamFMax, 0.0);
      dJointSetLMotorParam(screw[i], dParamFMax, 0.0);
    }
  }

  // Every leg held by its screw (locked and not slipping, or jammed) and no body moving:
  // a step that ODE would return unchanged (kPlantParams.rest_speed_m_s).
  bool at_rest() const {
    if (pp.rest_speed_m_s <= 0.0) return false;
    for (int i = 0; i < 6; ++i) {
      if (!(hold[i] == Hold::kLocked || hold[i] == Hold::kJammed) || slipping[i]) return false;
    }
    const auto fast = [&](dBodyID b) {
      const Vec3 v = vec(dBodyGetLinearVel(b));
      const Vec3 w = vec(dBodyGetAngularVel(b));
      return v.squaredNorm() > pp.rest_speed_m_s * pp.rest_speed_m_s ||
             w.squaredNorm() > pp.rest_rate_rad_s * pp.rest_rate_rad_s;
    };
    if (fast(platform)) return false;
    for (int i = 0; i < 6; ++i) {
      if (fast(leg[i]) || (bottom[i] != nullptr && fast(bottom[i]))) return false;
    }
    return true;
  }

  // The bottom part's weight as the torque it puts on the leg about the base joint (its
  // force there goes to the ground).
  void weight_torque() {
    if (pp.two_body_legs) return;  // the bottom parts are bodies, ODE weighs them
    const params::MassProperties& mp = profile.mass;
    dVector3 g;
    dWorldGetGravity(world, g);
    const Vec3 weight = mp.bottom_mass_kg * vec(g);
    for (int i = 0; i < 6; ++i) {
      dVector3 axis;
      slide_axis(i, axis);
      const Vec3 tau = (mp.bottom_com_m * vec(axis)).cross(weight);
      dBodyAddTorque(leg[i], tau.x(), tau.y(), tau.z());
    }
  }

  void step(double dt) {
    if (pure_forces) {
      for (int i = 0; i < 6; ++i) {
        if (pp.two_body_legs) {
          dJointAddSliderForce(slider[i], force_n(i));
          continue;
        }
        // Along the leg at its CoM, on its axis: the reaction on the base goes to the ground.
        dVector3 axis;
        slide_axis(i, axis);
        dBodyAddForce(leg[i], force_n(i) * axis[0], force_n(i) * axis[1], force_n(i) * axis[2]);
      }
    } else {
      drive(dt);
    }
    // Only once a step of ODE has given the screws' forces at rest: a load beyond the
    // back-drive force shows there first (slipping).
    if (!pure_forces && settled && at_rest()) {
      ++rest_steps;
    } else {
      // ODE clears the bodies' forces after its step: given only to a step that runs.
      weight_torque();
      if (pp.quickstep) {
        dWorldQuickStep(world, dt);
      } else {
        dWorldStep(world, dt);
      }
      settled = true;
    }
    if (!pure_forces) {
      follow_nuts();
      update_limits();
    }
  }

  PlantState state() const {
    PlantState st{};
    const Mat3 R = from_ode(dBodyGetRotation(platform));
    const Vec3 rc = R * com_offset;
    const Vec3 origin = vec(dBodyGetPosition(platform)) - rc;
    const Vec3 w = vec(dBodyGetAngularVel(platform));
    const Vec3 tdot = vec(dBodyGetLinearVel(platform)) - w.cross(rc);
    st.q.head<3>() = origin;
    st.q.tail<3>() = euler_from_rotation(R);
    st.nu << tdot, w;
    st.qdot.head<3>() = tdot;
    st.qdot.tail<3>() = model::euler_to_omega_base(st.q.tail<3>()).partialPivLu().solve(w);
    for (int i = 0; i < 6; ++i) {
      const Vec3 arm = R * geometry.platform[i];
      const Vec3 d = origin + arm - geometry.base[i];
      st.legs_m(i) = d.norm();
      st.leg_rate_m_s(i) = d.normalized().dot(tdot + w.cross(arm));
      st.drive_force_n(i) = axial_force(i);
    }
    st.bridge_limited_steps = limited_steps;
    st.rest_steps = rest_steps;
    return st;
  }
};

OdePlant::OdePlant(const params::Profile& p, const PlantParams& pp, const Payload& payload, const Vec6& pose)
    : impl_(new Impl(p, pp, payload, pose)) {}

OdePlant::~OdePlant() { delete impl_; }

void OdePlant::set_velocity(const Vec6& nu) { impl_->set_velocity(nu); }

void OdePlant::set_duties(const Vec6& duty, std::uint8_t stalled_mask) { impl_->set_duties(duty, stalled_mask); }

void OdePlant::set_leg_forces(const Vec6& force_n) { impl_->set_leg_forces(force_n); }

void OdePlant::step(double dt_s) {
  const int n = impl_->pp.substeps > 0 ? impl_->pp.substeps : 1;
  for (int k = 0; k < n; ++k) impl_->step(dt_s / n);
  time_s_ += dt_s;
}

PlantState OdePlant::state() const { return impl_->state(); }

}  // namespace stewart::sim
