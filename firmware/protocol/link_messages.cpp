#include "protocol/link_messages.hpp"

#include <initializer_list>

#include "protocol/bytes.hpp"

namespace stewart::protocol {
namespace {

constexpr std::size_t kHeader = kLinkHeaderSize;

void header(ByteWriter& w, MsgType t, std::uint16_t seq) noexcept {
  w.u8(static_cast<std::uint8_t>(t));
  w.u8(kLinkVersion);
  w.u16(seq);
}

bool is_command(MsgType t) noexcept {
  return (t >= MsgType::arm && t <= MsgType::offboard_pose) || (t >= MsgType::param_list && t <= MsgType::calibrate) ||
         t == MsgType::provision_key || t == MsgType::take_control || t == MsgType::release_control;
}

}  // namespace

NackReason nack_for(LinkDecode d) noexcept {
  switch (d) {
    case LinkDecode::unknown_type: return NackReason::unknown_type;
    case LinkDecode::bad_version: return NackReason::bad_version;
    default: return NackReason::bad_length;
  }
}

namespace {

bool is_reply(MsgType t) noexcept { return t == MsgType::ack || t == MsgType::nack; }

// Type, version, then exact length for the kind `want`.
template <class Pred>
LinkDecode check(const std::uint8_t* p, std::size_t n, Pred is_kind) noexcept {
  if (p == nullptr || n < kHeader) return LinkDecode::too_short;
  const MsgType t = static_cast<MsgType>(p[0]);
  if (message_size(t) == 0 || !is_kind(t)) return LinkDecode::unknown_type;
  if (p[1] != kLinkVersion) return LinkDecode::bad_version;
  if (n != message_size(t)) return LinkDecode::bad_length;
  return LinkDecode::ok;
}

void floats(ByteWriter& w, const float* v, int n) noexcept {
  for (int i = 0; i < n; ++i) w.f32(v[i]);
}
void floats(ByteReader& r, float* v, int n) noexcept {
  for (int i = 0; i < n; ++i) v[i] = r.f32();
}

}  // namespace

const char* to_string(MsgType t) noexcept {
  switch (t) {
#define STEWART_MSG_NAME(name, ...) \
  case MsgType::name: return #name;
    STEWART_LINK_COMMANDS(STEWART_MSG_NAME)
    STEWART_LINK_REPORTS(STEWART_MSG_NAME)
#undef STEWART_MSG_NAME
  }
  return "unknown";
}

const char* to_string(NackReason r) noexcept {
  switch (r) {
#define STEWART_NACK_NAME(name, code, meaning) \
  case NackReason::name: return #name;
    STEWART_NACK_REASONS(STEWART_NACK_NAME)
#undef STEWART_NACK_NAME
  }
  return "unknown";
}

const char* to_string(LinkDecode d) noexcept {
  switch (d) {
    case LinkDecode::ok: return "ok";
    case LinkDecode::too_short: return "too_short";
    case LinkDecode::unknown_type: return "unknown_type";
    case LinkDecode::bad_version: return "bad_version";
    case LinkDecode::bad_length: return "bad_length";
  }
  return "unknown";
}

std::size_t message_size(MsgType t) noexcept { return wire_size_of(t); }

std::size_t encode_command(const Command& c, std::uint8_t* out, std::size_t size) noexcept {
  const std::size_t n = message_size(c.type);
  if (out == nullptr || !is_command(c.type) || size < n) return 0;
  ByteWriter w(out);
  header(w, c.type, c.seq);
  switch (c.type) {
    case MsgType::goto_pose:
      floats(w, c.pose, 6);
      w.u32(c.duration_ms);
      break;
    case MsgType::stream_point:
      w.u32(c.t_ms);
      floats(w, c.pose, 6);
      floats(w, c.rate, 6);
      floats(w, c.accel, 6);
      break;
    case MsgType::offboard_legs:
      w.u32(c.frame_ms);
      floats(w, c.legs_m, 6);
      floats(w, c.leg_rate, 6);
      floats(w, c.duty_ff, 6);
      break;
    case MsgType::offboard_pose:
      w.u32(c.frame_ms);
      floats(w, c.pose, 6);
      floats(w, c.rate, 6);
      floats(w, c.force_n, 6);
      break;
    case MsgType::run_scenario: w.u8(c.scenario); break;
    case MsgType::select_controller: w.u8(c.controller); break;
    case MsgType::select_estimator: w.u8(c.estimator); break;
    case MsgType::calibrate: w.u8(c.calibrate_flags); break;
    case MsgType::take_control: w.u8(c.take_over); break;
    case MsgType::provision_key:
      w.u8(c.key_id);
      w.bytes(c.key, sizeof c.key);
      w.u64(c.salt);
      break;
    case MsgType::param_list:
      w.u16(c.param_first);
      w.u8(c.param_count);
      break;
    case MsgType::param_get:
    case MsgType::param_reset: w.u16(c.param_id); break;
    case MsgType::param_set:
      w.u16(c.param_id);
      w.f64(c.param_value);
      break;
    default: break;
  }
  return w.size();
}

std::size_t encode_reply(const Reply& r, std::uint8_t* out, std::size_t size) noexcept {
  const std::size_t n = message_size(r.type);
  if (out == nullptr || !is_reply(r.type) || size < n) return 0;
  ByteWriter w(out);
  header(w, r.type, r.seq);
  w.u8(static_cast<std::uint8_t>(r.command));
  w.u16(r.command_seq);
  if (r.type == MsgType::nack) w.u8(static_cast<std::uint8_t>(r.reason));
  w.u32(r.session);
  return w.size();
}

std::size_t encode_telemetry(const Telemetry& t, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kTelemetrySize) return 0;
  ByteWriter w(out);
  header(w, MsgType::telemetry, t.seq);
  w.u32(t.time_ms);
  w.u8(t.mode);
  w.u8(t.controller);
  w.u8(t.estimator);
  w.u8(t.scenario);
  w.u32(t.faults);
  floats(w, t.estimate, 12);
  floats(w, t.reference, 12);
  floats(w, t.legs_m, 6);
  for (std::int16_t d : t.duty_q15) w.i16(d);
  floats(w, t.force_n, 6);
  for (std::uint32_t c : t.counters) w.u32(c);
  w.u32(t.fast_last_ns);
  w.u32(t.fast_max_ns);
  w.u32(t.slow_last_ns);
  w.u32(t.slow_max_ns);
  w.u8(t.link_flags);
  w.u32(t.link_loss_ms);
  w.u32(t.heartbeat_age_ms);
  w.u8(t.param_load);
  w.u8(t.params_unsaved);
  w.u32(t.param_seq);
  w.u8(t.cal_phase);
  w.u8(t.cal_reason);
  w.u8(t.cal_stopped);
  for (std::uint8_t v : t.cal_result) w.u8(v);
  for (std::uint16_t v : t.cal_retracted) w.u16(v);
  for (std::uint16_t v : t.cal_extended) w.u16(v);
  w.u32(t.session);
  w.u32(t.offboard_frame_ms);
  w.u32(t.offboard_arrival_ms);
  w.u32(t.offboard_latency_ms);
  return w.size();
}

