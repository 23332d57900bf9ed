// libFuzzer target for what a browser tab can send stewartctl serve (station/hmi/
// hmi_requests.hpp): any bytes as one request. No crash or UB; a refusal always has words;
// an accepted request keeps the checks it was accepted under (an arm or a calibration is
// confirmed, a goto's pose is finite and its duration in range, a replay names a recording
// and nothing else).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hmi/hmi_requests.hpp"

using namespace stewart::hmi;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Request r;
  std::string error;
  if (!parse_request(text, r, error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  if (!std::isfinite(r.id)) std::abort();
  switch (r.op) {
    case Op::arm:
    case Op::calibrate:
      if (!r.confirmed) std::abort();
      break;
    case Op::go_to:
      if (!r.pose.allFinite() || !(r.duration_s > 0.0 && r.duration_s <= kMaxGotoS)) std::abort();
      break;
    case Op::check_pose:
      if (!r.pose.allFinite()) std::abort();
      break;
    case Op::replay:
      if (!recording_name_ok(r.file) || r.file.find('/') != std::string::npos || !(r.speed >= 0.1 && r.speed <= 20.0)) {
        std::abort();
      }
      break;
    case Op::param_set:
      if (!std::isfinite(r.value) || r.name.size() > 64) std::abort();
      break;
    case Op::stream:
      if (r.csv.size() > kMaxCsvBytes || !(r.smoothing >= 0.0)) std::abort();
      break;
    default: break;
  }
  return 0;
}
