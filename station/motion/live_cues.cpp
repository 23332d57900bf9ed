#include "motion/live_cues.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "cli/parse_number.hpp"
#include "model/kinematics.hpp"
#include "motion/motion_plan.hpp"

namespace stewart::motion {
namespace {

constexpr const char* kInputs[6] = {"fx", "fy", "fz", "wx", "wy", "wz"};
constexpr double kStandardGravity_m_s2 = 9.80665;
// The governor's bisection towards the centre: 2^-30 of the offset.
constexpr int kBisections = 30;

bool separator(char c) { return c == ',' || c == ';' || c == ' ' || c == '\t'; }

bool inside(const runtime::CommandLimits& l, const model::Vec6& q) { return runtime::explain_pose(l, q).ok(); }

double largest_leg_change_m(const runtime::CommandLimits& l, const model::Vec6& a, const model::Vec6& b) {
  model::Legs la, lb;
  model::inverse_kinematics(l.geometry, a, la);
  model::inverse_kinematics(l.geometry, b, lb);
  return (lb.length_m - la.length_m).cwiseAbs().maxCoeff();
}

}  // namespace

bool parse_cue_format(const std::string& fields, const std::string& accel_units, const std::string& rate_units,
                      CueFormat& out, std::string& error) {
  CueFormat f;
  if (accel_units == "g") {
    f.accel_scale = kStandardGravity_m_s2;
  } else if (accel_units != "m/s2") {
    error = "the acceleration's units are m/s2 or g, not '" + accel_units + "'";
    return false;
  }
  if (rate_units == "deg/s") {
    f.rate_scale = model::kDegToRad;
  } else if (rate_units != "rad/s") {
    error = "the rates' units are rad/s or deg/s, not '" + rate_units + "'";
    return false;
  }
  std::size_t start = 0;
  while (start <= fields.size()) {
    const std::size_t end = std::min(fields.find(',', start), fields.size());
    std::string name = fields.substr(start, end - start);
    start = end + 1;
    if (f.fields == kMaxCueFields) {
      error = "a datagram has at most " + std::to_string(kMaxCueFields) + " fields";
      return false;
    }
    double sign = 1.0;
    if (!name.empty() && name[0] == '-') {
      sign = -1.0;
      name.erase(0, 1);
    }
    int input = -2;
    if (name == "_") input = -1;
    for (int i = 0; i < 6; ++i) {
      if (name == kInputs[i]) input = i;
    }
    if (input == -2) {
      error =
          "a field is one of fx fy fz wx wy wz, '-' before one for the other sign, or _ to skip; not '" + name + "'";
      return false;
    }
    if (input >= 0) {
      if (f.has[input]) {
        error = std::string("the format names ") + kInputs[input] + " twice";
        return false;
      }
      f.has[input] = true;
    }
    f.input[f.fields] = input;
    f.sign[f.fields] = sign;
    ++f.fields;
  }
  if (!(f.has[0] || f.has[1] || f.has[2] || f.has[3] || f.has[4] || f.has[5])) {
    error = "the format names no cue (fx fy fz wx wy wz)";
    return false;
  }
  out = f;
  return true;
}

bool parse_cue_datagram(const char* data, std::size_t bytes, const CueFormat& f, double gravity_m_s2,
                        VehicleSample& out, std::string& error) {
  if (bytes > kMaxDatagramBytes) {
    error = "a datagram of " + std::to_string(bytes) + " bytes, more than " + std::to_string(kMaxDatagramBytes);
    return false;
  }
  for (std::size_t i = 0; i < bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (!(std::isprint(c) != 0 || c == '\t' || c == '\n' || c == '\r')) {
      error = "a datagram with a byte that is not text";
      return false;
    }
  }
  double value[6] = {0.0, 0.0, gravity_m_s2, 0.0, 0.0, 0.0};
  int field = 0;
  std::size_t i = 0;
  // A line ending or blanks at either end are the sender's; the fields are between.
  while (bytes > 0 && (data[bytes - 1] == '\n' || data[bytes - 1] == '\r' || data[bytes - 1] == ' ')) --bytes;
  while (i < bytes && (data[i] == ' ' || data[i] == '\t')) ++i;
  while (i <= bytes) {
    std::size_t end = i;
    while (end < bytes && !separator(data[end])) ++end;
    if (field == f.fields) {
      error = "a datagram of more than the format's " + std::to_string(f.fields) + " fields";
      return false;
    }
    double v = 0.0;
    if (!apps::parse_number(std::string(data + i, end - i), v)) {
      error = "field " + std::to_string(field + 1) + " is not a finite number";
      return false;
    }
    const int input = f.input[field];
    if (input >= 0) value[input] = f.sign[field] * v * (input < 3 ? f.accel_scale : f.rate_scale);
    ++field;
    // Blanks around a comma or semicolon are one separator.
    while (end < bytes && (data[end] == ' ' || data[end] == '\t')) ++end;
    if (end < bytes && (data[end] == ',' || data[end] == ';')) {
      ++end;
      while (end < bytes && (data[end] == ' ' || data[end] == '\t')) ++end;
    }
    if (end >= bytes) break;
    i = end;
  }
  if (field != f.fields) {
    error = "a datagram of " + std::to_string(field) + " fields, the format has " + std::to_string(f.fields);
    return false;
  }
  for (int k = 0; k < 6; ++k) {
    if (!std::isfinite(value[k])) {
      error = "a value out of range once in the units";
      return false;
    }
  }
  out = {{value[0], value[1], value[2]}, {value[3], value[4], value[5]}};
  return true;
}

LiveCues::LiveCues(const runtime::CommandLimits& l, const model::Vec6& home, const WashoutParams& w, double dt_s,
                   double scale)
    : l_(l), home_(home), centre_(motion_centre(l, home)), last_(home), w_(w), dt_s_(dt_s), scale_(scale),
      filter_(w, dt_s), fade_steps_(std::max(1L, std::lround(kFade_s / dt_s))) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 0.1)) {
    error_ = "the period is 0..0.1 s";
  } else if (!check_washout(w, dt_s, error_)) {
    // error_ says why
  } else if (!(std::isfinite(scale) && scale > 0.0 && scale <= 1.0)) {
    error_ = "the live scale is above 0 and at most 1";
  }
}