std::size_t encode_param_page(const ParamPage& p, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kParamPageSize || p.count > kParamPageEntries) return 0;
  ByteWriter w(out);
  header(w, MsgType::param_page, p.seq);
  w.u16(p.command_seq);
  w.u16(p.total);
  w.u16(p.first);
  w.u8(p.count);
  for (const ParamEntry& e : p.entry) {
    w.u16(e.id);
    w.u8(e.type);
    w.u8(e.modes);
    w.f64(e.value);
    w.f64(e.default_value);
    w.f64(e.min);
    w.f64(e.max);
    w.u8(e.modified);
    w.bytes(reinterpret_cast<const std::uint8_t*>(e.name), kParamNameField);
    w.bytes(reinterpret_cast<const std::uint8_t*>(e.unit), kParamUnitField);
  }
  return w.size();
}

std::size_t encode_param_value(const ParamValue& v, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kParamValueSize) return 0;
  ByteWriter w(out);
  header(w, MsgType::param_value, v.seq);
  w.u16(v.command_seq);
  w.u16(v.id);
  w.f64(v.value);
  w.u8(v.modified);
  return w.size();
}

std::size_t encode_timing(const Timing& t, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kTimingSize) return 0;
  ByteWriter w(out);
  header(w, MsgType::timing, t.seq);
  w.u32(t.time_ms);
  w.u8(t.tick_measured);
  for (const TimingField* f : {&t.tick_late, &t.slow_run}) {
    w.u32(f->count);
    w.u32(f->max_ns);
    for (std::uint32_t b : f->bucket) w.u32(b);
  }
  return w.size();
}

