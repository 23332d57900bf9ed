// The table-driven CRC-16 updates against their bitwise definitions, for every register
// value and every byte: both are pure functions of (crc, byte), so this is all of them.
#include <gtest/gtest.h>

#include <cstdint>

#include "protocol/crc16.hpp"

namespace stewart::protocol {
namespace {

TEST(Crc16, TablesMatchTheBitwiseDefinitionForEveryRegisterAndByte) {
  std::uint32_t modbus_mismatches = 0, ccitt_mismatches = 0;
  for (std::uint32_t crc = 0; crc <= 0xFFFFU; ++crc) {
    for (std::uint32_t b = 0; b <= 0xFFU; ++b) {
      const auto c = static_cast<std::uint16_t>(crc);
      const auto byte = static_cast<std::uint8_t>(b);
      modbus_mismatches += crc16_modbus_update(c, byte) != crc16_modbus_update_bitwise(c, byte) ? 1U : 0U;
      ccitt_mismatches += crc16_ccitt_update(c, byte) != crc16_ccitt_update_bitwise(c, byte) ? 1U : 0U;
    }
  }
  EXPECT_EQ(modbus_mismatches, 0U);
  EXPECT_EQ(ccitt_mismatches, 0U);
}

TEST(Crc16, CatalogueCheckValues) {
  const std::uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_modbus(check, 9), 0x4B37U);
  EXPECT_EQ(crc16_ccitt_false(check, 9), 0x29B1U);
}

}  // namespace
}  // namespace stewart::protocol
