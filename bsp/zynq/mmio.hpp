// A memory-mapped 32-bit register.
#pragma once

#include <cstdint>

namespace stewart::bsp::zynq {

inline volatile std::uint32_t& mmio32(std::uintptr_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

}  // namespace stewart::bsp::zynq
