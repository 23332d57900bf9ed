// Little-endian field writers and readers over a buffer whose size the caller has checked,
// shared by every binary message format here. Floats travel as their IEEE-754 binary32
// bits (doubles as binary64), so a value survives the wire bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::protocol {

class ByteWriter {
 public:
  explicit ByteWriter(std::uint8_t* p) noexcept : p_(p) {}
  void u8(std::uint8_t v) noexcept { p_[n_++] = v; }
  void u16(std::uint16_t v) noexcept {
    u8(static_cast<std::uint8_t>(v & 0xFFU));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU));
  }
  void u64(std::uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU));
  }
  void i16(std::int16_t v) noexcept { u16(static_cast<std::uint16_t>(v)); }
  void f32(float v) noexcept { u32(__builtin_bit_cast(std::uint32_t, v)); }
  void f64(double v) noexcept { u64(__builtin_bit_cast(std::uint64_t, v)); }
  void bytes(const std::uint8_t* p, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) u8(p[i]);
  }
  std::size_t size() const noexcept { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t n_ = 0;
};

class ByteReader {
 public:
  explicit ByteReader(const std::uint8_t* p) noexcept : p_(p) {}
  std::uint8_t u8() noexcept { return p_[n_++]; }
  std::uint16_t u16() noexcept {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (static_cast<unsigned>(u8()) << 8U));
  }
  std::uint32_t u32() noexcept {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    return v;
  }
  std::int16_t i16() noexcept {
    const std::uint16_t u = u16();
    return static_cast<std::int16_t>(u >= 0x8000U ? static_cast<int>(u) - 0x10000 : static_cast<int>(u));
  }
  std::uint64_t u64() noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  float f32() noexcept { return __builtin_bit_cast(float, u32()); }
  double f64() noexcept { return __builtin_bit_cast(double, u64()); }
  void bytes(std::uint8_t* out, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) out[i] = u8();
  }
  std::size_t size() const noexcept { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_ = 0;
};

}  // namespace stewart::protocol
