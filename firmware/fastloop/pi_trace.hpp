// A long, deterministic run of the fixed-point PI block (both anti-windup variants) closing
// a loop around an integrating, stroke-limited leg, over step, ramp, saturation and sine
// references with measurement noise, reduced to one CRC-32 of every raw output and
// integrator value. Same inputs, same bits: the CRC must be identical on every
// compiler, optimisation level and architecture, which the tests check against a golden
// value and a target can check at boot.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::fastloop {

struct PiTrace {
  std::uint32_t steps;            // steps run
  std::uint32_t crc32;            // over (u, integrator) of both controllers, every step
  std::uint32_t saturated_steps;  // steps in which either controller clamped its output
};

// The trace is a pure function of `steps`; the tests use kPiTraceSteps.
inline constexpr std::uint32_t kPiTraceSteps = 1'200'000U;

PiTrace run_pi_trace(std::uint32_t steps) noexcept;

// The one-line report a board prints at boot, e.g.
//   "pi_trace steps=1200000 crc32=0x95d875a4 golden=0x95d875a4 selftest=pass\n"
// Writes at most `size` bytes including the terminating NUL; returns the length written
// (0 if the buffer is too small, which leaves it an empty string when size > 0).
std::size_t format_pi_trace_report(const PiTrace& trace, std::uint32_t golden_crc32, char* out,
                                   std::size_t size) noexcept;

}  // namespace stewart::fastloop