std::size_t encode_frames(const Frames& f, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kFramesSize) return 0;
  ByteWriter w(out);
  header(w, MsgType::frames, f.seq);
  w.u32(f.time_ms);
  floats(w, f.frames, 15);
  return w.size();
}

LinkDecode decode_command(const std::uint8_t* p, std::size_t n, Command& out) noexcept {
  const LinkDecode d = check(p, n, is_command);
  if (d != LinkDecode::ok) return d;
  ByteReader r(p);
  Command c{};
  c.type = static_cast<MsgType>(r.u8());
  r.u8();
  c.seq = r.u16();
  switch (c.type) {
    case MsgType::goto_pose:
      floats(r, c.pose, 6);
      c.duration_ms = r.u32();
      break;
    case MsgType::stream_point:
      c.t_ms = r.u32();
      floats(r, c.pose, 6);
      floats(r, c.rate, 6);
      floats(r, c.accel, 6);
      break;
    case MsgType::offboard_legs:
      c.frame_ms = r.u32();
      floats(r, c.legs_m, 6);
      floats(r, c.leg_rate, 6);
      floats(r, c.duty_ff, 6);
      break;
    case MsgType::offboard_pose:
      c.frame_ms = r.u32();
      floats(r, c.pose, 6);
      floats(r, c.rate, 6);
      floats(r, c.force_n, 6);
      break;
    case MsgType::run_scenario: c.scenario = r.u8(); break;
    case MsgType::select_controller: c.controller = r.u8(); break;
    case MsgType::select_estimator: c.estimator = r.u8(); break;
    case MsgType::calibrate: c.calibrate_flags = r.u8(); break;
    case MsgType::take_control: c.take_over = r.u8(); break;
    case MsgType::provision_key:
      c.key_id = r.u8();
      r.bytes(c.key, sizeof c.key);
      c.salt = r.u64();
      break;
    case MsgType::param_list:
      c.param_first = r.u16();
      c.param_count = r.u8();
      break;
    case MsgType::param_get:
    case MsgType::param_reset: c.param_id = r.u16(); break;
    case MsgType::param_set:
      c.param_id = r.u16();
      c.param_value = r.f64();
      break;
    default: break;
  }
  out = c;
  return LinkDecode::ok;
}

LinkDecode decode_reply(const std::uint8_t* p, std::size_t n, Reply& out) noexcept {
  const LinkDecode d = check(p, n, is_reply);
  if (d != LinkDecode::ok) return d;
  ByteReader r(p);
  Reply m{};
  m.type = static_cast<MsgType>(r.u8());
  r.u8();
  m.seq = r.u16();
  m.command = static_cast<MsgType>(r.u8());
  m.command_seq = r.u16();
  m.reason = m.type == MsgType::nack ? static_cast<NackReason>(r.u8()) : NackReason::none;
  m.session = r.u32();
  out = m;
  return LinkDecode::ok;
}

