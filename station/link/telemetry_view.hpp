// What the operator reads about the platform: the status screen of `stewartctl status` and
// `watch`, and the same facts as JSON (--json, recordings, live streams). Names come from
// the firmware's own tables (runtime/faults.hpp, the to_string of each enum), never from a
// copy typed in here.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "model/frames.hpp"
#include "protocol/link_messages.hpp"
#include "link/plugin_names.hpp"
#include "link/link_session.hpp"

namespace stewart::station {

// The fault bits as names ("pot_open_3", "link_loss").
nlohmann::ordered_json fault_names(std::uint32_t bits);
// Every field of a telemetry frame, decoded and named (units in the names: _m, _rad, _q15).
nlohmann::ordered_json telemetry_json(const protocol::Telemetry& t);

// The keys of telemetry_json, in order, with their JSON type (an array's: of its items) and
// what each is where its name does not say. The JSON Schema of the recordings' and the live
// channel's telemetry is made from this list (live/foxglove_messages.cpp), and a test holds
// telemetry_json to it: the host's names for a frame are written here once.
struct TelemetryViewField {
  const char* key;
  const char* type;
  const char* items;        // an array's items, nullptr otherwise
  const char* description;  // nullptr: the name says it
};
inline constexpr TelemetryViewField kTelemetryView[] = {
    {"seq", "integer", nullptr, nullptr},
    {"time_ms", "integer", nullptr, "firmware time since boot"},
    {"mode", "string", nullptr, nullptr},
    {"controller", "string", nullptr, nullptr},
    {"estimator", "string", nullptr, nullptr},
    {"scenario", "string", nullptr, nullptr},
    {"faults", "array", "string", nullptr},
    {"pose", "array", "number", nullptr},
    {"pose_rate", "array", "number", nullptr},
    {"reference", "array", "number", nullptr},
    {"reference_rate", "array", "number", nullptr},
    {"legs_m", "array", "number", nullptr},
    {"duty_q15", "array", "integer", nullptr},
    {"force_n", "array", "number", nullptr},
    {"counters", "object", nullptr, nullptr},
    {"fast_ns", "object", nullptr, nullptr},
    {"slow_ns", "object", nullptr, nullptr},
    {"link", "object", nullptr, nullptr},
    {"params", "object", nullptr, nullptr},
    {"calibration", "object", nullptr, nullptr},
    {"offboard", "object", nullptr,
     "the offboard setpoint last applied: its frame_ms, arrival_ms and round trip latency_ms"},
    {"pose_user", "array", "number", "the estimate's pose in the user's frames (docs/frames.md)"},
    {"frames", "object", nullptr,
     "work (in the base) and tool (in the platform) frames as x y z m, roll pitch yaw rad, the pivot in the platform "
     "(m), and whether all are at their defaults"},
};
// The frames a telemetry frame reports (the firmware's parameters), for the host's own use
// of the same conversions (model/frames.hpp): the HMI's checks, stewartctl's relative moves.
model::FrameParams frames_of(const protocol::Telemetry& t);
// The estimate's pose in those frames (the estimate itself, bit for bit, with the defaults):
// what a user pose is compared with.
model::Vec6 pose_user(const protocol::Telemetry& t);
// The timing message: each histogram with its bucket bounds, p50/p99 (the bound of the
// bucket that holds them) and the maximum, in microseconds.
nlohmann::ordered_json timing_json(const protocol::Timing& t);
// One line per histogram: "tick late  p50 <= 10 us  p99 <= 50 us  max 61.2 us  (12034 ticks)".
std::string timing_summary(const protocol::Timing& t);
// The whole histogram as a table, for `stewartctl timing`.
std::string timing_table(const protocol::Timing& t);
// A command as sent (its fields by type, floats in SI units) and a reply, decoded.
nlohmann::ordered_json command_json(const protocol::Command& c);
nlohmann::ordered_json reply_json(const protocol::Reply& r);
// The link's health: ages in ms, counts, round trips.
nlohmann::ordered_json health_json(const LinkSession& s);

struct StatusView {
  std::string link_name;
  bool heartbeat = false;
  bool color = false;  // ANSI colours (a terminal)
};

// The one screen: mode, faults by name and meaning, pose against reference, legs, duties,
// calibration, parameters, link health. Lines end in '\n'.
std::string status_text(const LinkSession& s, const StatusView& v);

// Words for telemetry's enums.
const char* mode_name(std::uint8_t mode);
const char* scenario_name(std::uint8_t scenario);

}  // namespace stewart::station
