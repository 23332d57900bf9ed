// NI myRIO-1900 entry point (NI Linux Real-Time). For now it runs the self tests (the
// fixed-point PI golden trace, then the slow loop) and reports them; the real-time loop, FPGA I/O, IMU and link join
// here in later steps.
//   stewart_fw --selftest   run the self test, print the report, exit 0 on pass
#include <unistd.h>

#include <cstring>

#include "fastloop/pi_trace.hpp"
#include "params/profile.hpp"
#include "runtime/selftest.hpp"

namespace {
void write_all(int fd, const char* s, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, s, n);
    if (k <= 0) return;
    s += k;
    n -= static_cast<std::size_t>(k);
  }
}
void say(int fd, const char* s) { write_all(fd, s, std::strlen(s)); }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--selftest") != 0) {
    say(2, "usage: stewart_fw --selftest\n"
           "  (the control loop is not in this build yet; --selftest checks the fixed-point\n"
           "   arithmetic of this CPU against the golden trace)\n");
    return 2;
  }
  const auto trace = stewart::fastloop::run_pi_trace(stewart::fastloop::kPiTraceSteps);
  char line[96];
  const std::size_t n =
      stewart::fastloop::format_pi_trace_report(trace, STEWART_PI_TRACE_GOLDEN, line, sizeof line);
  write_all(1, line, n);
  const auto slow = stewart::runtime::run_slow_loop_selftest(stewart::params::kDefault);
  const std::size_t m = stewart::runtime::format_slow_loop_report(slow, line, sizeof line);
  write_all(1, line, m);
  return trace.crc32 == STEWART_PI_TRACE_GOLDEN && slow.pass() ? 0 : 1;
}
