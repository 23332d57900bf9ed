// The messages carried by link frames (link_frame.hpp), host <-> firmware. Every payload
// starts with
//   type u8 | version u8 | seq u16
// then a body fixed by the type, little-endian, floats as IEEE-754 binary32. The sender
// numbers its messages with seq; a reply echoes the command's type and seq. The types, their
// bodies and the nack reasons are declared once, in link_layout.hpp; docs/protocol.md's
// tables are generated from it.
//
// Decoding checks type, version and exact length, and nothing else: the values of a
// well-formed command are judged by the runtime (runtime/command_check.hpp), which answers
// with a nack and its reason.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_layout.hpp"
#include "protocol/link_wire.hpp"

namespace stewart::protocol {

// Version 2 added signed commands (every command carries the trailer of signed_command.hpp
// after its body), the heartbeat, the parameter messages (0x10-0x14, 0x93, 0x94) and the
// telemetry's parameter and link fields, the calibrate command and the telemetry's
// calibration fields, and local key provisioning. Version 3 put the platform's boot session
// into every signature (signed_command.hpp) and every reply, and a salt into provision_key,
// so that nothing signed in one boot is obeyed in another. A message of another version is
// refused (bad_version). Version 5 added offboard control (offboard_legs, offboard_pose, the
// nacks late and too_strong, telemetry's offboard fields and the offboard_stops counter).
// Version 6 added the user's frames (the frames report; model/frames.hpp).
inline constexpr std::uint8_t kLinkVersion = 6;

// Commands (host -> firmware) below 0x80, reports (firmware -> host) from 0x80.
enum class MsgType : std::uint8_t {
#define STEWART_MSG_ENUM(name, code, ...) name = code,
  STEWART_LINK_COMMANDS(STEWART_MSG_ENUM) STEWART_LINK_REPORTS(STEWART_MSG_ENUM)
#undef STEWART_MSG_ENUM
};

const char* to_string(MsgType t) noexcept;

// pending is never sent: inside the firmware, a command whose answer comes later (param_save).
enum class NackReason : std::uint8_t {
#define STEWART_NACK_ENUM(name, code, meaning) name = code,
  STEWART_NACK_REASONS(STEWART_NACK_ENUM)
#undef STEWART_NACK_ENUM
};

const char* to_string(NackReason r) noexcept;
// What a reason means, in words (the table's): for the station's programs and the docs.
// Inline, so that the firmware's image, which never says it, holds none of the words.
inline const char* meaning(NackReason r) noexcept {
  switch (r) {
#define STEWART_NACK_MEANING(name, code, words) \
  case NackReason::name: return words;
    STEWART_NACK_REASONS(STEWART_NACK_MEANING)
#undef STEWART_NACK_MEANING
  }
  return "an unknown reason";
}

// offboard: the host's own controller commands the legs (offboard_legs, offboard_pose).
enum class ScenarioId : std::uint8_t { hold = 0, step = 1, sine = 2, sine_paper = 3, stream = 4, offboard = 5 };

struct Command {
  MsgType type;
  std::uint16_t seq;
  // goto_pose: pose and duration_ms. stream_point: t_ms (since the stream started), pose,
  // rate, accel (Euler-rate derivatives). run_scenario: scenario. select_controller:
  // controller. select_estimator: estimator. offboard_legs: frame_ms, legs_m, leg_rate,
  // duty_ff. offboard_pose: frame_ms, pose, rate, force_n. Unused fields are zero.
  float pose[6];
  float rate[6];
  float accel[6];
  std::uint32_t frame_ms;
  float legs_m[6];
  float leg_rate[6];
  float duty_ff[6];
  float force_n[6];
  std::uint32_t duration_ms;
  std::uint32_t t_ms;
  std::uint8_t scenario;
  std::uint8_t controller;
  std::uint8_t estimator;
  // param_get, param_set, param_reset: id. param_set: value. param_list: first, count.
  std::uint16_t param_id;
  double param_value;
  std::uint16_t param_first;
  std::uint8_t param_count;
  // calibrate: kCalibrateSave, or 0 to apply a passed calibration without saving it.
  std::uint8_t calibrate_flags;
  // take_control: 1 to take control from the program that has it.
  std::uint8_t take_over;
  // provision_key: the key's id, its 32 bytes, and a random salt of the provisioner's
  // (every boot session derives from it: signed_command.hpp).
  std::uint8_t key_id;
  std::uint8_t key[32];
  std::uint64_t salt;
};

inline constexpr std::uint8_t kCalibrateSave = 1U << 0;

// A command of type t with every other field zero, for a sender to fill in.
inline Command make_command(MsgType t) noexcept {
  Command c{};
  c.type = t;
  return c;
}

struct Reply {
  MsgType type;       // ack or nack
  std::uint16_t seq;  // this message's own number
  MsgType command;    // what it answers
  std::uint16_t command_seq;
  NackReason reason;  // none for an ack
  // The platform's boot session (signed_command.hpp; 0 without a key), which a host's
  // signer signs its next commands for.
  std::uint32_t session;
};

inline constexpr int kTelemetryCounters = 21;

struct Telemetry {
  std::uint16_t seq;
  std::uint32_t time_ms;    // since boot (tick count)
  std::uint8_t mode;        // runtime::Mode
  std::uint8_t controller;  // ControllerId
  std::uint8_t estimator;   // EstimatorId
  std::uint8_t scenario;    // ScenarioId
  std::uint32_t faults;     // runtime::FaultBit flags
  float estimate[12];       // xi_hat: pose (m, rad) and Euler rates
  float reference[12];      // xi_des
  float legs_m[6];          // measured (filtered) leg lengths
  std::int16_t duty_q15[6];
  float force_n[6];                            // commanded leg forces (0 for the kinematic baseline)
  std::uint32_t counters[kTelemetryCounters];  // runtime::Counter order
  std::uint32_t fast_last_ns, fast_max_ns, slow_last_ns, slow_max_ns;
  std::uint8_t link_flags;         // kLinkFlag* below
  std::uint32_t link_loss_ms;      // when the last link-loss stop began (time_ms; 0: never)
  std::uint32_t heartbeat_age_ms;  // since the last valid heartbeat; 0xFFFFFFFF: none yet
  std::uint8_t param_load;         // runtime::ImageLoad of the image read at boot
  std::uint8_t params_unsaved;     // 1: a value changed since the last save (or load)
  std::uint32_t param_seq;         // sequence number of the image last loaded or saved
  // The last calibration since boot (runtime/calibration_routine.hpp): CalPhase, CalReason,
  // bit i = leg i found its stop in the current direction, CalLegResult per leg, and the
  // codes measured at each end (0: not yet).
  std::uint8_t cal_phase;
  std::uint8_t cal_reason;
  std::uint8_t cal_stopped;
  std::uint8_t cal_result[6];
  std::uint16_t cal_retracted[6];
  std::uint16_t cal_extended[6];
  // This boot's session (signed_command.hpp; 0 without a key): what a host signs for.
  std::uint32_t session;
  // Offboard control: the frame_ms of the setpoint last applied (0: none since arming), and
  // the ticks from that frame to the one at which it arrived, and at which the fast loop
  // took it (the round trip).
  std::uint32_t offboard_frame_ms;
  std::uint32_t offboard_arrival_ms;  // of those ticks, until the setpoint arrived
  std::uint32_t offboard_latency_ms;
  // Not on the wire: the user's frames of the latest frames report (below), which the
  // station's LinkSession copies into every frame it hands out (zero, the defaults, until one
  // came). They go at 10 Hz in their own message, never with timing: 60 bytes more in every
  // telemetry frame would cost the slow step 2,600 instructions it does not have (make pil).
  float frames[15];  // model::kFrameValues
};

// The user's frames (model/frames.hpp): the work frame in {B}, the tool frame in {P} (each
// x y z m, roll pitch yaw rad), the pivot in {P}.
struct Frames {
  std::uint16_t seq;
  std::uint32_t time_ms;
  float frames[15];  // model::kFrameValues
};

inline constexpr std::uint8_t kLinkFlagKey = 1U << 0;            // a signing key is provisioned
inline constexpr std::uint8_t kLinkFlagInsecure = 1U << 1;       // started --insecure: unsigned accepted
inline constexpr std::uint8_t kLinkFlagStopping = 1U << 2;       // the link-loss stop is under way
inline constexpr std::uint8_t kLinkFlagSessionStored = 1U << 3;  // this boot's session is stored: commands are taken

// The timing message: the board's tick lateness (how long after its deadline the tick
// thread woke) and the slow step's run time since boot, as histograms on the buckets of
// runtime/timing_histogram.hpp (a 1-2-5 series of microseconds).
inline constexpr int kTimingBuckets = 16;

struct TimingField {
  std::uint32_t count;  // samples since boot
  std::uint32_t max_ns;
  std::uint32_t bucket[kTimingBuckets];
};

struct Timing {
  std::uint16_t seq;
  std::uint32_t time_ms;       // since boot (tick count)
  std::uint8_t tick_measured;  // 1: this board measures its tick's lateness (else tick_late is 0)
  TimingField tick_late;
  TimingField slow_run;
};

inline constexpr int kParamPageEntries = 6;
inline constexpr std::size_t kParamNameField = 32;  // NUL-padded
inline constexpr std::size_t kParamUnitField = 12;

struct ParamEntry {
  std::uint16_t id;
  std::uint8_t type;   // params::ParamType
  std::uint8_t modes;  // params::kIn* bits
  double value, default_value, min, max;
  std::uint8_t modified;  // value != default
  char name[kParamNameField];
  char unit[kParamUnitField];
};

struct ParamPage {
  std::uint16_t seq;
  std::uint16_t command_seq;
  std::uint16_t total;  // rows in the table
  std::uint16_t first;  // index of entry[0]
  std::uint8_t count;   // valid entries (the rest are zero)
  ParamEntry entry[kParamPageEntries];
};

struct ParamValue {
  std::uint16_t seq;
  std::uint16_t command_seq;
  std::uint16_t id;
  double value;
  std::uint8_t modified;
};

enum class LinkDecode { ok, too_short, unknown_type, bad_version, bad_length };
const char* to_string(LinkDecode d) noexcept;

inline constexpr std::size_t kLinkHeaderSize = 4;  // type, version, seq

}  // namespace stewart::protocol

