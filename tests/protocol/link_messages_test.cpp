// Link messages: round trips of every type, exact lengths, and every rejection reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::protocol {
namespace {

std::vector<Command> sample_commands() {
  std::vector<Command> all;
  for (MsgType t : {MsgType::arm, MsgType::disarm, MsgType::hold, MsgType::goto_pose, MsgType::stream_point,
                    MsgType::run_scenario, MsgType::select_controller, MsgType::clear_fault, MsgType::select_estimator,
                    MsgType::param_list, MsgType::param_get, MsgType::param_set, MsgType::param_save,
                    MsgType::param_reset, MsgType::heartbeat, MsgType::calibrate, MsgType::provision_key}) {
    Command c{};
    c.type = t;
    c.seq = static_cast<std::uint16_t>(0xA500 + static_cast<int>(t));
    if (t == MsgType::goto_pose) {
      for (int i = 0; i < 6; ++i) c.pose[i] = 0.1F * static_cast<float>(i) - 0.2F;
      c.duration_ms = 123456;
    }
    if (t == MsgType::stream_point) {
      c.t_ms = 0xDEADBEEF;
      for (int i = 0; i < 6; ++i) {
        c.pose[i] = -1.5F + static_cast<float>(i);
        c.rate[i] = 1e-7F * static_cast<float>(i + 1);
        c.accel[i] = -3.25e4F * static_cast<float>(i);
      }
    }
    if (t == MsgType::run_scenario) c.scenario = 3;
    if (t == MsgType::select_controller) c.controller = 1;
    if (t == MsgType::select_estimator) c.estimator = 1;
    if (t == MsgType::param_list) {
      c.param_first = 0x1234;
      c.param_count = 6;
    }
    if (t == MsgType::param_get || t == MsgType::param_set || t == MsgType::param_reset) c.param_id = 0xBEEF;
    if (t == MsgType::param_set) c.param_value = -1.0 / 3.0;  // every bit of a binary64 travels
    if (t == MsgType::calibrate) c.calibrate_flags = kCalibrateSave;
    if (t == MsgType::provision_key) {
      c.key_id = 0xA7;
      for (int i = 0; i < 32; ++i) c.key[i] = static_cast<std::uint8_t>(0xF0 - i);
      c.salt = 0x0102030405060708ULL;
    }
    all.push_back(c);
  }
  return all;
}

TEST(LinkMessages, EveryCommandRoundTripsBitForBit) {
  for (const Command& c : sample_commands()) {
    std::uint8_t buf[128];
    const std::size_t n = encode_command(c, buf, sizeof buf);
    ASSERT_EQ(n, message_size(c.type)) << to_string(c.type);
    EXPECT_EQ(buf[0], static_cast<std::uint8_t>(c.type));
    EXPECT_EQ(buf[1], kLinkVersion);
    EXPECT_EQ(buf[2] | (buf[3] << 8), c.seq);  // little-endian
    Command d{};
    ASSERT_EQ(decode_command(buf, n, d), LinkDecode::ok);
    EXPECT_EQ(std::memcmp(&c, &d, sizeof c), 0) << to_string(c.type);
    // Too small an output buffer: nothing written.
    EXPECT_EQ(encode_command(c, buf, n - 1), 0U);
  }
}

TEST(LinkMessages, RepliesAndTelemetryRoundTrip) {
  const Reply ack{MsgType::ack, 7, MsgType::arm, 9, NackReason::none, 0xA1B2C3D4U};
  const Reply nack{MsgType::nack, 8, MsgType::goto_pose, 10, NackReason::too_fast, 5};
  for (const Reply& r : {ack, nack}) {
    std::uint8_t buf[16];
    const std::size_t n = encode_reply(r, buf, sizeof buf);
    ASSERT_EQ(n, message_size(r.type));
    Reply d{};
    ASSERT_EQ(decode_reply(buf, n, d), LinkDecode::ok);
    EXPECT_EQ(d.type, r.type);
    EXPECT_EQ(d.seq, r.seq);
    EXPECT_EQ(d.command, r.command);
    EXPECT_EQ(d.command_seq, r.command_seq);
    EXPECT_EQ(d.reason, r.reason);
    EXPECT_EQ(d.session, r.session);
  }
  Telemetry t{};
  t.seq = 65535;
  t.time_ms = 0x01020304;
  t.mode = 3;
  t.controller = 1;
  t.scenario = 2;
  t.faults = 0x1FFFF;
  for (int i = 0; i < 12; ++i) {
    t.estimate[i] = static_cast<float>(i) * 0.5F;
    t.reference[i] = -static_cast<float>(i);
  }
  for (int i = 0; i < 6; ++i) {
    t.legs_m[i] = 0.3F + 0.01F * static_cast<float>(i);
    t.duty_q15[i] = static_cast<std::int16_t>(i % 2 == 0 ? -32768 : 32767);
    t.force_n[i] = std::nanf("");  // carried, bits and all
  }
  for (int i = 0; i < kTelemetryCounters; ++i) t.counters[i] = 0xFFFFFFF0U + static_cast<std::uint32_t>(i);
  t.fast_last_ns = 1;
  t.fast_max_ns = 2;
  t.slow_last_ns = 3;
  t.slow_max_ns = 0xFFFFFFFFU;
  t.cal_phase = 4;
  t.cal_reason = 6;
  t.cal_stopped = 0x2A;
  for (int i = 0; i < 6; ++i) {
    t.cal_result[i] = static_cast<std::uint8_t>(i);
    t.cal_retracted[i] = static_cast<std::uint16_t>(100 + i);
    t.cal_extended[i] = static_cast<std::uint16_t>(0xF000 + i);
  }
  t.session = 0x0BADF00DU;
  std::uint8_t buf[kTelemetrySize];
  ASSERT_EQ(encode_telemetry(t, buf, sizeof buf), kTelemetrySize);
  EXPECT_LE(kTelemetrySize, kLinkMaxPayload);
  Telemetry d{};
  ASSERT_EQ(decode_telemetry(buf, kTelemetrySize, d), LinkDecode::ok);
  EXPECT_EQ(std::memcmp(&t, &d, sizeof t), 0);
}

TEST(LinkMessages, RejectionsSayWhy) {
  std::uint8_t buf[128];
  Command c{};
  c.type = MsgType::goto_pose;
  const std::size_t n = encode_command(c, buf, sizeof buf);
  Command out{};
  out.seq = 77;
  // Every truncation and one extra byte.
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(decode_command(buf, k, out), k < 4 ? LinkDecode::too_short : LinkDecode::bad_length) << k;
  }
  buf[n] = 0;
  EXPECT_EQ(decode_command(buf, n + 1, out), LinkDecode::bad_length);
  EXPECT_EQ(out.seq, 77);  // untouched on failure
  // Versions.
  buf[1] = kLinkVersion + 1;
  EXPECT_EQ(decode_command(buf, n, out), LinkDecode::bad_version);
  buf[1] = kLinkVersion;
  // Every type byte that is not a command.
  for (int t = 0; t < 256; ++t) {
    buf[0] = static_cast<std::uint8_t>(t);
    const bool command = (t >= 0x01 && t <= 0x0B) || (t >= 0x10 && t <= 0x16) || t == 0x20 || t == 0x30 || t == 0x31;
    const std::size_t len = command ? message_size(static_cast<MsgType>(t)) : n;
    const LinkDecode d = decode_command(buf, len, out);
    EXPECT_EQ(d == LinkDecode::ok, command) << t;
    if (!command) {
      EXPECT_EQ(d, LinkDecode::unknown_type) << t;
    }
  }
  // A command is not a reply or telemetry, and the reverse.
  buf[0] = static_cast<std::uint8_t>(MsgType::arm);
  Reply r{};
  EXPECT_EQ(decode_reply(buf, 4, r), LinkDecode::unknown_type);
  Telemetry t{};
  EXPECT_EQ(decode_telemetry(buf, 4, t), LinkDecode::unknown_type);
  EXPECT_EQ(decode_command(nullptr, 10, out), LinkDecode::too_short);
  // Encoders refuse the wrong kind.
  Reply not_reply{MsgType::telemetry, 0, MsgType::arm, 0, NackReason::none, 0};
  EXPECT_EQ(encode_reply(not_reply, buf, sizeof buf), 0U);
  Command not_command{};
  not_command.type = MsgType::ack;
  EXPECT_EQ(encode_command(not_command, buf, sizeof buf), 0U);
}

