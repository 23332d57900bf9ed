// libFuzzer target for what a Foxglove client can send stewartctl's live server
// (station/live/foxglove_protocol.hpp): any bytes as one or more text messages. No crash
// or UB; the subscription table keeps its rules whatever arrives: at most
// kFoxgloveMaxSubscriptions, only advertised channels, one subscription per channel and per
// id; every refusal has words; and a Status built from those words is valid JSON.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "live/foxglove_protocol.hpp"

using namespace stewart::station;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<FoxgloveChannel> channels = {
      {1, "/telemetry", "json", "stewart.Telemetry", "{}", "jsonschema"},
      {2, "/tf", "json", "foxglove.FrameTransform", "{}", "jsonschema"},
      {4, "/legs", "json", "foxglove.SceneUpdate", "{}", "jsonschema"},
  };
  FoxgloveSubscriptions subs;
  // The input split at 0xFF bytes: several messages in a row on one connection.
  std::size_t start = 0;
  for (std::size_t i = 0; i <= size; ++i) {
    if (i < size && data[i] != 0xFF) continue;
    const std::string text(reinterpret_cast<const char*>(data + start), i - start);
    start = i + 1;
    const FoxgloveSubscriptions::Result r = subs.apply(text, channels);
    for (const std::string& e : r.errors) {
      if (e.empty()) std::abort();
      if (nlohmann::json::parse(status_json(2, e), nullptr, false).is_discarded()) std::abort();
    }
    if (subs.size() > kFoxgloveMaxSubscriptions || subs.size() > channels.size()) std::abort();
    for (std::uint32_t ch = 0; ch < 8; ++ch) {
      std::uint32_t id = 0;
      const bool has = subs.subscription_for(ch, id);
      if (has && ch != 1 && ch != 2 && ch != 4) std::abort();
      for (std::uint32_t other = ch + 1; has && other < 8; ++other) {
        std::uint32_t id2 = 0;
        if (subs.subscription_for(other, id2) && id2 == id) std::abort();
      }
    }
  }
  std::string proto(reinterpret_cast<const char*>(data), size < 200 ? size : 200);
  const std::string chosen = choose_subprotocol(proto);
  if (!chosen.empty() && chosen != kFoxgloveSubprotocol && chosen != kFoxgloveSdkSubprotocol) std::abort();
  return 0;
}
