// Motion from the world: the band-limited integration, earthquake records and their fit to
// the stroke, sea states; every plan judged by the firmware's own check.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "motion/earthquake.hpp"
#include "motion/motion_report.hpp"
#include "motion/sea_state.hpp"
#include "motion/washout.hpp"

namespace stewart::motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

double peak_between(const std::vector<double>& v, std::size_t a, std::size_t b) {
  double m = 0;
  for (std::size_t k = a; k < b; ++k) m = std::fmax(m, std::fabs(v[k]));
  return m;
}

// Half the peak-to-peak: an amplitude, whatever slow offset rides on it.
double amplitude_between(const std::vector<double>& v, std::size_t a, std::size_t b) {
  double lo = v[a], hi = v[a];
  for (std::size_t k = a; k < b; ++k) {
    lo = std::fmin(lo, v[k]);
    hi = std::fmax(hi, v[k]);
  }
  return 0.5 * (hi - lo);
}

TEST(BandLimitedMotion, ASineInTheBandPassesWithItsDisplacement) {
  // 2 Hz, 1 m/s^2 for 20 s at 100 Hz, faded in and out over 2 s: inside the band the
  // acceleration passes at the filters' gain, |H| = 1 / (1 + (2/5)^4) = 0.975 and the
  // high-pass at 0.5 Hz (2/0.5)^4 / (1 + ...) = 0.996, and the displacement is a / (2 pi f)^2
  // of it. (A lower corner passes the fades' own slow content, an offset in the window.)
  const double dt = 0.01, f = 2.0;
  std::vector<double> a;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt, edge = std::fmin(t, 20.0 - t);
    a.push_back(std::sin(2 * kPi * f * t) * (edge < 2.0 ? 0.5 - 0.5 * std::cos(kPi * edge / 2.0) : 1.0));
  }
  const Filtered m = band_limited_motion(a, dt, 0.5, 5.0, 1.0);
  ASSERT_EQ(m.accel.size(), a.size() + 200);
  const double gain = 1.0 / (1.0 + std::pow(f / 5.0, 4)) * std::pow(f / 0.5, 4) / (1.0 + std::pow(f / 0.5, 4));
  // Away from the record's ends (where the sine starts and stops abruptly).
  const double d = gain / std::pow(2 * kPi * f, 2), v = gain / (2 * kPi * f);
  EXPECT_NEAR(amplitude_between(m.accel, 600, 1800), gain, 0.01);
  EXPECT_NEAR(amplitude_between(m.displacement, 600, 1800), d, 0.01 * d);
  EXPECT_NEAR(amplitude_between(m.velocity, 600, 1800), v, 0.01 * v);
}

TEST(BandLimitedMotion, ABaselineOffsetAndDriftDoNotDrift) {
  // A record's typical fault: a constant offset and a slow trend. Integrated twice as it is,
  // 0.02 m/s^2 over 20 s is 4 m of travel; below the high-pass it is nothing.
  const double dt = 0.01;
  std::vector<double> a;
  for (int k = 0; k < 2000; ++k) a.push_back(0.02 + 0.001 * k * dt);
  const Filtered m = band_limited_motion(a, dt, 0.2, 5.0, 2.0);
  EXPECT_LT(peak_between(m.displacement, 0, m.displacement.size()), 0.005);
  // And near rest at both ends: what is left is the high-pass's answer to the record's
  // abrupt start and end (a few millimetres, which the stream's rise and descent absorb).
  EXPECT_LT(std::fabs(m.displacement.front()), 3e-3);
  EXPECT_LT(std::fabs(m.displacement.back()), 3e-3);
}

std::string record_text(double pga_g, std::uint64_t seed, double offset_g = 0.0) {
  // A few seconds of shaking: random sines between 1 and 4 Hz under an envelope.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> f(1.0, 4.0), ph(0.0, 2 * kPi);
  double fr[8], p[8];
  for (int i = 0; i < 8; ++i) {
    fr[i] = f(rng);
    p[i] = ph(rng);
  }
  std::vector<double> a;
  double top = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    double v = 0;
    for (int i = 0; i < 8; ++i) v += std::sin(2 * kPi * fr[i] * t + p[i]);
    v *= t < 2 ? t / 2 : std::exp(-0.4 * (t - 2));
    a.push_back(v);
    top = std::fmax(top, std::fabs(v));
  }
  std::ostringstream s;
  s << "# a test record\ntime,ax,ay\n";
  for (int k = 0; k < 1000; ++k) s << k * 0.01 << "," << pga_g * a[k] / top + offset_g << ",0\n";
  return s.str();
}

