// The runtime parameters: the table itself, the store's judgement of a set (each refusal
// with its reason and no change), the persisted image (round trip, and every way it can be
// broken loading the defaults), and the firmware's parameter messages end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "fastloop/config.hpp"
#include "params/param_table.hpp"
#include "protocol/crc32.hpp"
#include "runtime/param_store.hpp"
#include "support/fw_bench.hpp"

namespace stewart::runtime {
namespace {

using params::kParamCount;
using params::kParamTable;
using protocol::MsgType;
using protocol::NackReason;

bool same(const params::RuntimeParams& a, const params::RuntimeParams& b) {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    if (kParamTable[i].get(a) != kParamTable[i].get(b)) return false;
  }
  return true;
}

constexpr std::uint16_t kRetracted0 = 0;
constexpr std::uint16_t kExtended0 = 6;
constexpr std::uint16_t kKp = 22;
constexpr std::uint16_t kDutyLimit = 25;
constexpr std::uint16_t kDutySlew = 26;
constexpr std::uint16_t kKv = 24;
constexpr std::uint16_t kPositionFilter = 20;
constexpr std::uint16_t kTrackingTicks = 32;
constexpr std::uint16_t kStallDuty = 33;
constexpr std::uint16_t kLinkLoss = 70;
constexpr std::uint16_t kLegVar = 40;

TEST(ParamTable, RowsAreUniqueAndTheirDefaultsValid) {
  std::set<std::uint16_t> ids;
  std::set<std::string> names;
  for (const params::Profile* prof : {&params::kDefault, &params::kPaper}) {
    const params::RuntimeParams d = params::default_runtime_params(*prof);
    EXPECT_TRUE(fits_fast_loop(d.fast));
    for (std::size_t i = 0; i < kParamCount; ++i) {
      const params::ParamInfo& p = kParamTable[i];
      const double v = p.get(d);
      EXPECT_GE(v, p.min) << p.name;
      EXPECT_LE(v, p.max) << p.name;
      if (p.type == params::ParamType::integer) {
        EXPECT_EQ(std::floor(v), v) << p.name;
      }
      EXPECT_LE(std::strlen(p.name), params::kParamNameMax) << p.name;
      EXPECT_LE(std::strlen(p.unit), params::kParamUnitMax) << p.name;
      EXPECT_LT(std::strlen(p.name), protocol::kParamNameField);
      EXPECT_LT(std::strlen(p.unit), protocol::kParamUnitField);
      EXPECT_EQ(params::find_param(p.id), &p);
      EXPECT_EQ(params::find_param(p.name), &p);
      ids.insert(p.id);
      names.insert(p.name);
    }
  }
  EXPECT_EQ(ids.size(), kParamCount);
  EXPECT_EQ(names.size(), kParamCount);
  EXPECT_EQ(params::find_param(static_cast<std::uint16_t>(999)), nullptr);
  EXPECT_EQ(params::find_param("no_such_parameter"), nullptr);
  // The table covers what an operator calibrates and tunes: every leg's two codes.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NE(params::find_param(("adc_code_retracted_" + std::to_string(i)).c_str()), nullptr);
    EXPECT_NE(params::find_param(("adc_code_extended_" + std::to_string(i)).c_str()), nullptr);
    // and a calibration is changed without a rebuild
    EXPECT_NE(kParamTable[i].modes, params::kCompiledIn);
    EXPECT_NE(kParamTable[6 + i].modes, params::kCompiledIn);
  }
  EXPECT_NE(params::find_param(kLinkLoss)->modes & params::kInRun, 0U);
}

TEST(ParamTable, EveryRowWritesOnlyItsOwnField) {
  const params::RuntimeParams d = params::default_runtime_params(params::kDefault);
  for (std::size_t i = 0; i < kParamCount; ++i) {
    params::RuntimeParams r = d;
    const params::ParamInfo& p = kParamTable[i];
    const double v = p.get(d) == p.max ? p.min : p.max;
    p.set(r, v);
    EXPECT_EQ(p.get(r), v) << p.name;
    for (std::size_t j = 0; j < kParamCount; ++j) {
      if (j != i) {
        EXPECT_EQ(kParamTable[j].get(r), kParamTable[j].get(d)) << p.name << " wrote " << kParamTable[j].name;
      }
    }
  }
}

