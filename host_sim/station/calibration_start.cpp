#include "station/calibration_start.hpp"

#include <cmath>
#include <cstdio>

#include "model/geometry.hpp"

namespace stewart::station {

bool calibration_may_start(const protocol::Telemetry& t, const params::Profile& profile, std::string& why) {
  const model::Vec6 home = model::home_pose(profile.geometry);
  double off_m = 0.0, off_rad = 0.0;
  bool finite = true;
  for (int i = 0; i < 6; ++i) {
    const double d = static_cast<double>(t.estimate[i]) - home(i);
    finite = finite && std::isfinite(d);
    if (i < 3) off_m += d * d;
    else off_rad = std::fmax(off_rad, std::fabs(d));
  }
  off_m = std::sqrt(off_m);
  if (finite && off_m <= kCalibrationHomeTolerance_m && off_rad <= kCalibrationHomeTolerance_rad) return true;
  char text[256];
  std::snprintf(text, sizeof text,
                "the platform is %.1f mm and %.1f deg from home (at most %.0f mm and %.0f deg): bring it home first "
                "(goto %.3f %.3f %.3f 0 0 0), or the legs can bind before their stops",
                off_m * 1e3, off_rad * 180.0 / M_PI, kCalibrationHomeTolerance_m * 1e3,
                kCalibrationHomeTolerance_rad * 180.0 / M_PI, home(0), home(1), home(2));
  why = finite ? text : "the platform's pose estimate is not finite";
  return false;
}

}  // namespace stewart::station
