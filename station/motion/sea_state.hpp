// A ship's heave, roll and pitch in a sea state, for wave-compensation and ocean-testing
// work: a wave spectrum (Pierson-Moskowitz, or JONSWAP with its peak enhancement) given by
// the significant wave height and the peak period, drawn as a sum of waves with random
// phases from a seed, and the ship's linear response to it.
//
// The response is the textbook one, kept small on purpose. Heave follows the surface
// elevation, and roll and pitch its slope (k a for a wave of amplitude a and number
// k = w^2 / g), shared by the heading. Each goes through a second-order response at the
// ship's natural period with its damping ratio (unity below resonance, a peak at it, rolling
// off above). A ship's real RAOs come from its hull; these parameters stand in for them.
//
// The motion is then scaled to fit the workspace with a margin, by the firmware's check of
// every point (bisection on the scales). Heave and the angles are scaled apart: a real sea's
// heave is metres, far more than a bench platform's stroke, while its roll and pitch of a
// few degrees often fit as they are. Both scales are reported.
#pragma once

#include <cstdint>
#include <string>

#include "motion/motion_plan.hpp"
#include "params/profile.hpp"

namespace stewart::motion {

enum class WaveSpectrum { pierson_moskowitz, jonswap };

// "jonswap" or "pm", as every tool takes and reports a spectrum. False for another name,
// `out` unchanged. Inline: request parsers use it without linking the sea's code.
inline const char* spectrum_name(WaveSpectrum s) { return s == WaveSpectrum::jonswap ? "jonswap" : "pm"; }
inline bool parse_spectrum(const std::string& name, WaveSpectrum& out) {
  for (const WaveSpectrum s : {WaveSpectrum::jonswap, WaveSpectrum::pierson_moskowitz}) {
    if (name == spectrum_name(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

struct SeaState {
  WaveSpectrum spectrum = WaveSpectrum::jonswap;
  double significant_height_m = 2.0;  // Hs = 4 sqrt(m0)
  double peak_period_s = 8.0;         // Tp
  double gamma = 3.3;                 // JONSWAP's peak enhancement
  double heading_deg = 45.0;          // 0: head seas (all pitch), 90: beam seas (all roll)
  double heave_period_s = 6.0, heave_damping = 0.3;
  double roll_period_s = 10.0, roll_damping = 0.08;
  double pitch_period_s = 6.0, pitch_damping = 0.3;
  int waves = 200;  // components, spaced over 0.3 to 4 times the peak frequency
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  double dt_s = 0.02;
  double margin = 0.2;  // of the workspace (the scale's) and the leg speed kept spare
  double ramp_s = 5.0;  // the motion fades in and out over this, from and to home
};

// A sea `duration_s` long, its fades in and out ramp_s or a quarter of a shorter sea.
void set_duration(SeaState& s, double duration_s);

// S(w) in m^2 s/rad at w (rad/s).
double wave_spectrum(const SeaState& s, double w_rad_s);

struct SeaResult {
  bool ok = false;
  std::string error;
  double scale = 1.0;        // applied to the ship's heave to fit
  double angle_scale = 1.0;  // applied to its roll and pitch
  double heave_std_m = 0.0;  // the ship's, before scaling
  double roll_std_rad = 0.0, pitch_std_rad = 0.0;
  double elevation_std_m = 0.0;  // the sea surface's: Hs / 4 for a long enough draw
  MotionPlan ship;               // unscaled, about the centre (motion_centre): what was asked
  MotionPlan plan;               // scaled, from home up to the centre and back: what is streamed
  PlanCheck check;
};

SeaResult sea_motion(const params::Profile& p, const SeaState& s);

}  // namespace stewart::motion
