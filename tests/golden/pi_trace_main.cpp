// Prints the PI golden trace; `make golden` stores its output in tests/golden/pi_trace.txt.
//   pi_trace [--steps N] [--expect HEX]
// With --expect it exits 1 unless the CRC equals HEX, which is how ctest runs it on every
// architecture and optimisation level.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fastloop/pi_trace.hpp"

int main(int argc, char** argv) {
  std::uint32_t steps = stewart::fastloop::kPiTraceSteps;
  const char* expect = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      char* end = nullptr;
      const unsigned long v = std::strtoul(argv[++i], &end, 10);
      if (end == nullptr || *end != '\0' || v == 0 || v > 0xFFFFFFFFUL) {
        std::fprintf(stderr, "pi_trace: --steps wants a positive integer, got '%s'\n", argv[i]);
        return 2;
      }
      steps = static_cast<std::uint32_t>(v);
    } else if (std::strcmp(argv[i], "--expect") == 0 && i + 1 < argc) {
      expect = argv[++i];
    } else {
      std::fprintf(stderr, "usage: pi_trace [--steps N] [--expect HEX]\n");
      return 2;
    }
  }
  const stewart::fastloop::PiTrace t = stewart::fastloop::run_pi_trace(steps);
  std::printf("pi_trace steps=%lu crc32=0x%08lx saturated_steps=%lu\n", static_cast<unsigned long>(t.steps),
              static_cast<unsigned long>(t.crc32), static_cast<unsigned long>(t.saturated_steps));
  if (expect != nullptr) {
    char* end = nullptr;
    const unsigned long want = std::strtoul(expect, &end, 16);
    if (end == nullptr || *end != '\0' || end == expect) {
      std::fprintf(stderr, "pi_trace: golden CRC is '%s', not a hex number (run `make golden`)\n", expect);
      return 1;
    }
    if (want != t.crc32) {
      std::fprintf(stderr, "pi_trace: CRC 0x%08lx differs from the golden 0x%08lx\n",
                   static_cast<unsigned long>(t.crc32), want);
      return 1;
    }
    std::printf("pi_trace: matches the golden CRC\n");
  }
  return 0;
}