TEST(AccelRecord, ReadsTheCommonFormAndSaysWhatIsWrong) {
  AccelRecord r;
  std::string error;
  ASSERT_TRUE(parse_accel_record(record_text(0.1, 1), "", true, r, error)) << error;
  EXPECT_NEAR(r.dt_s, 0.01, 1e-12);
  EXPECT_EQ(r.accel_m_s2.size(), 1000u);
  // In g, scaled to m/s^2: the peak is 0.1 g.
  double top = 0;
  for (double v : r.accel_m_s2) top = std::fmax(top, std::fabs(v));
  EXPECT_NEAR(top, 0.980665, 1e-4);
  ASSERT_TRUE(parse_accel_record(record_text(0.1, 1), "ay", false, r, error));
  EXPECT_EQ(r.accel_m_s2[500], 0.0);
  struct Bad {
    std::string text, column, says;
  };
  const std::string rows =
      "0,1\n0.01,1\n0.02,1\n0.03,1\n0.04,1\n0.05,1\n0.06,1\n0.07,1\n0.08,1\n0.09,1\n"
      "0.10,1\n0.11,1\n0.12,1\n0.13,1\n0.14,1\n0.15,1\n";
  const Bad bad[] = {
      {"", "", "no header"},
      {"a,b\n" + rows, "", "no time column"},
      {"t,a\n" + rows, "q", "no column 'q'"},
      {"t,a\n0,1\n0.01,nan\n" + rows, "", "not a finite number"},
      {"t,a\n0,1\n0.01,1,2\n", "", "expected 2 fields"},
      {"t,a\n0,1\n0.01,1\n", "", "fewer than 16 rows"},
      {"t,a\n" + rows + "0.30,1\n", "", "not uniform"},
  };
  for (const Bad& b : bad) {
    AccelRecord out;
    out.dt_s = 5;
    EXPECT_FALSE(parse_accel_record(b.text, b.column, true, out, error)) << b.says;
    EXPECT_NE(error.find(b.says), std::string::npos) << error;
    EXPECT_TRUE(out.accel_m_s2.empty());
  }
}

const params::Profile& profile() { return params::kDefault; }

TEST(EarthquakeFit, AStrongRecordIsFittedAndEveryPointAccepted) {
  AccelRecord r;
  std::string error;
  ASSERT_TRUE(parse_accel_record(record_text(0.4, 2, 0.01), "", true, r, error));
  for (int axis = 0; axis < 3; ++axis) {
    EarthquakeFit fit;
    fit.axis = axis;
    const EarthquakeResult e = fit_earthquake(profile(), r, fit);
    ASSERT_TRUE(e.ok) << axis << ": " << e.error;
    EXPECT_TRUE(e.check.ok());
    EXPECT_LE(e.check.peak_leg_speed_m_s, e.check.leg_speed_limit_m_s);
    // Within the reach along the axis (with its margin), from the centre.
    EXPECT_LE(e.peak_displacement_m, std::fmax(e.reach_plus_m, e.reach_minus_m) + 1e-9);
    // A 0.4 g record on 36 mm/s legs: less acceleration than asked, never more.
    EXPECT_LT(e.peak_done_m_s2, e.peak_asked_m_s2);
    EXPECT_GT(e.peak_done_m_s2, 0.0);
    // The stream starts and ends at home, at rest.
    const model::Vec6 home = model::home_pose(profile().geometry);
    EXPECT_EQ(e.plan.poses.front(), home);
    EXPECT_EQ(e.plan.poses.back(), home);
  }
}

TEST(EarthquakeFit, AWeakRecordIsKeptWhole) {
  // 0.01 g along x fits as it is: the lowest corner, no scale, and in the band (RMS) almost
  // all of the acceleration.
  AccelRecord r;
  std::string error;
  ASSERT_TRUE(parse_accel_record(record_text(0.01, 3), "", true, r, error));
  EarthquakeFit fit;
  const EarthquakeResult e = fit_earthquake(profile(), r, fit);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_DOUBLE_EQ(e.scale, 1.0);
  EXPECT_NEAR(e.highpass_hz, fit.min_highpass_hz, 1e-12);
  EXPECT_GT(e.rms_done_m_s2, 0.9 * e.rms_asked_m_s2);
}

