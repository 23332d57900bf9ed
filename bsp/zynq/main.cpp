// Zynq bare-metal entry point. For now it runs the self tests (the fixed-point PI golden
// trace, then the slow loop) and reports them on UART1; the loops join here later.
#include "fastloop/pi_trace.hpp"
#include "params/profile.hpp"
#include "runtime/selftest.hpp"
#include "uart.hpp"

extern "C" int main() {
  stewart::bsp::zynq::Uart console(stewart::bsp::zynq::kUart1Base);
  console.enable();
  const char banner[] = "stewart_fw zynq: fixed-point self test\n";
  console.write(banner, sizeof banner - 1);
  const auto trace = stewart::fastloop::run_pi_trace(stewart::fastloop::kPiTraceSteps);
  char line[96];
  const std::size_t n =
      stewart::fastloop::format_pi_trace_report(trace, STEWART_PI_TRACE_GOLDEN, line, sizeof line);
  console.write(line, n);
  const auto slow = stewart::runtime::run_slow_loop_selftest(stewart::params::kDefault);
  const std::size_t m = stewart::runtime::format_slow_loop_report(slow, line, sizeof line);
  console.write(line, m);
  for (;;) {
    asm volatile("wfi");
  }
}
