// Writes IMU byte captures for the stewart_model imu-decode tests:
//   make_imu_capture hfi-a9 FILE     3 frame pairs with garbage and one corrupted frame
//   make_imu_capture witmotion FILE  accel, gyro and angle packets with a bad checksum
#include <cstdio>
#include <cstring>
#include <vector>

#include "protocol/hfi_a9.hpp"
#include "protocol/witmotion.hpp"

using namespace stewart::protocol;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_imu_capture hfi-a9|witmotion FILE\n");
    return 2;
  }
  std::vector<std::uint8_t> out = {0x00, 0x13, 0xAA};  // three bytes of line noise
  std::uint8_t buf[64];
  if (std::strcmp(argv[1], "hfi-a9") == 0) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      HfiFrame g{HfiFrame::Type::gyro_accel_mag, 1000 + k, {0.5F, -0.25F, 0.125F, 0.0F, 0.0F, 1.0F, 0.2F, 0.3F, 0.4F}};
      HfiFrame e{HfiFrame::Type::euler, 2000 + k, {1.5F, -2.5F, 90.0F, 0, 0, 0, 0, 0, 0}};
      std::size_t n = encode_hfi_frame(g, buf, sizeof buf);
      if (k == 1) buf[20] ^= 0x01;  // the second long frame arrives corrupted
      out.insert(out.end(), buf, buf + n);
      n = encode_hfi_frame(e, buf, sizeof buf);
      out.insert(out.end(), buf, buf + n);
    }
  } else if (std::strcmp(argv[1], "witmotion") == 0) {
    const std::int16_t accel[4] = {0, 0, 2048, 2512}, gyro[4] = {16384, 0, 0, 2500}, angle[4] = {8192, 0, -16384, 0};
    std::size_t n = encode_wit_packet(0x51, accel, buf, sizeof buf);
    out.insert(out.end(), buf, buf + n);
    n = encode_wit_packet(0x52, gyro, buf, sizeof buf);
    buf[10] ^= 0xFF;  // bad checksum
    out.insert(out.end(), buf, buf + n);
    n = encode_wit_packet(0x52, gyro, buf, sizeof buf);
    out.insert(out.end(), buf, buf + n);
    n = encode_wit_packet(0x53, angle, buf, sizeof buf);
    out.insert(out.end(), buf, buf + n);
  } else {
    std::fprintf(stderr, "make_imu_capture: unknown format '%s'\n", argv[1]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[2], "wb");
  if (f == nullptr || std::fwrite(out.data(), 1, out.size(), f) != out.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "make_imu_capture: cannot write '%s'\n", argv[2]);
    return 1;
  }
  return 0;
}
