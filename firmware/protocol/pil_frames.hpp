// Processor-in-the-loop frames, carried as link payloads (link_frame.hpp) between the
// firmware under test and the host plant, one pair per 1 kHz tick:
//   SensorFrame    host -> firmware: tick, six ADC codes, the IMU bytes since the last tick
//   ActuatorFrame  firmware -> host: tick, six duties (Q1.15), status flags, step costs
// Layout, little endian: u8 type, u8 version, then the fields in the order declared below.
// Decoding checks type, version, length and ranges; a frame that fails any of them is
// rejected with the reason and leaves the output untouched.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

inline constexpr std::uint8_t kSensorFrameType = 0x40;
inline constexpr std::uint8_t kActuatorFrameType = 0x41;
inline constexpr std::uint8_t kPilVersion = 1;
// 921600 baud carries 92 bytes per millisecond; 128 leaves room for a late tick.
inline constexpr std::size_t kPilMaxImuBytes = 128;
inline constexpr std::uint16_t kAdcMaxCode = 4095;

struct SensorFrame {
  std::uint32_t tick;
  std::uint16_t adc_code[6];
  std::uint8_t imu_len;
  std::uint8_t imu[kPilMaxImuBytes];
};

struct ActuatorFrame {
  std::uint32_t tick;
  std::int16_t duty_q15[6];
  std::uint32_t status;          // fault and mode flags, as the runtime defines them
  std::uint32_t fast_tick_cost;  // last fast tick, in the board's clock units
  std::uint32_t slow_step_cost;  // last slow step
};

// ActuatorFrame::status: bits 0-23 the runtime's fault bits, 24-26 its mode, 31 set while
// the drives are enabled.
inline constexpr std::uint32_t kPilStatusFaultMask = 0x00FFFFFFU;
inline constexpr int kPilStatusModeShift = 24;
inline constexpr std::uint32_t kPilStatusDrives = 1U << 31;
constexpr std::uint32_t pil_status(std::uint32_t faults, std::uint8_t mode, bool drives) noexcept {
  return (faults & kPilStatusFaultMask) | (static_cast<std::uint32_t>(mode & 0x7U) << kPilStatusModeShift) |
         (drives ? kPilStatusDrives : 0U);
}
constexpr std::uint32_t pil_status_faults(std::uint32_t status) noexcept { return status & kPilStatusFaultMask; }
constexpr std::uint8_t pil_status_mode(std::uint32_t status) noexcept {
  return static_cast<std::uint8_t>((status >> kPilStatusModeShift) & 0x7U);
}

enum class PilDecode {
  ok,
  wrong_type,
  wrong_version,
  wrong_length,
  out_of_range,  // an ADC code above 4095, or more IMU bytes than fit
};

const char* to_string(PilDecode r);

inline constexpr std::size_t kSensorFrameHeader = 2 + 4 + 12 + 1;
inline constexpr std::size_t kActuatorFrameSize = 2 + 4 + 12 + 4 + 4 + 4;

// Encoders return the payload length, or 0 if `size` is too small or a field is out of range.
std::size_t encode_sensor_frame(const SensorFrame& f, std::uint8_t* out, std::size_t size) noexcept;
std::size_t encode_actuator_frame(const ActuatorFrame& f, std::uint8_t* out, std::size_t size) noexcept;

PilDecode decode_sensor_frame(const std::uint8_t* p, std::size_t n, SensorFrame& out) noexcept;
PilDecode decode_actuator_frame(const std::uint8_t* p, std::size_t n, ActuatorFrame& out) noexcept;

}  // namespace stewart::protocol
