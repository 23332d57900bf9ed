// Motion from the world, as a trajectory the platform is streamed: the poses a motion source
// asks for at a fixed step, the firmware's own check of every one of them, and the file
// `stewartctl stream` and `stewart_sim --trajectory` take. The sources (earthquake records,
// sea states) fit their motion into the workspace first; this is what they share.
#pragma once

#include <string>
#include <vector>

#include "model/types.hpp"
#include "runtime/command_check.hpp"

namespace stewart::motion {

struct MotionPlan {
  double dt_s = 0.0;               // the step between poses
  std::vector<model::Vec6> poses;  // in {B}, as goto takes them
  long motion_first = 0;           // the first row of the motion itself, after a rise to it
};

// Every pose as the firmware checks a streamed point: inside the workspace, and its rate (a
// central difference) within every leg's speed, with `margin` of the speed kept spare (0.2:
// up to 80 % of it). The first point refused, or ok with index -1.
struct PlanCheck {
  runtime::PoseFinding finding;
  long index = -1;
  double peak_leg_speed_m_s = 0.0;  // over the whole plan
  double leg_speed_limit_m_s = 0.0;
  bool ok() const { return finding.ok(); }
};
PlanCheck check_plan(const runtime::CommandLimits& l, const MotionPlan& plan, double speed_margin = 0.2);

// The pose a motion source moves about: home raised to the middle of the platform's vertical
// reach, where a motion has the most room either way (home itself sits near the bottom of the
// stroke).
model::Vec6 motion_centre(const runtime::CommandLimits& l, const model::Vec6& home);

// The plan as it is streamed from home, where a platform is armed: a rise from home to the
// motion's first pose and a descent from its last back, each a half-cosine no faster than
// `speed_share` of the legs' speed (and at least kMinTransfer_s).
inline constexpr double kMinTransfer_s = 2.0;
MotionPlan from_home_and_back(const MotionPlan& motion, const model::Vec6& home, const runtime::CommandLimits& l,
                              double speed_share);

// From a to b along a half-cosine, its fastest leg at `speed_share` of the legs' speed (and at
// least kMinTransfer_s), over whole steps of dt_s, appended to `out`; b itself excluded.
void append_transfer(const model::Vec6& a, const model::Vec6& b, const runtime::CommandLimits& l, double speed_share,
                     double dt_s, std::vector<model::Vec6>& out);

// The trajectory file's text (t,x,y,z,roll,pitch,yaw), and the file. False with `error` set
// when it cannot be written.
std::string trajectory_text(const MotionPlan& plan);
bool write_trajectory(const MotionPlan& plan, const std::string& path, std::string& error);

// A uniformly sampled signal through the frequency domain, zero phase: the acceleration the
// platform is asked for after a high-pass at `highpass_hz` and a low-pass at `lowpass_hz`
// (each the square of a second-order Butterworth's magnitude: a fourth-order slope, no phase),
// and the velocity and displacement that integrate it with no drift (nothing below the
// high-pass survives). `pad_s` of rest is added at both ends, which the outputs include.
struct Filtered {
  std::vector<double> accel, velocity, displacement;
};
Filtered band_limited_motion(const std::vector<double>& accel, double dt_s, double highpass_hz, double lowpass_hz,
                             double pad_s);

}  // namespace stewart::motion