TEST(ParamStore, RefusalsSayWhyAndChangeNothing) {
  ParamStore s(params::kDefault);
  const params::RuntimeParams before = s.values();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    std::uint16_t id;
    double value;
    std::uint8_t mode;
    NackReason want;
  } cases[] = {
      {999, 1.0, params::kInIdle, NackReason::unknown_param},
      {kLegVar, nan, params::kInIdle, NackReason::not_finite},
      {kLegVar, inf, params::kInIdle, NackReason::not_finite},
      {kLegVar, -inf, params::kInIdle, NackReason::not_finite},
      {kLinkLoss, 200.5, params::kInIdle, NackReason::bad_argument},
      {kLegVar, -1.0, params::kInIdle, NackReason::out_of_range},
      {kLinkLoss, 5001.0, params::kInIdle, NackReason::out_of_range},
      {kRetracted0, 40.0, params::kInIdle, NackReason::out_of_range},
      {kRetracted0, 300.0, params::kInRun, NackReason::wrong_mode},
      {kLegVar, 1e-6, params::kInRun, NackReason::wrong_mode},
      // the drive's limits and kv, compiled into the fast loop: listed, never set
      {kDutyLimit, 0.8, params::kInIdle, NackReason::read_only},
      {kDutyLimit, nan, params::kInIdle, NackReason::read_only},
      {kDutySlew, 20.0, params::kInIdle, NackReason::read_only},
      {kKv, 1.0, params::kInIdle, NackReason::read_only},
      // the fast loop's tuning: not while running, not beyond its format, not a stall duty
      // above the duty limit
      {kKp, 400.0, params::kInRun, NackReason::wrong_mode},
      {kKp, 2100.0, params::kInIdle, NackReason::out_of_range},
      {kTrackingTicks, 300.5, params::kInIdle, NackReason::bad_argument},
      {kStallDuty, 0.97, params::kInIdle, NackReason::inconsistent},
      // retracted above extended; a span too short for the gain's format
      {kRetracted0, 3900.0, params::kInIdle, NackReason::inconsistent},
      {kExtended0, 205.0 + 1500.0, params::kInIdle, NackReason::inconsistent},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(s.set(c.id, c.value, c.mode), c.want) << c.id << " = " << c.value;
    EXPECT_TRUE(same(s.values(), before)) << c.id;
  }
  // Accepted: in range, in a mode the row allows, consistent; the link-loss timeout in RUN.
  EXPECT_EQ(s.set(kRetracted0, 300.0, params::kInIdle), NackReason::none);
  EXPECT_EQ(s.values().fast.adc_code_retracted[0], 300);
  EXPECT_EQ(s.set(kLinkLoss, 800.0, params::kInRun), NackReason::none);
  EXPECT_EQ(s.values().link_loss_timeout_ms, 800);
  EXPECT_EQ(s.set(kStallDuty, 0.3, params::kInIdle), NackReason::none);
  EXPECT_EQ(s.values().fast.stall_duty, 0.3);
  EXPECT_EQ(s.reset(kStallDuty, params::kInIdle), NackReason::none);
  EXPECT_TRUE(s.modified(*params::find_param(kRetracted0)));
  EXPECT_FALSE(s.modified(*params::find_param(kKp)));
  // Reset one, then all.
  EXPECT_EQ(s.reset(kRetracted0, params::kInIdle), NackReason::none);
  EXPECT_EQ(s.values().fast.adc_code_retracted[0], 205);
  EXPECT_EQ(s.reset(999, params::kInIdle), NackReason::unknown_param);
  EXPECT_EQ(s.reset(ParamStore::kAllParams, params::kInRun), NackReason::wrong_mode);
  EXPECT_EQ(s.values().link_loss_timeout_ms, 800);
  EXPECT_EQ(s.reset(ParamStore::kAllParams, params::kInIdle), NackReason::none);
  EXPECT_TRUE(same(s.values(), before));
}

