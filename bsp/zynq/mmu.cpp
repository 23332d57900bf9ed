#include "mmu.hpp"

#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {
namespace {

constexpr std::uint32_t kSection = 0x2U;
constexpr std::uint32_t kB = 1U << 2, kC = 1U << 3, kXn = 1U << 4;
constexpr std::uint32_t kApFull = 0x3U << 10;
constexpr std::uint32_t kTex1 = 0x1U << 12;
constexpr std::uint32_t kShared = 1U << 16;
constexpr std::uint32_t kNormal = kSection | kApFull | kTex1 | kC | kB | kShared;  // WB-WA, shareable
constexpr std::uint32_t kDevice = kSection | kApFull | kB | kXn;                   // shareable device
constexpr std::uint32_t kFault = 0;

constexpr std::uintptr_t kSlcr = 0xF8000000U;
constexpr std::uintptr_t kSlcrUnlock = kSlcr + 0x008;
constexpr std::uint32_t kSlcrUnlockKey = 0xDF0DU;
constexpr std::uintptr_t kSlcrL2Latency = kSlcr + 0xA1C;  // UG585: 0x020202 before L2 is used
constexpr std::uintptr_t kScuControl = 0xF8F00000U;
constexpr std::uintptr_t kL2 = 0xF8F02000U;  // PL310
constexpr std::uintptr_t kL2Control = kL2 + 0x100;
constexpr std::uintptr_t kL2InvalidateWay = kL2 + 0x77C;
constexpr std::uint32_t kL2AllWays = 0xFFU;  // 8 ways
constexpr std::uint32_t kMaxSpin = 1'000'000U;

alignas(16384) std::uint32_t g_table[4096] __attribute__((section(".mmu_table")));

std::uint32_t attributes_for(std::uint32_t mb) noexcept {
  if (mb < 0x400U) return kNormal;
  if (mb < 0xC00U) return kDevice;
  if (mb < 0xE00U) return kFault;
  if (mb < 0xFFFU) return kDevice;
  return kNormal;
}

// Every set and way of the L1 data cache through one maintenance operation. The
// operation's CRm is a template argument: it is part of the instruction.
enum class SetWayOp { invalidate, clean_invalidate };

template <SetWayOp Op>
void l1d_by_set_way() noexcept {
  asm volatile("mcr p15, 2, %0, c0, c0, 0\n isb" ::"r"(0U));  // CSSELR: L1 data
  std::uint32_t ccsidr = 0;
  asm volatile("mrc p15, 1, %0, c0, c0, 0" : "=r"(ccsidr));
  const std::uint32_t line_shift = (ccsidr & 0x7U) + 4U;
  const std::uint32_t ways = ((ccsidr >> 3) & 0x3FFU) + 1U;
  const std::uint32_t sets = ((ccsidr >> 13) & 0x7FFFU) + 1U;
  const std::uint32_t way_shift = static_cast<std::uint32_t>(__builtin_clz(ways - 1U));
  for (std::uint32_t w = 0; w < ways; ++w) {
    for (std::uint32_t s = 0; s < sets; ++s) {
      const std::uint32_t sw = (w << way_shift) | (s << line_shift);
      if (Op == SetWayOp::invalidate) {
        asm volatile("mcr p15, 0, %0, c7, c6, 2" ::"r"(sw));  // DCISW
      } else {
        asm volatile("mcr p15, 0, %0, c7, c14, 2" ::"r"(sw));  // DCCISW
      }
    }
  }
  asm volatile("dsb" ::: "memory");
}

}  // namespace

void mmu_and_caches_off() noexcept {
  std::uint32_t sctlr = 0;
  asm volatile("mrc p15, 0, %0, c1, c0, 0" : "=r"(sctlr));
  // Clean and invalidate first, so nothing a loader left dirty is lost.
  if ((sctlr & (1U << 2)) != 0U) l1d_by_set_way<SetWayOp::clean_invalidate>();
  sctlr &= ~((1U << 0) | (1U << 2) | (1U << 12));  // M, C, I
  asm volatile("mcr p15, 0, %0, c1, c0, 0\n dsb\n isb" ::"r"(sctlr) : "memory");
  asm volatile("mcr p15, 0, %0, c8, c7, 0\n mcr p15, 0, %0, c7, c5, 0\n dsb\n isb" ::"r"(0U) : "memory");
}

void mmu_and_caches_on() noexcept {
  for (std::uint32_t mb = 0; mb < 4096U; ++mb)
    g_table[mb] = attributes_for(mb) == kFault ? 0U : ((mb << 20) | attributes_for(mb));

  asm volatile("mcr p15, 0, %0, c7, c5, 0" ::"r"(0U));  // ICIALLU
  asm volatile("mcr p15, 0, %0, c7, c5, 6" ::"r"(0U));  // BPIALL
  asm volatile("mcr p15, 0, %0, c8, c7, 0" ::"r"(0U));  // TLBIALL
  l1d_by_set_way<SetWayOp::invalidate>();               // its contents at reset are undefined

  // Single core, but ACTLR.SMP must be set or the A9 treats shareable memory as
  // non-cacheable; FW broadcasts cache and TLB maintenance (harmless alone).
  std::uint32_t actlr = 0;
  asm volatile("mrc p15, 0, %0, c1, c0, 1" : "=r"(actlr));
  actlr |= (1U << 6) | (1U << 0);
  asm volatile("mcr p15, 0, %0, c1, c0, 1" ::"r"(actlr));

  asm volatile("mcr p15, 0, %0, c2, c0, 2" ::"r"(0U));                                         // TTBCR: TTBR0 only
  asm volatile("mcr p15, 0, %0, c2, c0, 0" ::"r"(reinterpret_cast<std::uintptr_t>(g_table)));  // TTBR0
  asm volatile("mcr p15, 0, %0, c3, c0, 0" ::"r"(0x55555555U));                                // DACR: all client
  asm volatile("dsb\n isb" ::: "memory");

  std::uint32_t sctlr = 0;
  asm volatile("mrc p15, 0, %0, c1, c0, 0" : "=r"(sctlr));
  sctlr |= (1U << 0) | (1U << 2) | (1U << 11) | (1U << 12);  // M, C, Z (branch prediction), I
  sctlr &= ~(1U << 1);                                       // A: unaligned normal accesses allowed
  asm volatile("mcr p15, 0, %0, c1, c0, 0\n dsb\n isb" ::"r"(sctlr) : "memory");

  mmio32(kScuControl) |= 1U;
  mmio32(kSlcrUnlock) = kSlcrUnlockKey;
  mmio32(kSlcrL2Latency) = 0x020202U;
  mmio32(kL2Control) = 0;
  mmio32(kL2InvalidateWay) = kL2AllWays;
  for (std::uint32_t spin = 0; spin < kMaxSpin && (mmio32(kL2InvalidateWay) & kL2AllWays) != 0U; ++spin) {
  }
  mmio32(kL2Control) = 1U;
  asm volatile("dsb" ::: "memory");
}

}  // namespace stewart::bsp::zynq

extern "C" void zynq_mmu_and_caches_off() noexcept { stewart::bsp::zynq::mmu_and_caches_off(); }