TEST(LinkMessages, NamesForEveryValue) {
  for (int t = 0; t < 256; ++t) {
    const MsgType m = static_cast<MsgType>(t);
    EXPECT_EQ(std::strcmp(to_string(m), "unknown") != 0, message_size(m) != 0) << t;
  }
  for (int r = 0; r <= static_cast<int>(NackReason::session_unsaved); ++r) {
    EXPECT_STRNE(to_string(static_cast<NackReason>(r)), "unknown") << r;
  }
}

TEST(LinkMessages, ParameterRepliesRoundTripAndFitAFrame) {
  ParamPage p{};
  p.seq = 11;
  p.command_seq = 12;
  p.total = 47;
  p.first = 6;
  p.count = 2;
  for (int k = 0; k < 2; ++k) {
    ParamEntry& e = p.entry[k];
    e.id = static_cast<std::uint16_t>(20 + k);
    e.type = 1;
    e.modes = 0x17;
    e.value = 1.0 / 7.0;
    e.default_value = 20.0;
    e.min = 1e-12;
    e.max = 200.0;
    e.modified = 1;
    std::strcpy(e.name, "position_filter_hz");
    std::strcpy(e.unit, "Hz");
  }
  std::uint8_t buf[kParamPageSize];
  ASSERT_EQ(encode_param_page(p, buf, sizeof buf), kParamPageSize);
  EXPECT_LE(kParamPageSize, kLinkMaxPayload);
  ParamPage q{};
  ASSERT_EQ(decode_param_page(buf, kParamPageSize, q), LinkDecode::ok);
  EXPECT_EQ(std::memcmp(&p, &q, sizeof p), 0);
  EXPECT_EQ(decode_param_page(buf, kParamPageSize - 1, q), LinkDecode::bad_length);
  buf[10] = kParamPageEntries + 1;  // a count beyond the page
  EXPECT_EQ(decode_param_page(buf, kParamPageSize, q), LinkDecode::bad_length);
  p.count = kParamPageEntries + 1;
  EXPECT_EQ(encode_param_page(p, buf, sizeof buf), 0U);

  const ParamValue v{3, 4, 70, 500.0, 0};
  std::uint8_t vb[kParamValueSize];
  ASSERT_EQ(encode_param_value(v, vb, sizeof vb), kParamValueSize);
  ParamValue w{};
  ASSERT_EQ(decode_param_value(vb, kParamValueSize, w), LinkDecode::ok);
  EXPECT_EQ(w.id, 70);
  EXPECT_EQ(w.value, 500.0);
  EXPECT_EQ(w.command_seq, 4);
  vb[1] = 1;  // a version-1 peer
  EXPECT_EQ(decode_param_value(vb, kParamValueSize, w), LinkDecode::bad_version);
}

