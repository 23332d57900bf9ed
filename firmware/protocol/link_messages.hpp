// The messages carried by link frames (link_frame.hpp), host <-> firmware. Every payload
// starts with
//   type u8 | version u8 | seq u16
// then a body fixed by the type, little-endian, floats as IEEE-754 binary32. The sender
// numbers its messages with seq; a reply echoes the command's type and seq. docs/protocol.md
// has the byte tables.
//
// Decoding checks type, version and exact length, and nothing else: the values of a
// well-formed command are judged by the runtime (runtime/command_check.hpp), which answers
// with a nack and its reason.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

inline constexpr std::uint8_t kLinkVersion = 1;

enum class MsgType : std::uint8_t {
  // host -> firmware
  arm = 0x01,                // IDLE -> RUN, holding the current estimate
  disarm = 0x02,             // RUN -> IDLE
  hold = 0x03,               // hold the current reference pose
  goto_pose = 0x04,          // move to a pose in a given time (at rest at both ends)
  stream_point = 0x05,       // append a point to the streamed trajectory
  run_scenario = 0x06,       // start a built-in scenario
  select_controller = 0x07,  // FL-LQR or the kinematic baseline (IDLE only)
  clear_fault = 0x08,
  // firmware -> host
  ack = 0x80,
  nack = 0x81,
  telemetry = 0x90,
};

const char* to_string(MsgType t) noexcept;

enum class NackReason : std::uint8_t {
  none = 0,
  bad_length = 1,
  unknown_type = 2,
  bad_version = 3,
  not_finite = 4,
  outside_workspace = 5,   // no pose, or inverse kinematics fails
  leg_out_of_range = 6,    // a leg outside the stroke (less the soft-limit margin)
  too_fast = 7,            // a leg would move faster than the actuator can
  wrong_mode = 8,          // not allowed in the current supervisor state
  queue_full = 9,          // the stream queue has no room
  not_in_order = 10,       // a stream point not later than the previous one
  bad_argument = 11,       // an unknown scenario or controller, a non-positive duration
  faulted = 12,            // a fault is latched (clear it first)
  fault_persists = 13,     // clear_fault refused: the condition is still present
};

const char* to_string(NackReason r) noexcept;

enum class ScenarioId : std::uint8_t { hold = 0, step = 1, sine = 2, sine_paper = 3, stream = 4 };
enum class ControllerId : std::uint8_t { fl_lqr = 0, kinematic = 1 };

struct Command {
  MsgType type;
  std::uint16_t seq;
  // goto_pose: pose and duration_ms. stream_point: t_ms (since the stream started), pose,
  // rate, accel (Euler-rate derivatives). run_scenario: scenario. select_controller:
  // controller. Unused fields are zero.
  float pose[6];
  float rate[6];
  float accel[6];
  std::uint32_t duration_ms;
  std::uint32_t t_ms;
  std::uint8_t scenario;
  std::uint8_t controller;
};

struct Reply {
  MsgType type;            // ack or nack
  std::uint16_t seq;       // this message's own number
  MsgType command;         // what it answers
  std::uint16_t command_seq;
  NackReason reason;       // none for an ack
};

inline constexpr int kTelemetryCounters = 15;

struct Telemetry {
  std::uint16_t seq;
  std::uint32_t time_ms;        // since boot (tick count)
  std::uint8_t mode;            // runtime::Mode
  std::uint8_t controller;      // ControllerId
  std::uint8_t scenario;        // ScenarioId
  std::uint32_t faults;         // runtime::FaultBit flags
  float estimate[12];           // xi_hat: pose (m, rad) and Euler rates
  float reference[12];          // xi_des
  float legs_m[6];              // measured (filtered) leg lengths
  std::int16_t duty_q15[6];
  float force_n[6];             // commanded leg forces (0 for the kinematic baseline)
  std::uint32_t counters[kTelemetryCounters];  // runtime::Counter order
  std::uint32_t fast_last_ns, fast_max_ns, slow_last_ns, slow_max_ns;
};

enum class LinkDecode { ok, too_short, unknown_type, bad_version, bad_length };
const char* to_string(LinkDecode d) noexcept;

// The size of a message of this type, or 0 for an unknown type.
std::size_t message_size(MsgType t) noexcept;
inline constexpr std::size_t kTelemetrySize = 4 + 4 + 3 + 4 + 4 * (12 + 12 + 6) + 2 * 6 + 4 * 6 +
                                              4 * kTelemetryCounters + 4 * 4;

// Each returns the payload length written, 0 if `size` is too small or the type is not of
// that kind.
std::size_t encode_command(const Command& c, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_reply(const Reply& r, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_telemetry(const Telemetry& t, std::uint8_t* out, std::size_t size) noexcept;

// The type and version checks, then the exact length; `out` is written only on ok. A
// payload whose type is not a command (or reply, telemetry) is unknown_type to that
// decoder.
LinkDecode decode_command(const std::uint8_t* p, std::size_t n, Command& out) noexcept;
LinkDecode decode_reply(const std::uint8_t* p, std::size_t n, Reply& out) noexcept;
LinkDecode decode_telemetry(const std::uint8_t* p, std::size_t n, Telemetry& out) noexcept;

}  // namespace stewart::protocol