LinkDecode decode_telemetry(const std::uint8_t* p, std::size_t n, Telemetry& out) noexcept {
  const LinkDecode d = check(p, n, [](MsgType t) { return t == MsgType::telemetry; });
  if (d != LinkDecode::ok) return d;
  ByteReader r(p + 2);
  Telemetry t{};
  t.seq = r.u16();
  t.time_ms = r.u32();
  t.mode = r.u8();
  t.controller = r.u8();
  t.estimator = r.u8();
  t.scenario = r.u8();
  t.faults = r.u32();
  floats(r, t.estimate, 12);
  floats(r, t.reference, 12);
  floats(r, t.legs_m, 6);
  for (std::int16_t& v : t.duty_q15) v = r.i16();
  floats(r, t.force_n, 6);
  for (std::uint32_t& c : t.counters) c = r.u32();
  t.fast_last_ns = r.u32();
  t.fast_max_ns = r.u32();
  t.slow_last_ns = r.u32();
  t.slow_max_ns = r.u32();
  t.link_flags = r.u8();
  t.link_loss_ms = r.u32();
  t.heartbeat_age_ms = r.u32();
  t.param_load = r.u8();
  t.params_unsaved = r.u8();
  t.param_seq = r.u32();
  t.cal_phase = r.u8();
  t.cal_reason = r.u8();
  t.cal_stopped = r.u8();
  for (std::uint8_t& v : t.cal_result) v = r.u8();
  for (std::uint16_t& v : t.cal_retracted) v = r.u16();
  for (std::uint16_t& v : t.cal_extended) v = r.u16();
  t.session = r.u32();
  t.offboard_frame_ms = r.u32();
  t.offboard_arrival_ms = r.u32();
  t.offboard_latency_ms = r.u32();
  out = t;
  return LinkDecode::ok;
}

LinkDecode decode_param_page(const std::uint8_t* p, std::size_t n, ParamPage& out) noexcept {
  const LinkDecode d = check(p, n, [](MsgType t) { return t == MsgType::param_page; });
  if (d != LinkDecode::ok) return d;
  ByteReader r(p + 2);
  ParamPage g{};
  g.seq = r.u16();
  g.command_seq = r.u16();
  g.total = r.u16();
  g.first = r.u16();
  g.count = r.u8();
  if (g.count > kParamPageEntries) return LinkDecode::bad_length;
  for (ParamEntry& e : g.entry) {
    e.id = r.u16();
    e.type = r.u8();
    e.modes = r.u8();
    e.value = r.f64();
    e.default_value = r.f64();
    e.min = r.f64();
    e.max = r.f64();
    e.modified = r.u8();
    r.bytes(reinterpret_cast<std::uint8_t*>(e.name), kParamNameField);
    r.bytes(reinterpret_cast<std::uint8_t*>(e.unit), kParamUnitField);
  }
  out = g;
  return LinkDecode::ok;
}

LinkDecode decode_param_value(const std::uint8_t* p, std::size_t n, ParamValue& out) noexcept {
  const LinkDecode d = check(p, n, [](MsgType t) { return t == MsgType::param_value; });
  if (d != LinkDecode::ok) return d;
  ByteReader r(p + 2);
  ParamValue v{};
  v.seq = r.u16();
  v.command_seq = r.u16();
  v.id = r.u16();
  v.value = r.f64();
  v.modified = r.u8();
  out = v;
  return LinkDecode::ok;
}

LinkDecode decode_timing(const std::uint8_t* p, std::size_t n, Timing& out) noexcept {
  const LinkDecode d = check(p, n, [](MsgType t) { return t == MsgType::timing; });
  if (d != LinkDecode::ok) return d;
  ByteReader r(p + 2);
  Timing t{};
  t.seq = r.u16();
  t.time_ms = r.u32();
  t.tick_measured = r.u8();
  for (TimingField* f : {&t.tick_late, &t.slow_run}) {
    f->count = r.u32();
    f->max_ns = r.u32();
    for (std::uint32_t& b : f->bucket) b = r.u32();
  }
  out = t;
  return LinkDecode::ok;
}

LinkDecode decode_frames(const std::uint8_t* p, std::size_t n, Frames& out) noexcept {
  const LinkDecode d = check(p, n, [](MsgType t) { return t == MsgType::frames; });
  if (d != LinkDecode::ok) return d;
  ByteReader r(p + 2);
  Frames f{};
  f.seq = r.u16();
  f.time_ms = r.u32();
  floats(r, f.frames, 15);
  out = f;
  return LinkDecode::ok;
}

}  // namespace stewart::protocol