TEST(EarthquakeFit, BadSettingsAreRefused) {
  AccelRecord r;
  std::string error;
  ASSERT_TRUE(parse_accel_record(record_text(0.1, 1), "", true, r, error));
  EarthquakeFit fit;
  fit.axis = 3;
  EXPECT_FALSE(fit_earthquake(profile(), r, fit).ok);
  fit.axis = 0;
  fit.lowpass_hz = 60.0;  // above the record's Nyquist frequency
  EXPECT_NE(fit_earthquake(profile(), r, fit).error.find("too long"), std::string::npos);
  EXPECT_FALSE(fit_earthquake(profile(), AccelRecord{}, EarthquakeFit{}).ok);
}

double spectrum_m0(const SeaState& s) {
  double m0 = 0;
  const double dw = 1e-4;
  for (double w = dw; w < 20.0; w += dw) m0 += wave_spectrum(s, w) * dw;
  return m0;
}

TEST(SeaState, TheSpectraHaveTheirHeightAndPeak) {
  for (const WaveSpectrum kind : {WaveSpectrum::pierson_moskowitz, WaveSpectrum::jonswap}) {
    SeaState s;
    s.spectrum = kind;
    s.significant_height_m = 3.0;
    s.peak_period_s = 9.0;
    // Hs = 4 sqrt(m0): exact for Pierson-Moskowitz; Goda's JONSWAP factor is good to ~2 %.
    EXPECT_NEAR(4.0 * std::sqrt(spectrum_m0(s)), 3.0, kind == WaveSpectrum::jonswap ? 0.06 : 0.003);
    const double wp = 2 * kPi / 9.0;
    EXPECT_GT(wave_spectrum(s, wp), wave_spectrum(s, 0.9 * wp));
    EXPECT_GT(wave_spectrum(s, wp), wave_spectrum(s, 1.1 * wp));
  }
}

TEST(SeaState, TheShipMovesAndThePlatformFollowsWithinItsLimits) {
  SeaState s;
  s.significant_height_m = 0.5;
  s.duration_s = 600.0;
  s.dt_s = 0.05;
  s.ramp_s = 5.0;
  const SeaResult r = sea_motion(profile(), s);
  ASSERT_TRUE(r.ok) << r.error;
  // A long draw's surface has Hs / 4 for its deviation.
  EXPECT_NEAR(r.elevation_std_m, 0.125, 0.0125);
  EXPECT_GT(r.heave_std_m, 0.0);
  EXPECT_GT(r.roll_std_rad, 0.0);
  EXPECT_GT(r.pitch_std_rad, 0.0);
  EXPECT_GT(r.scale, 0.0);
  EXPECT_LE(r.scale, 1.0);
  EXPECT_LE(r.angle_scale, 1.0);
  EXPECT_TRUE(r.check.ok());
  const model::Vec6 home = model::home_pose(profile().geometry);
  EXPECT_EQ(r.plan.poses.front(), home);
  EXPECT_EQ(r.plan.poses.back(), home);
  EXPECT_EQ(r.plan.poses.size(), r.ship.poses.size() + 2 * static_cast<std::size_t>(r.plan.motion_first) + 1);
}

TEST(SeaState, HeadingSharesTheSlopeBetweenRollAndPitch) {
  SeaState s;
  s.significant_height_m = 0.2;
  s.duration_s = 60.0;
  s.heading_deg = 0.0;
  EXPECT_EQ(sea_motion(profile(), s).roll_std_rad, 0.0);
  s.heading_deg = 90.0;
  EXPECT_LT(sea_motion(profile(), s).pitch_std_rad, 1e-12);
}

TEST(SeaState, BadSeasAreRefused) {
  SeaState ok;
  for (int k = 0; k < 8; ++k) {
    SeaState s = ok;
    switch (k) {
      case 0: s.significant_height_m = 0; break;
      case 1: s.peak_period_s = std::nan(""); break;
      case 2: s.gamma = 0.5; break;
      case 3: s.duration_s = 1e5; break;
      case 4: s.waves = 3; break;
      case 5: s.ramp_s = 40; break;
      case 6: s.dt_s = 1.0; break;
      default: s.roll_damping = 0; break;
    }
    const SeaResult r = sea_motion(profile(), s);
    EXPECT_FALSE(r.ok) << k;
    EXPECT_FALSE(r.error.empty()) << k;
    EXPECT_TRUE(r.plan.poses.empty()) << k;
  }
}

