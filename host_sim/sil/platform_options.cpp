#include "sil/platform_options.hpp"

#include <cstdio>

namespace stewart::sim {
namespace {

// NaN fails both comparisons, and so its range.
bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }

std::string range_error(const char* what, const char* range, double v) {
  char got[32];
  std::snprintf(got, sizeof got, "%g", v);
  return std::string(what) + " wants " + range + ", got " + got;
}

}  // namespace

bool apply_platform(const PlatformOptions& o, SilConfig& c, std::string& error) {
  if (!within(o.payload_mass_kg, 0.0, kPayloadMassMaxKg)) {
    error = range_error("the payload's mass", "0..5 kg", o.payload_mass_kg);
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (!within(o.payload_offset_m(i), -kPayloadOffsetMaxM, kPayloadOffsetMaxM)) {
      error = range_error("the payload's offset", "|each| <= 0.5 m", o.payload_offset_m(i));
      return false;
    }
  }
  if (o.payload_mass_kg == 0.0 && !o.payload_offset_m.isZero(0.0)) {
    error = "the payload's offset needs a mass";
    return false;
  }
  if (!within(o.pot_offset_codes, 0.0, kPotOffsetMaxCodes)) {
    error = range_error("the pots' offset", "0..150 codes", o.pot_offset_codes);
    return false;
  }
  if (!within(o.pot_span_error, 0.0, kPotSpanErrorMax)) {
    error = range_error("the pots' span error", "0..0.2 of the span", o.pot_span_error);
    return false;
  }
  if (!within(o.noise_scale, 0.0, kNoiseScaleMax)) {
    error = range_error("the noise scale", "0..10", o.noise_scale);
    return false;
  }
  if (!(o.backlash_m < 0.0) && !within(o.backlash_m, 0.0, kBacklashMaxM)) {
    error = range_error("the backlash", "0..0.005 m", o.backlash_m);
    return false;
  }
  if (!within(o.friction_n, 0.0, kFrictionMaxN)) {
    error = range_error("the friction", "0..100 N", o.friction_n);
    return false;
  }
  c.payload.mass_kg = o.payload_mass_kg;
  c.payload.offset_m = o.payload_offset_m;
  c.sensors.pot_offset_max_codes = o.pot_offset_codes;
  c.sensors.pot_span_error_max = o.pot_span_error;
  for (double* v : {&c.sensors.adc_noise_lsb, &c.sensors.euler_noise_deg, &c.sensors.euler_bias_deg,
                    &c.sensors.rate_noise_deg_s, &c.sensors.rate_bias_deg_s}) {
    *v *= o.noise_scale;
  }
  if (o.backlash_m >= 0.0) c.plant.backlash_m = o.backlash_m;
  c.plant.extra_friction_n = o.friction_n;
  return true;
}

}  // namespace stewart::sim