// The struct fields, on the wire as their field lists (link_layout.hpp).
namespace stewart::protocol::wire {

// A struct S that travels as its field list LIST (link_wire.hpp's Fields<S>).
#define STEWART_WIRE_STRUCT(S, LIST)                      \
  template <>                                             \
  struct Fields<S> {                                      \
    static constexpr std::size_t size() noexcept {        \
      const S* msg = nullptr;                             \
      (void)msg;                                          \
      return 0 LIST(STEWART_WIRE_SIZE);                   \
    }                                                     \
    static void put(ByteWriter& w, const S& v) noexcept { \
      const S* msg = &v;                                  \
      LIST(STEWART_WIRE_PUT)                              \
    }                                                     \
    static void get(ByteReader& r, S& v) noexcept {       \
      S* msg = &v;                                        \
      LIST(STEWART_WIRE_GET)                              \
    }                                                     \
  };

STEWART_WIRE_STRUCT(ParamEntry, STEWART_FIELDS_PARAM_ENTRY)
STEWART_WIRE_STRUCT(TimingField, STEWART_FIELDS_TIMING_FIELD)
#undef STEWART_WIRE_STRUCT

}  // namespace stewart::protocol::wire

namespace stewart::protocol {

// The size of a message of this type from its body (link_layout.hpp), or 0 for an unknown
// type; message_size is the same, out of line.
constexpr std::size_t wire_size_of(MsgType t) noexcept {
  switch (t) {
#define STEWART_COMMAND_SIZE(name, code, body, what)    \
  case MsgType::name: {                                 \
    const Command* msg = nullptr;                       \
    (void)msg;                                          \
    return kLinkHeaderSize + 0 body(STEWART_WIRE_SIZE); \
  }
    STEWART_LINK_COMMANDS(STEWART_COMMAND_SIZE)
#undef STEWART_COMMAND_SIZE
#define STEWART_REPORT_SIZE(name, code, S, body, what)  \
  case MsgType::name: {                                 \
    const S* msg = nullptr;                             \
    (void)msg;                                          \
    return kLinkHeaderSize + 0 body(STEWART_WIRE_SIZE); \
  }
    STEWART_LINK_REPORTS(STEWART_REPORT_SIZE)
#undef STEWART_REPORT_SIZE
  }
  return 0;
}
std::size_t message_size(MsgType t) noexcept;

inline constexpr std::size_t kTelemetrySize = wire_size_of(MsgType::telemetry);
inline constexpr std::size_t kParamEntrySize = wire::size<ParamEntry>();
inline constexpr std::size_t kParamPageSize = wire_size_of(MsgType::param_page);
inline constexpr std::size_t kParamValueSize = wire_size_of(MsgType::param_value);
inline constexpr std::size_t kTimingFieldSize = wire::size<TimingField>();
inline constexpr std::size_t kTimingSize = wire_size_of(MsgType::timing);
inline constexpr std::size_t kFramesSize = wire_size_of(MsgType::frames);
// The sizes docs/protocol.md gives: a change of the wire is a change of the link's version.
static_assert(kTelemetrySize == 336 && kFramesSize == 68 && kParamPageSize == 497 && kParamValueSize == 17 &&
                  kTimingSize == 153,
              "the wire changed: bump kLinkVersion and regenerate docs/protocol.md");

// Each returns the payload length written, 0 if `size` is too small or the type is not of
// that kind.
std::size_t encode_command(const Command& c, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_reply(const Reply& r, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_telemetry(const Telemetry& t, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_param_page(const ParamPage& p, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_param_value(const ParamValue& v, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_timing(const Timing& t, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_frames(const Frames& f, std::uint8_t* out, std::size_t size) noexcept;

// The nack a command that does not decode gets: bad_length, unknown_type or bad_version.
NackReason nack_for(LinkDecode d) noexcept;

// The type and version checks, then the exact length; `out` is written only on ok. A
// payload whose type is not a command (or reply, telemetry) is unknown_type to that
// decoder.
LinkDecode decode_command(const std::uint8_t* p, std::size_t n, Command& out) noexcept;
LinkDecode decode_reply(const std::uint8_t* p, std::size_t n, Reply& out) noexcept;
LinkDecode decode_telemetry(const std::uint8_t* p, std::size_t n, Telemetry& out) noexcept;
LinkDecode decode_param_page(const std::uint8_t* p, std::size_t n, ParamPage& out) noexcept;
LinkDecode decode_param_value(const std::uint8_t* p, std::size_t n, ParamValue& out) noexcept;
LinkDecode decode_timing(const std::uint8_t* p, std::size_t n, Timing& out) noexcept;
LinkDecode decode_frames(const std::uint8_t* p, std::size_t n, Frames& out) noexcept;

}  // namespace stewart::protocol
