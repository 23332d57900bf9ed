// Reading a register that may not exist. The PL I/O block is only there once the bitstream
// is loaded (and QEMU has none): an access to it would otherwise be a data abort. While
// zynq_probe_active is set, startup.S skips a faulting load and sets zynq_probe_faulted.
#pragma once

#include <cstdint>

extern "C" {
extern volatile std::uint32_t zynq_probe_active;
extern volatile std::uint32_t zynq_probe_faulted;
}

namespace stewart::bsp::zynq {

// The value at `address`, or false if the access aborted. Interrupts must be masked.
inline bool probe_read32(std::uintptr_t address, std::uint32_t& value) noexcept {
  zynq_probe_faulted = 0;
  zynq_probe_active = 1;
  std::uint32_t v = 0;
  // One load, so that "skip the faulting instruction" skips exactly it.
  asm volatile("ldr %0, [%1]" : "=r"(v) : "r"(address), "0"(v) : "memory");
  zynq_probe_active = 0;
  if (zynq_probe_faulted != 0U) return false;
  value = v;
  return true;
}

}  // namespace stewart::bsp::zynq
