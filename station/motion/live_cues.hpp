// Vehicle cues live: samples as motion-simulator software sends them over UDP, through the
// washout filter at the platform's slow period, to the pose setpoints an offboard session
// sends (offboard_pose). A file is fitted to the workspace before it is run (washout()); a
// live stream cannot be, so its output is scaled by a fixed share and governed instead:
//   - a pose the firmware's check refuses is drawn towards the motion's centre until it
//     passes (bisection on the share of the offset it keeps);
//   - a step that would drive a leg faster than its speed less the margin is shortened.
// Every setpoint it hands out is therefore one the firmware takes. The session rises from
// where the platform is to the centre, follows the cues, fades them out and descends home,
// each transfer a half-cosine (motion_plan.hpp).
#pragma once

#include <string>
#include <vector>

#include "motion/washout.hpp"
#include "runtime/command_check.hpp"

namespace stewart::motion {

// What a datagram carries, field by field: one sample as text, numbers separated by commas,
// semicolons, blanks or tabs, the form motion-simulator software (FlyPT Mover, SimTools) can
// be set to forward a game's telemetry in; their order, signs and units are the sender's. The format names each
// field: fx fy fz (specific force, x forward, y left, z up), wx wy wz (rates about them), "_"
// for a field to skip, a leading "-" for a sign the other way. fz absent: the vehicle's
// weight alone (its gravity); a rate absent: none.
inline constexpr int kMaxCueFields = 16;
inline constexpr std::size_t kMaxDatagramBytes = 512;
struct CueFormat {
  int fields = 0;
  int input[kMaxCueFields];  // 0..5: fx fy fz wx wy wz; -1 skipped
  double sign[kMaxCueFields];
  bool has[6] = {false, false, false, false, false, false};
  double accel_scale = 1.0;  // to m/s^2: 1, or 9.80665 for g
  double rate_scale = 1.0;   // to rad/s: 1, or pi / 180 for deg/s
};

// `fields` as "fx,fy,fz,wx,wy,wz" (the default), `accel_units` "m/s2" or "g", `rate_units`
// "rad/s" or "deg/s". False with `error` naming what is wrong.
bool parse_cue_format(const std::string& fields, const std::string& accel_units, const std::string& rate_units,
                      CueFormat& out, std::string& error);

// One datagram to a sample. False with `error` (and `out` unchanged) for a datagram longer
// than kMaxDatagramBytes, with a byte that is not printable text, another count of fields, or
// a field that is not a finite number.
bool parse_cue_datagram(const char* data, std::size_t bytes, const CueFormat& f, double gravity_m_s2,
                        VehicleSample& out, std::string& error);

struct LiveSetpoint {
  model::Vec6 pose;      // in {B}, as offboard_pose takes it
  model::Vec6 rate;      // its difference from the last, per second
  model::Vec6 asked;     // what the filter asked before the governor, in {B}
  bool limited = false;  // the governor changed it
};

class LiveCues {
 public:
  enum class Phase { rise, cues, fade, descent, done };
  static constexpr double kFade_s = 2.0;
  // The rise's and the descent's share of the speed the margin leaves, as washout()'s.
  static constexpr double kTransferShare = 0.6;

  // `scale` (0..1] of the filter's output is asked for. ok() is false, with error(), when
  // the parameters fail check_washout at dt_s or the scale is outside.
  LiveCues(const runtime::CommandLimits& l, const model::Vec6& home, const WashoutParams& w, double dt_s, double scale);
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  // Starts the rise from `from` (the platform's pose, inside the workspace).
  void begin(const model::Vec6& from);
  // The next period's setpoint. `sample` is the latest from the vehicle, or nullptr when none
  // is fresh (the vehicle is then taken at rest, and the cues wash out). After done, the
  // last pose again at rest.
  LiveSetpoint step(const VehicleSample* sample);
  // Ends the cues: the fade, then the descent home. Before the cues begin, the rise is cut
  // short into the descent.
  void finish();
  Phase phase() const { return phase_; }
  const model::Vec6& centre() const { return centre_; }
  long limited_steps() const { return limited_; }
  long cue_steps() const { return cue_steps_; }

 private:
  model::Vec6 govern(const model::Vec6& target, bool& limited) const;
  void start_descent();

  runtime::CommandLimits l_;
  model::Vec6 home_, centre_, last_;
  WashoutParams w_;
  double dt_s_, scale_;
  WashoutFilter filter_;
  std::string error_;
  Phase phase_ = Phase::done;
  std::vector<model::Vec6> transfer_;
  std::size_t next_ = 0;
  long fade_step_ = 0, fade_steps_ = 1;
  long limited_ = 0, cue_steps_ = 0;
};

}  // namespace stewart::motion
