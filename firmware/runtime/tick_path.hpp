// Code and data of the 1 kHz tick's path, for a board whose memory is not uniform. The Zynq
// runs its image from DDR and keeps the tick in the on-chip memory (bsp/zynq/zynq.ld:
// fixed latency, no DDR refresh or controller queue in the way of the interrupt); it builds
// with STEWART_TICK_SECTIONS and its linker script places these sections there. Everywhere
// else they are plain code and data.
#pragma once

#if defined(STEWART_TICK_SECTIONS)
#define STEWART_TICK_CODE __attribute__((section(".text.tick")))
#define STEWART_TICK_DATA __attribute__((section(".bss.tick")))
#else
#define STEWART_TICK_CODE
#define STEWART_TICK_DATA
#endif
