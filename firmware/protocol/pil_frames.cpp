#include "protocol/pil_frames.hpp"

#include "protocol/bytes.hpp"

namespace stewart::protocol {
namespace {

PilDecode check_header(const std::uint8_t* p, std::size_t n, std::uint8_t type) noexcept {
  if (p == nullptr || n < 2) return PilDecode::wrong_length;
  if (p[0] != type) return PilDecode::wrong_type;
  if (p[1] != kPilVersion) return PilDecode::wrong_version;
  return PilDecode::ok;
}

}  // namespace

const char* to_string(PilDecode r) {
  switch (r) {
    case PilDecode::ok: return "ok";
    case PilDecode::wrong_type: return "wrong_type";
    case PilDecode::wrong_version: return "wrong_version";
    case PilDecode::wrong_length: return "wrong_length";
    case PilDecode::out_of_range: return "out_of_range";
  }
  return "unknown";
}

std::size_t encode_sensor_frame(const SensorFrame& f, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || f.imu_len > kPilMaxImuBytes || size < kSensorFrameHeader + f.imu_len) return 0;
  for (std::uint16_t c : f.adc_code) {
    if (c > kAdcMaxCode) return 0;
  }
  ByteWriter w(out);
  w.u8(kSensorFrameType);
  w.u8(kPilVersion);
  w.u32(f.tick);
  for (std::uint16_t c : f.adc_code) w.u16(c);
  w.u8(f.imu_len);
  for (std::size_t i = 0; i < f.imu_len; ++i) w.u8(f.imu[i]);
  return w.size();
}

std::size_t encode_actuator_frame(const ActuatorFrame& f, std::uint8_t* out, std::size_t size) noexcept {
  if (out == nullptr || size < kActuatorFrameSize) return 0;
  ByteWriter w(out);
  w.u8(kActuatorFrameType);
  w.u8(kPilVersion);
  w.u32(f.tick);
  for (std::int16_t d : f.duty_q15) w.u16(static_cast<std::uint16_t>(d));
  w.u32(f.status);
  w.u32(f.fast_tick_cost);
  w.u32(f.slow_step_cost);
  return w.size();
}

PilDecode decode_sensor_frame(const std::uint8_t* p, std::size_t n, SensorFrame& out) noexcept {
  const PilDecode h = check_header(p, n, kSensorFrameType);
  if (h != PilDecode::ok) return h;
  if (n < kSensorFrameHeader) return PilDecode::wrong_length;
  ByteReader r(p + 2);
  SensorFrame f{};
  f.tick = r.u32();
  for (std::uint16_t& c : f.adc_code) {
    c = r.u16();
    if (c > kAdcMaxCode) return PilDecode::out_of_range;
  }
  const std::uint8_t len = r.u8();
  if (len > kPilMaxImuBytes) return PilDecode::out_of_range;
  if (n != kSensorFrameHeader + len) return PilDecode::wrong_length;
  f.imu_len = len;
  for (std::size_t i = 0; i < len; ++i) f.imu[i] = r.u8();
  out = f;
  return PilDecode::ok;
}

PilDecode decode_actuator_frame(const std::uint8_t* p, std::size_t n, ActuatorFrame& out) noexcept {
  const PilDecode h = check_header(p, n, kActuatorFrameType);
  if (h != PilDecode::ok) return h;
  if (n != kActuatorFrameSize) return PilDecode::wrong_length;
  ByteReader r(p + 2);
  ActuatorFrame f{};
  f.tick = r.u32();
  for (std::int16_t& d : f.duty_q15) d = r.i16();
  f.status = r.u32();
  f.fast_tick_cost = r.u32();
  f.slow_step_cost = r.u32();
  out = f;
  return PilDecode::ok;
}

}  // namespace stewart::protocol
