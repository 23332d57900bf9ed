// Whether the platform is near enough home for the calibration to start, as its estimate
// says. The routine (firmware/runtime/calibration_routine.hpp) drives all six legs at once,
// open loop, into their stops; measured on the twin with pots off their nominal calibration
// (hardware.md's spread, the twin's default), starts 80 mm above home (after the step
// scenario) failed or ran away each of the three times tried, the legs stalling mid-stroke
// ("no_travel"), while starts at home passed each time. The tolerance is wide because the
// estimate is made with the very calibration that is to be replaced: a new platform standing
// at home is estimated 22.6 mm and 1 degree from it (the twin's default spread, at boot).
// Both stewartctl's verb and the browser HMI ask this before they send the command.
#pragma once

#include <string>

#include "params/profile.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::station {

inline constexpr double kCalibrationHomeTolerance_m = 0.030;
inline constexpr double kCalibrationHomeTolerance_rad = 0.087;  // 5 degrees

// True when the estimated pose of `t` is within the tolerances of the profile's home pose;
// otherwise false with `why`: how far it is, and what to do.
bool calibration_may_start(const protocol::Telemetry& t, const params::Profile& profile, std::string& why);

}  // namespace stewart::station