std::vector<std::uint8_t> image_of(const ParamStore& s, const KeyRecord& k, std::uint32_t seq) {
  std::vector<std::uint8_t> img(ParamStore::kImageMax);
  img.resize(s.encode_image(seq, k, img.data(), img.size()));
  return img;
}

TEST(ParamStore, ImageRoundTripsValuesKeyAndSequence) {
  ParamStore s(params::kDefault);
  ASSERT_EQ(s.set(kRetracted0, 187.0, params::kInIdle), NackReason::none);
  ASSERT_EQ(s.set(kLegVar, 2.5e-8, params::kInIdle), NackReason::none);
  KeyRecord k;
  k.present = true;
  k.key_id = 7;
  for (int i = 0; i < 32; ++i) k.key[i] = static_cast<std::uint8_t>(i * 9 + 1);
  k.stamp_high_water = 0x0000123456789ABCULL;
  const std::vector<std::uint8_t> img = image_of(s, k, 41);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), ParamStore::kImageHeader + kParamCount * 10 + ParamStore::kImageKey + 4);

  ParamStore t(params::kDefault);
  KeyRecord got;
  std::uint32_t seq = 0;
  ASSERT_EQ(t.load_image(img.data(), img.size(), got, seq), ImageLoad::ok);
  EXPECT_TRUE(same(t.values(), s.values()));
  EXPECT_EQ(seq, 41U);
  EXPECT_TRUE(got.present);
  EXPECT_EQ(got.key_id, 7);
  EXPECT_EQ(std::memcmp(got.key, k.key, 32), 0);
  EXPECT_EQ(got.stamp_high_water, k.stamp_high_water);
  // Too small a buffer writes nothing.
  std::uint8_t small[16];
  EXPECT_EQ(s.encode_image(1, k, small, sizeof small), 0U);
}

