// MMU with an identity map and the L1 and L2 caches on (Cortex-A9 TRM, ARMv7-A ARM B3.5,
// UG585 3.4 and the PL310 TRM). Sections of 1 MiB:
//   0x00000000-0x3FFFFFFF  DDR (and the low OCM)   normal, write-back write-allocate
//   0x40000000-0xBFFFFFFF  PL (AXI GP0 and GP1)    device, never executed
//   0xC0000000-0xDFFFFFFF  nothing                 fault
//   0xE0000000-0xFFEFFFFF  PS peripherals, SLCR, CPU private, QSPI   device, never executed
//   0xFFF00000-0xFFFFFFFF  high OCM                normal, write-back write-allocate
#pragma once

namespace stewart::bsp::zynq {

// Call once, with interrupts masked, before anything relies on caches.
void mmu_and_caches_on() noexcept;

// What a loader (an FSBL, U-Boot, a debugger) may have left on: L1 data cleaned, then the
// MMU and both L1 caches off. Uses no globals, so startup.S calls it before .data and .bss.
extern "C" void zynq_mmu_and_caches_off() noexcept;
void mmu_and_caches_off() noexcept;

}  // namespace stewart::bsp::zynq
