// Every telemetry frame of a recording (a run.mcap of the simulator, a stewartctl --record),
// decoded from the link's bytes as they were received: stewartctl export and the Python
// package's read_recording take a recording's telemetry from here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::record {

struct RecordedTelemetry {
  std::vector<protocol::Telemetry> frames;
  std::uint64_t other_messages = 0;  // replies, timing, parameter pages ...
  protocol::LinkCounters counters;   // the decoder's: frames, CRC errors, malformed
};

// False with `error` when the file is not a recording that can be read.
bool read_recorded_telemetry(const std::string& file, RecordedTelemetry& out, std::string& error);

}  // namespace stewart::record
