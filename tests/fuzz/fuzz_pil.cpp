// libFuzzer target for the PIL frame codecs: arbitrary payloads into both decoders (no
// crash or UB; an accepted frame re-encodes to exactly the same bytes).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "protocol/pil_frames.hpp"

using namespace stewart::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::uint8_t again[kSensorFrameHeader + kPilMaxImuBytes];
  SensorFrame s{};
  if (decode_sensor_frame(data, size, s) == PilDecode::ok) {
    const std::size_t n = encode_sensor_frame(s, again, sizeof again);
    if (n != size || std::memcmp(again, data, size) != 0) std::abort();
  }
  ActuatorFrame a{};
  if (decode_actuator_frame(data, size, a) == PilDecode::ok) {
    const std::size_t n = encode_actuator_frame(a, again, sizeof again);
    if (n != size || std::memcmp(again, data, size) != 0) std::abort();
  }
  return 0;
}
