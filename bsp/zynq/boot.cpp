// From startup.S to main: the MMU and caches, then the static constructors (the firmware
// object lives in .bss and is constructed here, with the caches already on).
#include <cstdint>

#include "mmu.hpp"

extern "C" {
using InitFn = void (*)();
extern InitFn __init_array_start[];
extern InitFn __init_array_end[];
int main();
[[noreturn]] void zynq_boot();
}

extern "C" [[noreturn]] void zynq_boot() {
  stewart::bsp::zynq::mmu_and_caches_on();
  for (InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  main();
  for (;;) asm volatile("wfi");
}
