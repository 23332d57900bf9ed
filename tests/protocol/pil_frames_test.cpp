#include "protocol/pil_frames.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "protocol/link_frame.hpp"
#include "support/alloc_guard.hpp"

namespace {

using namespace stewart::protocol;

SensorFrame sensor(std::uint8_t imu_len) {
  SensorFrame f{};
  f.tick = 0xA1B2C3D4U;
  for (int i = 0; i < 6; ++i) f.adc_code[i] = static_cast<std::uint16_t>(i * 800 + 95);
  f.adc_code[5] = kAdcMaxCode;
  f.imu_len = imu_len;
  for (std::size_t i = 0; i < imu_len; ++i) f.imu[i] = static_cast<std::uint8_t>(i * 3 + 1);
  return f;
}

ActuatorFrame actuator() { return ActuatorFrame{42U, {-32768, -1, 0, 1, 16384, 32767}, 0x80000001U, 1234U, 98765U}; }

TEST(PilFrames, SensorRoundTripForEveryImuLength) {
  for (std::size_t len = 0; len <= kPilMaxImuBytes; ++len) {
    const SensorFrame f = sensor(static_cast<std::uint8_t>(len));
    std::uint8_t buf[kSensorFrameHeader + kPilMaxImuBytes];
    const std::size_t n = encode_sensor_frame(f, buf, sizeof buf);
    ASSERT_EQ(n, kSensorFrameHeader + len);
    SensorFrame g{};
    ASSERT_EQ(decode_sensor_frame(buf, n, g), PilDecode::ok);
    EXPECT_EQ(g.tick, f.tick);
    EXPECT_EQ(std::memcmp(g.adc_code, f.adc_code, sizeof f.adc_code), 0);
    EXPECT_EQ(g.imu_len, f.imu_len);
    EXPECT_EQ(std::memcmp(g.imu, f.imu, len), 0);
  }
}

TEST(PilFrames, LayoutIsLittleEndianAfterTypeAndVersion) {
  std::uint8_t buf[kActuatorFrameSize];
  ASSERT_EQ(encode_actuator_frame(actuator(), buf, sizeof buf), kActuatorFrameSize);
  EXPECT_EQ(buf[0], kActuatorFrameType);
  EXPECT_EQ(buf[1], kPilVersion);
  EXPECT_EQ(buf[2], 42);    // tick
  EXPECT_EQ(buf[6], 0x00);  // duty 0 = -32768 = 0x8000, low byte first
  EXPECT_EQ(buf[7], 0x80);
  ActuatorFrame g{};
  ASSERT_EQ(decode_actuator_frame(buf, sizeof buf, g), PilDecode::ok);
  const ActuatorFrame f = actuator();
  EXPECT_EQ(std::memcmp(g.duty_q15, f.duty_q15, sizeof f.duty_q15), 0);
  EXPECT_EQ(g.status, f.status);
  EXPECT_EQ(g.fast_tick_cost, f.fast_tick_cost);
  EXPECT_EQ(g.slow_step_cost, f.slow_step_cost);
}

TEST(PilFrames, BadFramesAreRejectedWithTheReasonAndChangeNothing) {
  std::uint8_t buf[kSensorFrameHeader + 16];
  const std::size_t n = encode_sensor_frame(sensor(16), buf, sizeof buf);
  SensorFrame out = sensor(3);
  const SensorFrame before = out;
  const auto unchanged = [&] { return out.tick == before.tick && out.imu_len == before.imu_len; };

  std::uint8_t bad[sizeof buf];
  std::memcpy(bad, buf, n);
  bad[0] = kActuatorFrameType;
  EXPECT_EQ(decode_sensor_frame(bad, n, out), PilDecode::wrong_type);
  std::memcpy(bad, buf, n);
  bad[1] = 2;
  EXPECT_EQ(decode_sensor_frame(bad, n, out), PilDecode::wrong_version);
  EXPECT_EQ(decode_sensor_frame(buf, n - 1, out), PilDecode::wrong_length);  // truncated
  EXPECT_EQ(decode_sensor_frame(buf, 5, out), PilDecode::wrong_length);
  EXPECT_EQ(decode_sensor_frame(buf, 1, out), PilDecode::wrong_length);
  EXPECT_EQ(decode_sensor_frame(nullptr, 0, out), PilDecode::wrong_length);
  std::memcpy(bad, buf, n);
  bad[6] = 0x00;
  bad[7] = 0x10;  // ADC code 4096
  EXPECT_EQ(decode_sensor_frame(bad, n, out), PilDecode::out_of_range);
  std::memcpy(bad, buf, n);
  bad[kSensorFrameHeader - 1] = static_cast<std::uint8_t>(kPilMaxImuBytes + 1);
  EXPECT_EQ(decode_sensor_frame(bad, n, out), PilDecode::out_of_range);
  EXPECT_TRUE(unchanged());

  std::uint8_t act[kActuatorFrameSize + 1];
  encode_actuator_frame(actuator(), act, sizeof act);
  ActuatorFrame a = actuator();
  a.tick = 7;
  EXPECT_EQ(decode_actuator_frame(act, kActuatorFrameSize + 1, a), PilDecode::wrong_length);
  EXPECT_EQ(decode_actuator_frame(buf, n, a), PilDecode::wrong_type);
  EXPECT_EQ(a.tick, 7U);
}

TEST(PilFrames, EncodersRefuseOutOfRangeFieldsAndSmallBuffers) {
  std::uint8_t buf[256];
  SensorFrame f = sensor(4);
  f.adc_code[2] = 5000;
  EXPECT_EQ(encode_sensor_frame(f, buf, sizeof buf), 0U);
  EXPECT_EQ(encode_sensor_frame(sensor(4), buf, kSensorFrameHeader + 3), 0U);
  f = sensor(0);
  f.imu_len = static_cast<std::uint8_t>(kPilMaxImuBytes + 1);
  EXPECT_EQ(encode_sensor_frame(f, buf, sizeof buf), 0U);
  EXPECT_EQ(encode_actuator_frame(actuator(), buf, kActuatorFrameSize - 1), 0U);
  EXPECT_EQ(to_string(PilDecode::out_of_range), std::string("out_of_range"));
}

TEST(PilFrames, TravelInsideLinkFrames) {
  std::uint8_t payload[kSensorFrameHeader + kPilMaxImuBytes];
  const std::size_t n = encode_sensor_frame(sensor(kPilMaxImuBytes), payload, sizeof payload);
  std::uint8_t frame[kLinkMaxFrame];
  const std::size_t len = encode_link_frame(payload, n, frame, sizeof frame);
  ASSERT_GT(len, 0U);
  LinkDecoder d;
  int ok = 0;
  stewart::test::AllocGuard guard;
  d.feed(frame, len, [&ok](const std::uint8_t* p, std::size_t m) {
    SensorFrame f{};
    if (decode_sensor_frame(p, m, f) == PilDecode::ok && f.imu_len == kPilMaxImuBytes) ++ok;
  });
  EXPECT_EQ(ok, 1);
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
