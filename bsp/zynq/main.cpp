// Zynq bare-metal entry point. For now it runs the fixed-point self test (the PI golden
// trace) and reports it on UART1; the firmware loops join here in later steps.
#include "fastloop/pi_trace.hpp"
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
  for (;;) {
    asm volatile("wfi");
  }
}