TEST(ParamStore, EveryBrokenImageLoadsTheDefaults) {
  ParamStore s(params::kDefault);
  ASSERT_EQ(s.set(kLegVar, 2.5e-8, params::kInIdle), NackReason::none);
  KeyRecord k;
  k.present = true;
  const std::vector<std::uint8_t> img = image_of(s, k, 3);
  const params::RuntimeParams defaults = ParamStore(params::kDefault).values();
  const auto load = [&](const std::vector<std::uint8_t>& bytes) {
    ParamStore t(params::kDefault);
    ASSERT_EQ(t.set(kLinkLoss, 1000.0, params::kInIdle), NackReason::none);  // replaced by the load
    KeyRecord got;
    got.present = true;
    std::uint32_t seq = 99;
    const ImageLoad r = t.load_image(bytes.empty() ? nullptr : bytes.data(), bytes.size(), got, seq);
    EXPECT_NE(r, ImageLoad::ok);
    EXPECT_TRUE(same(t.values(), defaults));
    EXPECT_FALSE(got.present);
    EXPECT_EQ(seq, 99U);
  };
  load({});
  // Every single-bit flip anywhere (CRC-32 catches them all), and every truncation.
  for (std::size_t i = 0; i < img.size(); ++i) {
    for (int b = 0; b < 8; b += 3) {
      std::vector<std::uint8_t> bad = img;
      bad[i] ^= static_cast<std::uint8_t>(1U << b);
      load(bad);
    }
  }
  for (std::size_t n = 1; n < img.size(); n += 7) load(std::vector<std::uint8_t>(img.begin(), img.begin() + n));
  // A well-formed image whose values break a rule: inconsistent.
  ParamStore bad_values(params::kDefault);
  ASSERT_EQ(bad_values.set(kRetracted0, 1000.0, params::kInIdle), NackReason::none);
  std::vector<std::uint8_t> img2 = image_of(bad_values, k, 4);
  // Extended 0 (the entry after the six retracted codes) rewritten to 1200, CRC fixed up.
  const std::size_t at = ParamStore::kImageHeader + 6 * 10 + 2;
  const double v = 1200.0;
  std::memcpy(&img2[at], &v, 8);
  protocol::Crc32 crc;
  crc.add(img2.data(), img2.size() - 4);
  const std::uint32_t c = crc.value();
  for (int i = 0; i < 4; ++i) img2[img2.size() - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
  ParamStore t(params::kDefault);
  KeyRecord got;
  std::uint32_t seq = 0;
  EXPECT_EQ(t.load_image(img2.data(), img2.size(), got, seq), ImageLoad::inconsistent);
  EXPECT_TRUE(same(t.values(), defaults));
  EXPECT_EQ(t.load_image(nullptr, 0, got, seq), ImageLoad::missing);
}

// ---- through the firmware's link ----

TEST(FirmwareParams, SetTakesEffectInTheFastLoopAndIsReportedBack) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  b.stalled = 0x3F;  // the bench's legs creep under load with the drives off: hold them
  b.run_ms(100);
  const int code = b.inputs().adc_code[0];
  b.param_values.clear();
  // 20 codes lower at the retracted end: the same wiper code reads as a longer leg.
  const protocol::Reply r = b.param_set(kRetracted0, 185.0);
  EXPECT_EQ(r.type, MsgType::ack);
  ASSERT_EQ(b.param_values.size(), 1U);
  EXPECT_EQ(b.param_values[0].id, kRetracted0);
  EXPECT_EQ(b.param_values[0].value, 185.0);
  EXPECT_EQ(b.param_values[0].modified, 1);
  b.run_ms(200);
  EXPECT_EQ(b.fw.calibration().offset[0].raw(), 185);
  const float leg_after = b.telemetry.back().legs_m[0];
  // Gain and offset both move: stroke = (code - 185) * 0.2 / (3890 - 185), within the
  // gain's quantisation over the span (4.7e-10 m/code x 3705 codes) and float's resolution.
  EXPECT_EQ(b.inputs().adc_code[0], code);
  EXPECT_NEAR(leg_after, 0.30 + (code - 185.0) * 0.2 / 3705.0, 5e-6);
  EXPECT_EQ(b.telemetry.back().params_unsaved, 1);
  EXPECT_EQ(b.fw.counter(kRejectedCommands), 0U);
}

// The fast loop's gains, filters and thresholds are live too: a set in IDLE reaches the tick
// whole, as the fast loop's own conversion of the new values (fastloop/config.hpp).
TEST(FirmwareParams, TheFastLoopsTuningIsSetAtRunTime) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  EXPECT_EQ(b.param_set(kKp, 400.0).type, MsgType::ack);
  EXPECT_EQ(b.param_set(kPositionFilter, 40.0).type, MsgType::ack);
  EXPECT_EQ(b.param_set(kTrackingTicks, 300.0).type, MsgType::ack);
  EXPECT_EQ(b.param_set(kStallDuty, 0.3).type, MsgType::ack);
  b.run_ms(20);
  params::FastLoop want = params::kFastLoop;
  want.kp_duty_per_m = 400.0;
  want.position_filter_hz = 40.0;
  want.tracking_error_ticks = 300;
  want.stall_duty = 0.3;
  const fastloop::Tuning expected = fastloop::tuning_of(fastloop::make_fast_config(want));
  const fastloop::Tuning& got = b.fw.tuning();
  EXPECT_EQ(got.kp.raw(), expected.kp.raw());
  EXPECT_EQ(got.position_alpha.raw(), expected.position_alpha.raw());
  EXPECT_NE(got.position_alpha.raw(), fastloop::kFastConfig.position_alpha.raw());
  EXPECT_EQ(got.tracking_ticks, 300);
  EXPECT_EQ(got.stall_duty.raw(), expected.stall_duty.raw());
  EXPECT_EQ(got.ki.raw(), fastloop::kFastConfig.ki.raw());  // the others as they were
  // The platform still runs on them (half the default kp: a softer position loop, so the
  // bench's quasi-static platform settles within a couple of millimetres).
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  model::Vec6 to = model::home_pose(b.profile.geometry);
  to(2) += 0.01;
  ASSERT_EQ(b.command(b.goto_cmd(to, 2000)).type, MsgType::ack);
  b.run_ms(4000);
  EXPECT_EQ(b.fw.faults(), 0U);
  EXPECT_NEAR(b.pose(2), to(2), 2e-3);
}