void LiveCues::begin(const model::Vec6& from) {
  last_ = from;
  filter_ = WashoutFilter(w_, dt_s_);
  transfer_.clear();
  append_transfer(from, centre_, l_, kTransferShare * (1.0 - w_.margin), dt_s_, transfer_);
  next_ = 0;
  limited_ = cue_steps_ = 0;
  phase_ = Phase::rise;
}

void LiveCues::start_descent() {
  transfer_.clear();
  append_transfer(last_, home_, l_, kTransferShare * (1.0 - w_.margin), dt_s_, transfer_);
  transfer_.push_back(home_);
  next_ = 0;
  phase_ = Phase::descent;
}

void LiveCues::finish() {
  if (phase_ == Phase::rise) {
    start_descent();
  } else if (phase_ == Phase::cues) {
    phase_ = Phase::fade;
    fade_step_ = 0;
  }
}

model::Vec6 LiveCues::govern(const model::Vec6& target, bool& limited) const {
  model::Vec6 q = target;
  limited = false;
  if (!inside(l_, q)) {
    // The centre is inside: the largest share of the offset that is.
    limited = true;
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < kBisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      (inside(l_, centre_ + mid * (target - centre_)) ? lo : hi) = mid;
    }
    q = centre_ + lo * (target - centre_);
  }
  const double allowed_m = (1.0 - w_.margin) * l_.max_leg_speed_m_s * dt_s_;
  const double change_m = largest_leg_change_m(l_, last_, q);
  if (change_m > allowed_m) {
    // The legs' lengths are smooth in the pose: a step shortened in proportion, then by a
    // tenth at a time (at most ten) until its largest leg change fits.
    limited = true;
    double share = allowed_m / change_m;
    model::Vec6 shortened = last_ + share * (q - last_);
    for (int k = 0; k < 10 && largest_leg_change_m(l_, last_, shortened) > allowed_m; ++k) {
      share *= 0.9;
      shortened = last_ + share * (q - last_);
    }
    q = largest_leg_change_m(l_, last_, shortened) <= allowed_m ? shortened : last_;
  }
  if (!inside(l_, q)) {
    limited = true;
    q = last_;
  }
  return q;
}

LiveSetpoint LiveCues::step(const VehicleSample* sample) {
  VehicleSample s = at_rest(w_);
  if (sample != nullptr) {
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      finite = finite && std::isfinite(sample->specific_force_m_s2[i]) && std::isfinite(sample->rate_rad_s[i]);
    }
    if (finite) s = *sample;
  }
  model::Vec6 target = last_;
  switch (phase_) {
    case Phase::rise:
    case Phase::descent:
      target = transfer_[next_++];
      if (next_ == transfer_.size()) phase_ = phase_ == Phase::rise ? Phase::cues : Phase::done;
      break;
    case Phase::cues:
      target = centre_ + scale_ * filter_.step(s);
      ++cue_steps_;
      break;
    case Phase::fade: {
      const double weight =
          0.5 + 0.5 * std::cos(model::kPi * static_cast<double>(fade_step_) / static_cast<double>(fade_steps_));
      target = centre_ + weight * scale_ * filter_.step(s);
      break;
    }
    case Phase::done: break;
  }
  LiveSetpoint out;
  out.asked = target;
  out.pose = govern(target, out.limited);
  if (out.limited && (phase_ == Phase::cues || phase_ == Phase::fade)) ++limited_;
  out.rate = (out.pose - last_) / dt_s_;
  last_ = out.pose;
  if (phase_ == Phase::fade && ++fade_step_ > fade_steps_) start_descent();
  return out;
}

}  // namespace stewart::motion
