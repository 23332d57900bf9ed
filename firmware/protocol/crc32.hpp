// CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF),
// the checksum of zlib and `crc32` on the command line, so a trace can be checked anywhere.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

namespace detail {
struct Crc32Table {
  std::uint32_t entry[256];
};
constexpr Crc32Table make_crc32_table() noexcept {
  Crc32Table t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c >> 1) ^ ((c & 1U) != 0 ? 0xEDB88320U : 0U);
    t.entry[i] = c;
  }
  return t;
}
inline constexpr Crc32Table kCrc32Table = make_crc32_table();
}  // namespace detail

class Crc32 {
 public:
  constexpr void add_byte(std::uint8_t b) noexcept {
    state_ = (state_ >> 8) ^ detail::kCrc32Table.entry[(state_ ^ b) & 0xFFU];
  }
  // Little-endian byte order, so the value is the same on every host.
  constexpr void add_u32(std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) add_byte(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU));
  }
  constexpr void add(const std::uint8_t* data, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) add_byte(data[i]);
  }
  constexpr std::uint32_t value() const noexcept { return state_ ^ 0xFFFFFFFFU; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFU;
};

// The standard check value: CRC-32 of the ASCII digits "123456789".
static_assert([] {
  Crc32 c;
  for (std::uint8_t d = '1'; d <= '9'; ++d) c.add_byte(d);
  return c.value();
}() == 0xCBF43926U);

}  // namespace stewart::protocol