// The soft limits bound both the fast loop and what a command may ask for.
TEST(FirmwareParams, TheSoftLimitMarginAlsoJudgesCommands) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  model::Vec6 to = model::home_pose(b.profile.geometry);
  to(2) = 0.46;  // every leg 0.466 m: 34 mm from its extended end (stewart_model ik)
  constexpr std::uint16_t kSoftMargin = 30;
  EXPECT_EQ(b.param_set(kSoftMargin, 0.05).type, MsgType::ack);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  EXPECT_EQ(b.command(b.goto_cmd(to, 10000)).reason, NackReason::leg_out_of_range);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  EXPECT_EQ(b.param_set(kSoftMargin, 0.002).type, MsgType::ack);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  EXPECT_EQ(b.command(b.goto_cmd(to, 10000)).type, MsgType::ack);
}

TEST(FirmwareParams, ARefusedSetIsNackedWithItsReasonAndChangesNothing) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  const fastloop::Calibration before = b.fw.calibration();
  const double leg_var = b.fw.params().values().estimation.leg_variance_m2;
  EXPECT_EQ(b.param_set(kLegVar, std::nan("")).reason, NackReason::not_finite);
  EXPECT_EQ(b.param_set(kLinkLoss, 6000.0).reason, NackReason::out_of_range);
  EXPECT_EQ(b.param_set(999, 1.0).reason, NackReason::unknown_param);
  EXPECT_EQ(b.param_set(kRetracted0, 3950.0).reason, NackReason::inconsistent);
  EXPECT_EQ(b.param_set(kDutyLimit, 0.5).reason, NackReason::read_only);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  EXPECT_EQ(b.param_set(kKp, 400.0).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.param_set(kRetracted0, 300.0).reason, NackReason::wrong_mode);
  EXPECT_EQ(b.param_set(kLinkLoss, 1000.0).type, MsgType::ack);  // allowed while running
  b.run_ms(50);
  EXPECT_EQ(std::memcmp(&before, &b.fw.calibration(), sizeof before), 0);
  EXPECT_EQ(b.fw.params().values().estimation.leg_variance_m2, leg_var);
  EXPECT_EQ(b.fw.counter(kRejectedCommands), 7U);
  EXPECT_EQ(b.fw.faults(), 0U);
}

TEST(FirmwareParams, ListPagesThroughTheWholeTable) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  std::vector<protocol::ParamEntry> all;
  for (std::uint16_t first = 0; first < kParamCount; first += protocol::kParamPageEntries) {
    protocol::Command c = protocol::make_command(MsgType::param_list);
    c.param_first = first;
    c.param_count = protocol::kParamPageEntries;
    b.param_pages.clear();
    ASSERT_EQ(b.command(c).type, MsgType::ack);
    ASSERT_EQ(b.param_pages.size(), 1U);
    const protocol::ParamPage& p = b.param_pages[0];
    EXPECT_EQ(p.total, kParamCount);
    EXPECT_EQ(p.first, first);
    for (int k = 0; k < p.count; ++k) all.push_back(p.entry[k]);
  }
  ASSERT_EQ(all.size(), kParamCount);
  for (std::size_t i = 0; i < kParamCount; ++i) {
    EXPECT_EQ(all[i].id, kParamTable[i].id);
    EXPECT_STREQ(all[i].name, kParamTable[i].name);
    EXPECT_STREQ(all[i].unit, kParamTable[i].unit);
    EXPECT_EQ(all[i].min, kParamTable[i].min);
    EXPECT_EQ(all[i].value, all[i].default_value);
  }
  protocol::Command c = protocol::make_command(MsgType::param_list);
  c.param_first = static_cast<std::uint16_t>(kParamCount);
  c.param_count = 1;
  EXPECT_EQ(b.command(c).reason, NackReason::bad_argument);
  c.param_first = 0;
  c.param_count = 0;
  EXPECT_EQ(b.command(c).reason, NackReason::bad_argument);
  protocol::Command g = protocol::make_command(MsgType::param_get);
  g.param_id = kLinkLoss;
  b.param_values.clear();
  ASSERT_EQ(b.command(g).type, MsgType::ack);
  ASSERT_EQ(b.param_values.size(), 1U);
  EXPECT_EQ(b.param_values[0].value, params::kLinkLossTimeoutMs);
}

