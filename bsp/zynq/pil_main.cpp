// Zynq processor-in-the-loop entry point (the zynq-pil build). QEMU does not emulate the PL
// I/O block, so the host plant takes its place on UART1 (bsp/common/pil_shell.hpp). The
// costs in each ActuatorFrame are the firmware's own TaskStats on the private timer: under
// QEMU with -icount shift=0, ten instructions per count.
#include <cstddef>
#include <cstdint>

#include "exceptions.hpp"
#include "gic.hpp"
#include "params/board_zynq.hpp"
#include "params/profile.hpp"
#include "pil_shell.hpp"
#include "runtime/firmware.hpp"
#include "runtime/tick_path.hpp"
#include "timers.hpp"
#include "uart.hpp"

namespace {

using namespace stewart;
using bsp::zynq::PrivateTimer;

// QEMU's private timer: 100 counts per microsecond of virtual time.
constexpr std::uint32_t kTimerCountsPerUs = 100;

std::uint32_t timer_now(void*) { return PrivateTimer::now(); }

STEWART_TICK_DATA runtime::Firmware g_firmware(params::kDefault, runtime::Clock{timer_now, nullptr, kTimerCountsPerUs});
bsp::zynq::Uart g_uart(bsp::zynq::kUart1Base);
bsp::PilShell<bsp::zynq::Uart> g_shell(g_firmware, g_uart);

}  // namespace

// No interrupt is enabled in the PIL image: the host paces it. One that arrives anyway is
// acknowledged and ended so that it cannot repeat.
extern "C" STEWART_TICK_CODE void zynq_irq() {
  const std::uint32_t iar = bsp::zynq::Gic::acknowledge();
  if ((iar & 0x3FFU) != bsp::zynq::kIrqSpurious) bsp::zynq::Gic::end(iar);
}

// Nothing drives anything here: the host stops getting ActuatorFrames and says so.
extern "C" void zynq_drives_off() {}

extern "C" int main() {
  PrivateTimer::start_free_running();
  // A lab image: the host plant drives it and signs nothing it need not.
  g_firmware.set_insecure(true);
  // QEMU holds back what the host sent before the receiver is on, and a FIFO reset would
  // drop it: the host waits for the announcement.
  g_uart.configure(bsp::zynq::UartDivisors{params::kZynqBoard.uart_cd, params::kZynqBoard.uart_bdiv});
  g_shell.announce();
  std::uint8_t buf[64];
  for (;;) {
    const std::size_t n = g_uart.read(buf, sizeof buf);
    g_shell.take(buf, n);
  }
}