// The names every tool takes: each round-trips, and another is refused with the spectrum as it was.
TEST(SeaState, SpectraAreNamedOnce) {
  for (const WaveSpectrum k : {WaveSpectrum::jonswap, WaveSpectrum::pierson_moskowitz}) {
    WaveSpectrum back = k == WaveSpectrum::jonswap ? WaveSpectrum::pierson_moskowitz : WaveSpectrum::jonswap;
    EXPECT_TRUE(parse_spectrum(spectrum_name(k), back));
    EXPECT_EQ(back, k);
  }
  WaveSpectrum kept = WaveSpectrum::pierson_moskowitz;
  for (const char* bad : {"JONSWAP", "", "pm ", "bretschneider"}) {
    EXPECT_FALSE(parse_spectrum(bad, kept)) << bad;
    EXPECT_EQ(kept, WaveSpectrum::pierson_moskowitz);
  }
}

}  // namespace
}  // namespace stewart::motion

namespace stewart::motion {
namespace {

// A vehicle record: `seconds` at 100 Hz of a constant specific force (gravity's added) and
// rates.
VehicleRecord steady(double seconds, double fx, double fy, double wz) {
  VehicleRecord r;
  r.dt_s = 0.01;
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) r.samples.push_back({{fx, fy, 9.81}, {0.0, 0.0, wz}});
  return r;
}

TEST(Washout, ASustainedPushIsATiltAndTheSurgeReturns) {
  // 1 m/s^2 forward for 40 s, at half scale: the surge moves and comes back (the washout),
  // and the tilt settles at the pitch whose gravity is the 0.5 m/s^2 asked: -asin(0.5 / g).
  WashoutParams w;
  const VehicleRecord r = steady(40.0, 1.0, 0.0, 0.0);
  const WashoutResult out = washout(params::kDefault, r, w);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_TRUE(out.check.ok());
  const model::Vec6 centre = out.cues.poses.front();
  const long rest = std::lround(w.rest_s / r.dt_s);
  const model::Vec6& late = out.cues.poses[static_cast<std::size_t>(rest + 3900)];
  EXPECT_NEAR(late(model::idx::kPitch) - centre(model::idx::kPitch), -std::asin(0.5 / 9.81), 1e-3);
  EXPECT_NEAR(late(model::idx::kRoll) - centre(model::idx::kRoll), 0.0, 1e-12);
  EXPECT_LT(std::fabs(late(0) - centre(0)), 1e-3);  // washed out
  double furthest = 0;
  for (const model::Vec6& q : out.cues.poses) furthest = std::fmax(furthest, q(0) - centre(0));
  EXPECT_GT(furthest, 0.005);  // but it did move forward first
  // The tilt's rate stays within its limit.
  EXPECT_LE(out.peak_tilt_rate_deg_s, w.tilt_rate_deg_s + 1e-9);
  // The stream starts and ends at home.
  EXPECT_EQ(out.plan.poses.front(), model::home_pose(params::kDefault.geometry));
  EXPECT_EQ(out.plan.poses.back(), model::home_pose(params::kDefault.geometry));
}

TEST(Washout, ASustainedTurnWashesOutAndASidePushRolls) {
  // 0.2 rad/s of yaw for 40 s: the platform turns and comes back. A leftward force rolls it
  // (gravity along y: asin(fy / g)).
  WashoutParams w;
  const WashoutResult out = washout(params::kDefault, steady(40.0, 0.0, 1.0, 0.2), w);
  ASSERT_TRUE(out.ok) << out.error;
  const model::Vec6 centre = out.cues.poses.front();
  const model::Vec6& late = out.cues.poses[out.cues.poses.size() - 1 - std::lround(w.rest_s / 0.01) - 1];
  double furthest = 0;
  for (const model::Vec6& q : out.cues.poses) furthest = std::fmax(furthest, q(5) - centre(5));
  EXPECT_GT(furthest, 0.02);
  EXPECT_LT(std::fabs(late(5) - centre(5)), 0.1 * furthest);
  EXPECT_NEAR(late(model::idx::kRoll) - centre(model::idx::kRoll), std::asin(0.5 / 9.81), 1e-3);
}

TEST(Washout, ALargeRecordIsScaledToFit) {
  // 8 m/s^2 at full scale cannot be tilted or surged inside this stroke: scaled, and every
  // point accepted.
  WashoutParams w;
  w.scale_translation = 1.0;
  w.tilt_max_deg = 30.0;
  w.tilt_rate_deg_s = 20.0;
  const WashoutResult out = washout(params::kDefault, steady(10.0, 8.0, 0.0, 0.0), w);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_LT(out.scale, 1.0);
  EXPECT_GT(out.scale, 0.0);
  EXPECT_TRUE(out.check.ok());
}

// The table as the HMI and Python get it, and values by name over the defaults: every
// parameter listed at its default, a known one set, an unknown or non-finite one refused
// with the parameters as they were.
TEST(Washout, ParametersByNameFromTheirTable) {
  const nlohmann::ordered_json table = washout_parameters_json();
  ASSERT_EQ(table.size(), static_cast<std::size_t>(kWashoutFieldCount));
  const WashoutParams defaults;
  for (const auto& row : table) {
    const WashoutField* f = find_washout_field(row["name"].get<std::string>());
    ASSERT_NE(f, nullptr) << row.dump();
    EXPECT_EQ(row["default"].get<double>(), defaults.*(f->value));
    EXPECT_EQ(row["option"].get<std::string>(), f->option);
  }
  WashoutParams w;
  std::string error;
  ASSERT_TRUE(washout_from_json({{"tilt_max_deg", 4.0}, {"margin", 0.3}}, w, error)) << error;
  EXPECT_EQ(w.tilt_max_deg, 4.0);
  EXPECT_EQ(w.margin, 0.3);
  EXPECT_EQ(w.tilt_hz, defaults.tilt_hz);
  const std::pair<nlohmann::ordered_json, std::string> bad[] = {
      {{{"tilt", 1.0}}, "no washout parameter 'tilt'"},
      {{{"tilt_hz", 1.0}, {"margin", nullptr}}, "'margin' is not a finite number"},
      {{{"margin", "0.2"}}, "'margin' is not a finite number"},
      {nlohmann::ordered_json::array({1, 2}), "an object"},
  };
  for (const auto& [values, says] : bad) {
    EXPECT_FALSE(washout_from_json(values, w, error)) << values.dump();
    EXPECT_NE(error.find(says), std::string::npos) << error;
    EXPECT_EQ(w.tilt_max_deg, 4.0);
    EXPECT_EQ(w.tilt_hz, defaults.tilt_hz);  // nothing of a refused set is kept
  }
}

TEST(Washout, BadRecordsAndSettingsAreRefused) {
  VehicleRecord r;
  std::string error;
  const std::string header = "t,fx,fy,fz,wx,wy,wz\n";
  std::string rows;
  for (int k = 0; k < 20; ++k) rows += std::to_string(k * 0.01) + ",0,0,9.81,0,0,0\n";
  ASSERT_TRUE(parse_vehicle_record(header + rows, r, error)) << error;
  EXPECT_EQ(r.samples.size(), 20u);
  EXPECT_NEAR(r.dt_s, 0.01, 1e-9);
  const std::pair<std::string, std::string> bad[] = {
      {"", "no header"},
      {"t,fx,fy,fz,wx,wy\n" + rows, "no column wz"},
      {header + "0,0,0,9.81,0,0,x\n" + rows, "not a finite number"},
      {header + "0,0,0\n", "expected 7 fields"},
      {header + "0,0,0,9.81,0,0,0\n", "fewer than 16"},
      {header + rows + "5,0,0,9.81,0,0,0\n", "not uniform"},
  };
  for (const auto& [text, says] : bad) {
    EXPECT_FALSE(parse_vehicle_record(text, r, error)) << says;
    EXPECT_NE(error.find(says), std::string::npos) << error;
    EXPECT_TRUE(r.samples.empty());
  }
  const VehicleRecord ok = steady(2.0, 0, 0, 0);
  for (int k = 0; k < 6; ++k) {
    WashoutParams w;
    switch (k) {
      case 0: w.scale_translation = 1.5; break;
      case 1: w.tilt_hz = 0.0; break;
      case 2: w.translation_washout_hz = 10.0; break;  // above a thirtieth of 100 Hz
      case 3: w.rotation_damping = 0.0; break;
      case 4: w.margin = std::nan(""); break;
      default: w.tilt_accel_deg_s2 = -1.0; break;
    }
    const WashoutResult out = washout(params::kDefault, ok, w);
    EXPECT_FALSE(out.ok) << k;
    EXPECT_NE(out.error.find("washout wants"), std::string::npos) << k;
    EXPECT_TRUE(out.plan.poses.empty()) << k;
  }
}

}  // namespace
}  // namespace stewart::motion