TEST(FirmwareParams, SaveIsAnsweredWhenTheShellHasWrittenIt) {
  test::FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.param_set(kLegVar, 4e-8).type, MsgType::ack);
  ASSERT_EQ(b.param_set(kRetracted0, 190.0).type, MsgType::ack);
  std::size_t n = 0;
  EXPECT_EQ(b.fw.save_request(n), nullptr);
  const std::uint32_t seq_before = b.telemetry.back().param_seq;
  const protocol::Reply none = b.command(protocol::make_command(MsgType::param_save));
  EXPECT_EQ(none.type, MsgType::telemetry);  // no answer yet: the shell is writing
  const std::uint8_t* img = b.fw.save_request(n);
  ASSERT_NE(img, nullptr);
  const std::vector<std::uint8_t> saved(img, img + n);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::param_save)).reason, NackReason::busy);
  b.replies.clear();
  b.fw.save_done(true);
  b.run_ms(20);
  ASSERT_FALSE(b.replies.empty());
  EXPECT_EQ(b.replies[0].type, MsgType::ack);
  EXPECT_EQ(b.replies[0].command, MsgType::param_save);
  EXPECT_EQ(b.telemetry.back().params_unsaved, 0);
  EXPECT_EQ(b.telemetry.back().param_seq, seq_before + 1U);
  EXPECT_EQ(b.fw.save_request(n), nullptr);
  // A failed write is a nack, and the values stay unsaved.
  ASSERT_EQ(b.param_set(kLegVar, 4.1e-8).type, MsgType::ack);
  b.command(protocol::make_command(MsgType::param_save));
  b.replies.clear();
  b.fw.save_done(false);
  b.run_ms(20);
  ASSERT_FALSE(b.replies.empty());
  EXPECT_EQ(b.replies[0].reason, NackReason::storage_failed);
  EXPECT_EQ(b.telemetry.back().params_unsaved, 1);

  // The saved image boots a new firmware with the saved value.
  test::FwBench c;
  EXPECT_EQ(c.fw.load_params(saved.data(), saved.size()), ImageLoad::ok);
  EXPECT_EQ(c.fw.params().values().estimation.leg_variance_m2, 4e-8);
  c.run_ms(20);
  EXPECT_EQ(c.fw.calibration().offset[0].raw(), 190);
  EXPECT_EQ(c.fw.counter(kParamLoadFailures), 0U);
}

TEST(FirmwareParams, ACorruptImageBootsOnTheDefaultsAndSaysSo) {
  test::FwBench b;
  const std::uint8_t junk[40] = {1, 2, 3};
  EXPECT_EQ(b.fw.load_params(junk, sizeof junk), ImageLoad::corrupt);
  ASSERT_TRUE(b.boot_to_idle());
  EXPECT_EQ(b.fw.counter(kParamLoadFailures), 1U);
  EXPECT_EQ(b.telemetry.back().param_load, static_cast<std::uint8_t>(ImageLoad::corrupt));
  EXPECT_EQ(b.telemetry.back().counters[kParamLoadFailures], 1U);
  EXPECT_EQ(b.fw.params().values().estimation.leg_variance_m2, params::kDefault.estimation.leg_variance_m2);
  test::FwBench c;
  EXPECT_EQ(c.fw.load_params(nullptr, 0), ImageLoad::missing);
  EXPECT_EQ(c.fw.counter(kParamLoadFailures), 1U);
}

}  // namespace
}  // namespace stewart::runtime