TEST(LinkMessages, TimingRoundTripsAndIsRefusedWhenMalformed) {
  Timing t{};
  t.seq = 0xBEEF;
  t.time_ms = 0x12345678;
  t.tick_measured = 1;
  t.tick_late.count = 1000;
  t.tick_late.max_ns = 0xFFFFFFFFU;
  t.slow_run.count = 99;
  t.slow_run.max_ns = 4'500'000;
  for (int k = 0; k < kTimingBuckets; ++k) {
    t.tick_late.bucket[k] = static_cast<std::uint32_t>(k * 1000 + 1);
    t.slow_run.bucket[k] = static_cast<std::uint32_t>(0xF0000000U + k);
  }
  std::uint8_t buf[kTimingSize + 1];
  ASSERT_EQ(encode_timing(t, buf, sizeof buf), kTimingSize);
  EXPECT_EQ(encode_timing(t, buf, kTimingSize - 1), 0U);
  EXPECT_EQ(message_size(MsgType::timing), kTimingSize);
  EXPECT_LE(kTimingSize + 2, kLinkMaxPayload);
  Timing u{};
  ASSERT_EQ(decode_timing(buf, kTimingSize, u), LinkDecode::ok);
  EXPECT_EQ(u.seq, t.seq);
  EXPECT_EQ(u.time_ms, t.time_ms);
  EXPECT_EQ(u.tick_measured, 1U);
  EXPECT_EQ(std::memcmp(&u.tick_late, &t.tick_late, sizeof t.tick_late), 0);
  EXPECT_EQ(std::memcmp(&u.slow_run, &t.slow_run, sizeof t.slow_run), 0);
  // Exact length, version, and kind; `out` untouched on a refusal.
  Timing untouched{};
  untouched.seq = 7;
  EXPECT_EQ(decode_timing(buf, kTimingSize - 1, untouched), LinkDecode::bad_length);
  EXPECT_EQ(decode_timing(buf, kTimingSize + 1, untouched), LinkDecode::bad_length);
  EXPECT_EQ(decode_timing(buf, 3, untouched), LinkDecode::too_short);
  Telemetry not_timing{};
  EXPECT_EQ(decode_telemetry(buf, kTimingSize, not_timing), LinkDecode::unknown_type);
  buf[1] = 1;
  EXPECT_EQ(decode_timing(buf, kTimingSize, untouched), LinkDecode::bad_version);
  EXPECT_EQ(untouched.seq, 7U);
}

TEST(LinkMessages, TelemetryThroughFramingSplitAtEveryByte) {
  Telemetry t{};
  t.seq = 3;
  t.time_ms = 1000;
  std::uint8_t payload[kTelemetrySize];
  ASSERT_EQ(encode_telemetry(t, payload, sizeof payload), kTelemetrySize);
  std::uint8_t frame[kLinkMaxFrame];
  const std::size_t len = encode_link_frame(payload, kTelemetrySize, frame, sizeof frame);
  for (std::size_t split = 0; split <= len; ++split) {
    LinkDecoder d;
    int got = 0;
    const auto sink = [&](const std::uint8_t* p, std::size_t n) {
      Telemetry u{};
      ASSERT_EQ(decode_telemetry(p, n, u), LinkDecode::ok);
      EXPECT_EQ(u.time_ms, 1000U);
      ++got;
    };
    d.feed(frame, split, sink);
    d.feed(frame + split, len - split, sink);
    EXPECT_EQ(got, 1) << split;
  }
}

}  // namespace
}  // namespace stewart::protocol
