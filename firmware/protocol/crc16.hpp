// The two CRC-16s spoken here:
//   MODBUS      (init 0xFFFF, reflected polynomial 0xA001, no final xor): the HFI-A9 IMU
//   CCITT-FALSE (init 0xFFFF, polynomial 0x1021, not reflected, no final xor): the link
// Bitwise: at these rates (a few kB/s) a table would buy nothing but 1 KiB of flash.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

constexpr std::uint16_t crc16_modbus_update(std::uint16_t crc, std::uint8_t b) noexcept {
  crc = static_cast<std::uint16_t>(crc ^ b);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 1U) != 0U ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001U)
                           : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

constexpr std::uint16_t crc16_ccitt_update(std::uint16_t crc, std::uint8_t b) noexcept {
  crc = static_cast<std::uint16_t>(crc ^ (static_cast<unsigned>(b) << 8U));
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x8000U) != 0U ? static_cast<std::uint16_t>((static_cast<unsigned>(crc) << 1U) ^ 0x1021U)
                                : static_cast<std::uint16_t>(static_cast<unsigned>(crc) << 1U);
  }
  return crc;
}

constexpr std::uint16_t crc16_modbus(const std::uint8_t* data, std::size_t n) noexcept {
  std::uint16_t crc = 0xFFFFU;
  for (std::size_t i = 0; i < n; ++i) crc = crc16_modbus_update(crc, data[i]);
  return crc;
}

constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t n) noexcept {
  std::uint16_t crc = 0xFFFFU;
  for (std::size_t i = 0; i < n; ++i) crc = crc16_ccitt_update(crc, data[i]);
  return crc;
}

namespace detail {
constexpr std::uint8_t kCheck[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
}
// The catalogue check values of both.
static_assert(crc16_modbus(detail::kCheck, 9) == 0x4B37U);
static_assert(crc16_ccitt_false(detail::kCheck, 9) == 0x29B1U);

}  // namespace stewart::protocol
