// Whether the platform is where the calibration may start: at home, as its estimate says.
// The routine (firmware/runtime/calibration_routine.hpp) drives all six legs at once, open
// loop, into their stops; from a pose far from home, with pots off their nominal
// calibration (hardware.md's spread, the twin's default), the real legs are unequal and
// the mechanism binds before the legs reach their stops: measured on the twin, starts
// 80 mm above home (after the step scenario) failed or ran away each of the three times
// tried (legs stalled mid-stroke, "no_travel"); starts within 7 mm of home passed each time. Both stewartctl's verb and the browser HMI ask
// this before they send the command.
#pragma once

#include <string>

#include "params/profile.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::station {

inline constexpr double kCalibrationHomeTolerance_m = 0.010;
inline constexpr double kCalibrationHomeTolerance_rad = 0.035;  // 2 degrees

// True when the estimated pose of `t` is within the tolerances of the profile's home pose;
// otherwise false with `why`: how far it is, and what to do.
bool calibration_may_start(const protocol::Telemetry& t, const params::Profile& profile, std::string& why);

}  // namespace stewart::station
