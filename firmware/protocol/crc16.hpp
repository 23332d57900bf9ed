// The two CRC-16s spoken here:
//   MODBUS      (init 0xFFFF, reflected polynomial 0xA001, no final xor): the HFI-A9 IMU
//   CCITT-FALSE (init 0xFFFF, polynomial 0x1021, not reflected, no final xor): the link
// A nibble at a time, from 16-entry tables derived from the bitwise definitions below: the
// link CRC of the telemetry frame was 6,100 of the slow step's 158,000 instructions on the
// Cortex-A9 bitwise (PIL), a quarter of that this way, for 64 bytes of tables instead of
// the 1 KiB a byte table costs in the 256 KiB OCM.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

// The definitions, a bit at a time (tests hold the table versions to these).
constexpr std::uint16_t crc16_modbus_update_bitwise(std::uint16_t crc, std::uint8_t b) noexcept {
  crc = static_cast<std::uint16_t>(crc ^ b);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 1U) != 0U ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001U) : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

constexpr std::uint16_t crc16_ccitt_update_bitwise(std::uint16_t crc, std::uint8_t b) noexcept {
  crc = static_cast<std::uint16_t>(crc ^ (static_cast<unsigned>(b) << 8U));
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x8000U) != 0U ? static_cast<std::uint16_t>((static_cast<unsigned>(crc) << 1U) ^ 0x1021U)
                                : static_cast<std::uint16_t>(static_cast<unsigned>(crc) << 1U);
  }
  return crc;
}

namespace detail {

struct NibbleTable {
  std::uint16_t v[16];
};

// Entry i: the register after shifting the 4 bits of i through (reflected: the low nibble).
constexpr NibbleTable modbus_nibbles() noexcept {
  NibbleTable t{};
  for (unsigned i = 0; i < 16; ++i) {
    unsigned c = i;
    for (int bit = 0; bit < 4; ++bit) c = (c & 1U) != 0U ? (c >> 1) ^ 0xA001U : c >> 1;
    t.v[i] = static_cast<std::uint16_t>(c);
  }
  return t;
}
constexpr NibbleTable ccitt_nibbles() noexcept {
  NibbleTable t{};
  for (unsigned i = 0; i < 16; ++i) {
    unsigned c = i << 12;
    for (int bit = 0; bit < 4; ++bit) c = ((c & 0x8000U) != 0U ? (c << 1) ^ 0x1021U : c << 1) & 0xFFFFU;
    t.v[i] = static_cast<std::uint16_t>(c);
  }
  return t;
}
inline constexpr NibbleTable kModbusNibbles = modbus_nibbles();
inline constexpr NibbleTable kCcittNibbles = ccitt_nibbles();

}  // namespace detail

constexpr std::uint16_t crc16_modbus_update(std::uint16_t crc, std::uint8_t b) noexcept {
  unsigned c = crc;
  c = (c >> 4) ^ detail::kModbusNibbles.v[(c ^ b) & 0xFU];
  c = (c >> 4) ^ detail::kModbusNibbles.v[(c ^ (static_cast<unsigned>(b) >> 4)) & 0xFU];
  return static_cast<std::uint16_t>(c);
}

constexpr std::uint16_t crc16_ccitt_update(std::uint16_t crc, std::uint8_t b) noexcept {
  unsigned c = crc;
  c = ((c << 4) & 0xFFFFU) ^ detail::kCcittNibbles.v[((c >> 12) ^ (static_cast<unsigned>(b) >> 4)) & 0xFU];
  c = ((c << 4) & 0xFFFFU) ^ detail::kCcittNibbles.v[((c >> 12) ^ b) & 0xFU];
  return static_cast<std::uint16_t>(c);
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
