#include "record/recorded_telemetry.hpp"

#include "record/replay_transport.hpp"

namespace stewart::record {

bool read_recorded_telemetry(const std::string& file, RecordedTelemetry& out, std::string& error) {
  ReplayTransport replay;
  if (!replay.open(file, 1.0)) {
    error = replay.error();
    return false;
  }
  out = RecordedTelemetry{};
  protocol::LinkDecoder decoder;
  const std::vector<std::uint8_t> bytes = replay.all_bytes();
  decoder.feed(bytes.data(), bytes.size(), [&](const std::uint8_t* p, std::size_t n) {
    protocol::Telemetry t{};
    if (protocol::decode_telemetry(p, n, t) != protocol::LinkDecode::ok) {
      ++out.other_messages;
      return;
    }
    out.frames.push_back(t);
  });
  out.counters = decoder.counters();
  return true;
}

}  // namespace stewart::record
