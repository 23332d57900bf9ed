// The platform as a lab builds it, as one set of numbers a simulation takes: its payload,
// its pots off the nominal calibration, its sensors' noise, the actuators' backlash and
// friction. stewart_sim's options and the Python environment's randomisation (issue 33)
// both apply them here, so that they are judged alike and mean the same.
#pragma once

#include <string>

#include "model/types.hpp"
#include "sil/sil_run.hpp"

namespace stewart::sim {

struct PlatformOptions {
  double payload_mass_kg = 0.0;  // 0..5; an offset needs a mass
  model::Vec3 payload_offset_m = model::Vec3::Zero();
  // Each pot's largest offset of its retracted code and largest error of its span, drawn per
  // leg from the seed (0, 0: the nominal calibration).
  double pot_offset_codes = 0.0;  // 0..150
  double pot_span_error = 0.0;    // 0..0.2
  double noise_scale = 1.0;       // every sensor's noise and bias bound times this, 0..10
  double backlash_m = -1.0;       // 0..0.005; negative: the plant's own (docs/hardware.md)
  double friction_n = 0.0;        // extra Coulomb friction per actuator, 0..100
};

inline constexpr double kPayloadMassMaxKg = 5.0;
inline constexpr double kPayloadOffsetMaxM = 0.5;
inline constexpr double kPotOffsetMaxCodes = 150.0;
inline constexpr double kPotSpanErrorMax = 0.2;
inline constexpr double kNoiseScaleMax = 10.0;
inline constexpr double kBacklashMaxM = 0.005;
inline constexpr double kFrictionMaxN = 100.0;

// Applies `o` to `c`'s payload, sensors and plant. False, with `error` saying which value
// and its range, and `c` unchanged, if any value is out of range or not finite.
bool apply_platform(const PlatformOptions& o, SilConfig& c, std::string& error);

}  // namespace stewart::sim
