// Vehicle cues live (motion/live_cues.hpp): the datagrams motion-simulator software sends,
// their refusals, and the governor that makes every setpoint one the firmware takes, whatever
// the cues ask.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "model/kinematics.hpp"
#include "motion/live_cues.hpp"
#include "motion/motion_plan.hpp"
#include "params/profile.hpp"

namespace stewart::motion {
namespace {

bool parse(const std::string& text, const CueFormat& f, VehicleSample& out, std::string& error) {
  return parse_cue_datagram(text.data(), text.size(), f, 9.81, out, error);
}

CueFormat format_of(const std::string& fields, const std::string& accel = "m/s2", const std::string& rate = "rad/s") {
  CueFormat f;
  std::string error;
  EXPECT_TRUE(parse_cue_format(fields, accel, rate, f, error)) << error;
  return f;
}

TEST(CueDatagram, TheSendersSeparatorsOrderSignsAndUnits) {
  VehicleSample s{};
  std::string error;
  ASSERT_TRUE(parse("0.5,-1.25,9.8,0.01,0.02,0.03\n", format_of("fx,fy,fz,wx,wy,wz"), s, error)) << error;
  EXPECT_DOUBLE_EQ(s.specific_force_m_s2[1], -1.25);
  EXPECT_DOUBLE_EQ(s.rate_rad_s[2], 0.03);
  // Semicolons and blanks, fields skipped and reversed, in g and deg/s; no fz: the weight.
  ASSERT_TRUE(parse(" 7 ; 0.1  0.2\t90 ", format_of("_,-fx,fy,wz", "g", "deg/s"), s, error)) << error;
  EXPECT_NEAR(s.specific_force_m_s2[0], -0.1 * 9.80665, 1e-12);
  EXPECT_NEAR(s.specific_force_m_s2[1], 0.2 * 9.80665, 1e-12);
  EXPECT_DOUBLE_EQ(s.specific_force_m_s2[2], 9.81);
  EXPECT_NEAR(s.rate_rad_s[2], 3.14159265358979 / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.rate_rad_s[0], 0.0);
}

TEST(CueDatagram, MalformedDatagramsAreRefusedAndChangeNothing) {
  const CueFormat f = format_of("fx,fy,fz,wx,wy,wz");
  const std::pair<std::string, std::string> bad[] = {
      {"", "field 1 is not a finite number"},
      {"1,2,3", "3 fields, the format has 6"},
      {"1,2,3,4,5,6,7", "more than the format's 6"},
      {"1,2,x,4,5,6", "field 3 is not a finite number"},
      {"1,2,nan,4,5,6", "field 3 is not a finite number"},
      {"1,2,inf,4,5,6", "field 3 is not a finite number"},
      {std::string("1,2,3\0,4,5,6", 12), "not text"},
      {"\xff\xfe", "not text"},
      {std::string(600, '1'), "more than 512"},
  };
  for (const auto& [text, says] : bad) {
    VehicleSample s{{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}};
    std::string error;
    EXPECT_FALSE(parse(text, f, s, error)) << says;
    EXPECT_NE(error.find(says), std::string::npos) << error;
    EXPECT_EQ(s.specific_force_m_s2[0], 1.0);
    EXPECT_EQ(s.rate_rad_s[2], 6.0);
  }
  // Values that overflow once in the units.
  VehicleSample s{};
  std::string error;
  EXPECT_FALSE(parse("1e308,0,0", format_of("fx,fy,fz", "g"), s, error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
}

TEST(CueDatagram, BadFormatsAreRefusedInWords) {
  const std::pair<std::string, std::string> bad[] = {
      {"fx,fy,speed", "not 'speed'"}, {"fx,fx", "names fx twice"}, {"_,_", "names no cue"}, {"", "not ''"}};
  for (const auto& [fields, says] : bad) {
    CueFormat f;
    std::string error;
    EXPECT_FALSE(parse_cue_format(fields, "m/s2", "rad/s", f, error)) << fields;
    EXPECT_NE(error.find(says), std::string::npos) << error;
  }
  CueFormat f;
  std::string error;
  EXPECT_FALSE(parse_cue_format("fx", "ft/s2", "rad/s", f, error));
  EXPECT_NE(error.find("m/s2 or g"), std::string::npos);
  EXPECT_FALSE(parse_cue_format("fx", "g", "rpm", f, error));
  EXPECT_NE(error.find("rad/s or deg/s"), std::string::npos);
  std::string many = "fx";
  for (int i = 0; i < kMaxCueFields; ++i) many += ",_";
  EXPECT_FALSE(parse_cue_format(many, "m/s2", "rad/s", f, error));
  EXPECT_NE(error.find("at most 16 fields"), std::string::npos) << error;
}

TEST(WashoutFilter, SampleBySampleIsTheFilesFilter) {
  // The live path steps the same filter the file's washout() runs: its cues, bit for bit.
  WashoutParams w;
  VehicleRecord r;
  r.dt_s = 0.01;
  for (int k = 0; k < 800; ++k) {
    const double t = k * 0.01;
    r.samples.push_back({{2.0 * std::sin(t), 1.0 * (t > 3), 9.81 + 0.5 * std::cos(3 * t)}, {0.0, 0.1, 0.2 * (t > 5)}});
  }
  const WashoutResult batch = washout(params::kDefault, r, w);
  ASSERT_TRUE(batch.ok) << batch.error;
  const runtime::CommandLimits l = runtime::make_command_limits(params::kDefault);
  const model::Vec6 centre = motion_centre(l, model::home_pose(params::kDefault.geometry));
  WashoutFilter f(w, r.dt_s);
  const long rest = std::lround(w.rest_s / r.dt_s);
  for (long k = 0; k < rest; ++k) EXPECT_EQ(batch.cues.poses[static_cast<std::size_t>(k)], centre + f.step(at_rest(w)));
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    ASSERT_EQ(batch.cues.poses[static_cast<std::size_t>(rest) + k], centre + f.step(r.samples[k])) << k;
  }
}

// Every setpoint as the firmware judges an offboard pose: inside the workspace, its rate
// within the legs' speed; and no leg faster than the speed less the margin.
void expect_taken(const runtime::CommandLimits& l, const LiveSetpoint& sp, const model::Vec6& last, double margin,
                  double dt_s, long k) {
  EXPECT_EQ(runtime::check_stream_point(l, sp.pose, sp.rate, model::Vec6::Zero()), protocol::NackReason::none) << k;
  model::Legs a, b;
  model::inverse_kinematics(l.geometry, last, a);
  model::inverse_kinematics(l.geometry, sp.pose, b);
  EXPECT_LE((b.length_m - a.length_m).cwiseAbs().maxCoeff(), (1.0 - margin) * l.max_leg_speed_m_s * dt_s + 1e-12) << k;
}

TEST(LiveCues, WildCuesStillGiveOnlySetpointsTheFirmwareTakes) {
  const runtime::CommandLimits l = runtime::make_command_limits(params::kDefault);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  WashoutParams w;
  w.scale_translation = 1.0;
  w.scale_rotation = 1.0;
  w.tilt_max_deg = 30.0;
  w.tilt_rate_deg_s = 20.0;
  w.tilt_accel_deg_s2 = 100.0;
  LiveCues cues(l, home, w, 0.01, 1.0);
  ASSERT_TRUE(cues.ok()) << cues.error();
  cues.begin(home);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> force(-40.0, 40.0), rate(-4.0, 4.0);
  model::Vec6 last = home;
  long governed_and_moved = 0;
  for (long k = 0; k < 3000; ++k) {
    // A sample in five missing, one in fifty NaN: taken at rest.
    VehicleSample s{{force(rng), force(rng), 9.81 + force(rng)}, {rate(rng), rate(rng), rate(rng)}};
    if (k % 50 == 0) s.rate_rad_s[1] = std::nan("");
    if (k == 2500) cues.finish();
    const LiveSetpoint sp = cues.step(k % 5 == 0 ? nullptr : &s);
    expect_taken(l, sp, last, w.margin, 0.01, k);
    if (sp.limited && sp.pose != last) ++governed_and_moved;
    last = sp.pose;
  }
  EXPECT_GT(cues.limited_steps(), 100);  // the governor did the work
  EXPECT_GT(governed_and_moved, 100);    // and still moved the platform
  EXPECT_EQ(cues.phase(), LiveCues::Phase::descent);
  for (long k = 0; k < 3000 && cues.phase() != LiveCues::Phase::done; ++k) {
    const LiveSetpoint sp = cues.step(nullptr);
    expect_taken(l, sp, last, w.margin, 0.01, k);
    last = sp.pose;
  }
  EXPECT_EQ(cues.phase(), LiveCues::Phase::done);
  EXPECT_EQ(last, home);
}

TEST(LiveCues, RisesToTheCentreWashesOutWithoutInputAndEndsAtHome) {
  const runtime::CommandLimits l = runtime::make_command_limits(params::kDefault);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  WashoutParams w;
  LiveCues cues(l, home, w, 0.01, 0.5);
  ASSERT_TRUE(cues.ok());
  cues.begin(home);
  const VehicleSample push{{1.0, 0.0, 9.81}, {0.0, 0.0, 0.1}};
  model::Vec6 last = home;
  long k = 0;
  for (; cues.phase() == LiveCues::Phase::rise; ++k) last = cues.step(&push).pose;
  EXPECT_GE(k, std::lround(kMinTransfer_s / 0.01));
  EXPECT_LT((last - cues.centre()).norm(), 1e-3);  // the rise's last step, near the centre
  for (int i = 0; i < 300; ++i) last = cues.step(&push).pose;
  EXPECT_LT(last(model::idx::kPitch) - cues.centre()(model::idx::kPitch), -0.005);  // tilted nose up
  // The sender stops: at rest, the cues wash out to the centre.
  for (int i = 0; i < 6000; ++i) last = cues.step(nullptr).pose;
  EXPECT_LT((last - cues.centre()).norm(), 1e-3);
  EXPECT_EQ(cues.limited_steps(), 0);
  cues.finish();
  EXPECT_EQ(cues.phase(), LiveCues::Phase::fade);
  for (int i = 0; i < 5000 && cues.phase() != LiveCues::Phase::done; ++i) last = cues.step(nullptr).pose;
  EXPECT_EQ(cues.phase(), LiveCues::Phase::done);
  EXPECT_EQ(last, home);
  EXPECT_EQ(cues.step(&push).pose, home);  // done: stays
}

TEST(LiveCues, BadSettingsAreRefused) {
  const runtime::CommandLimits l = runtime::make_command_limits(params::kDefault);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  WashoutParams w;
  for (double scale : {0.0, -0.5, 1.5, std::nan("")}) {
    LiveCues c(l, home, w, 0.01, scale);
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.error().find("scale"), std::string::npos);
  }
  w.tilt_hz = 10.0;  // above a thirtieth of 100 Hz
  EXPECT_FALSE(LiveCues(l, home, w, 0.01, 0.5).ok());
  EXPECT_FALSE(LiveCues(l, home, WashoutParams{}, 0.0, 0.5).ok());
}

}  // namespace
}  // namespace stewart::motion
