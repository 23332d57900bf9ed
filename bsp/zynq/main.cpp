// Zynq bare-metal board image: the Firmware object on the hardware of docs/hardware.md.
//
//   boot        self tests (fixed-point PI trace, the slow loop on this FPU), reported on
//               UART1 as text; the PL I/O block probed; GIC, tick and UARTs set up; the
//               tick checked over its first periods; from then on UART1 is the link.
//   interrupt   the 1 kHz tick: the PL I/O block's strobe (IRQ_F2P[0]) when the block is
//               there, so that the codes are fresh (docs/pl_io.md), the private timer
//               otherwise (QEMU); ADC codes from the PL, on_tick, duties and the watchdog
//               kick to the PL. A block with the fast loop in the fabric (STATUS bit 8)
//               steps it itself: the tick reads its results and posts the setpoint, the
//               tuning and the run and clear requests (pl_fast_loop.hpp) instead of
//               stepping the C++ fast loop. UART0 (IMU) and UART1 (link): FIFOs <-> rings.
//   main loop   IMU and link bytes to the firmware, run_pending, link bytes out, one step
//               of a parameter save to the QSPI flash; WFI when there is nothing to do.
//
// Parameters and the signing key live in two slots of the QSPI flash (qspi.hpp,
// runtime/slot_store.hpp), loaded at boot. The link on UART1 is a serial cable, a local line:
// the key is provisioned over it (provision_key, docs/protocol.md) while the platform has
// none.
// Without the PL I/O block (no bitstream, or QEMU) the tick still runs, on codes of 0:
// every potentiometer reads open and the firmware keeps the drives off, as it should.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "exceptions.hpp"
#include "gic.hpp"
#include "params/board_zynq.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"
#include "pl_fast_loop.hpp"
#include "pl_io.hpp"
#include "probe.hpp"
#include "qspi.hpp"
#include "protocol/text_writer.hpp"
#include "runtime/firmware.hpp"
#include "runtime/selftest.hpp"
#include "runtime/slot_store.hpp"
#include "runtime/tick_path.hpp"
#include "timers.hpp"
#include "uart.hpp"
#include "uart_irq.hpp"

namespace {

using namespace stewart;
using namespace stewart::bsp::zynq;
constexpr const params::ZynqBoard& kBoard = params::kZynqBoard;

// The tick self check: this many periods, their mean within kCheckTolerance of nominal on
// the global timer (both timers share a clock, so only a wrong load value moves it).
constexpr std::uint32_t kCheckTicks = 20;
constexpr std::uint32_t kCheckTolerancePercent = 5;
constexpr std::uint32_t kCheckSpin = 200'000'000U;

std::uint32_t global_now(void*) { return GlobalTimer::now(); }

STEWART_TICK_DATA runtime::Firmware g_firmware(params::kDefault, runtime::Clock{global_now, nullptr,
                                                                                kBoard.private_timer_hz / 1'000'000U});
Qspi g_qspi(kBoard.qspi_baud_div_code, kBoard.qspi_flash_bytes);
runtime::SlotStore g_store(runtime::SlotLayout{
    {kBoard.qspi_flash_bytes - 2U * kBoard.qspi_sector_bytes, kBoard.qspi_flash_bytes - kBoard.qspi_sector_bytes},
    kBoard.qspi_sector_bytes,
    kBoard.qspi_page_bytes});
bool g_qspi_present = false;
STEWART_TICK_DATA IrqUart g_imu(kUart0Base);
STEWART_TICK_DATA IrqUart g_link(kUart1Base);
bool g_pl_present = false;
bool g_pl_fast_loop = false;  // the PL steps the fast loop (PlFastLoop), not the CPU
STEWART_TICK_DATA std::atomic<std::uint32_t> g_ticks{0};
STEWART_TICK_DATA std::atomic<std::uint32_t> g_spurious{0};

STEWART_TICK_CODE void on_tick() noexcept {
  runtime::TickInputs in{};
  const bool pl = g_pl_present;  // the tick's source and its I/O: the PL's, or none (QEMU)
  if (pl) {
    PlIo::acknowledge_tick();
    PlIo::read_codes(in.adc_code);
  } else {
    PrivateTimer::acknowledge();
  }
  const runtime::TickOutputs out = g_firmware.on_tick(in);
  if (pl) PlIo::write(out.duty_q15, out.drives_enabled);
  g_ticks.store(g_ticks.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
}

void say(Uart& console, protocol::TextWriter& w, char* line) {
  const std::size_t n = w.finish();
  console.write(line, n);
}

// The boot self tests, reported; false if either failed (the image then keeps the drives
// off and does not start the loops).
bool self_tests(Uart& console) {
  char report[256];
  const runtime::BootSelfTest t =
      runtime::run_boot_selftests(params::kDefault, STEWART_PI_TRACE_GOLDEN, report, sizeof report);
  console.write(report, t.length);
  return t.pass;
}

const char* to_string(runtime::SlotLoad r) {
  switch (r) {
    case runtime::SlotLoad::ok: return "ok";
    case runtime::SlotLoad::empty: return "empty";
    case runtime::SlotLoad::corrupt: return "corrupt";
    case runtime::SlotLoad::flash_error: return "flash_error";
  }
  return "unknown";
}

// The parameters from the QSPI flash into the firmware, reported.
void load_params(Uart& console) {
  const std::uint32_t id = g_qspi.init();
  g_qspi_present = id != 0U;
  runtime::SlotLoad slots = runtime::SlotLoad::flash_error;
  runtime::ImageLoad load = runtime::ImageLoad::missing;
  if (g_qspi_present) {
    const std::uint8_t* image = nullptr;
    std::size_t n = 0;
    slots = g_store.load(g_qspi, image, n);
    if (slots == runtime::SlotLoad::ok) {
      load = g_firmware.load_params(image, n);
    } else {
      load = slots == runtime::SlotLoad::corrupt ? runtime::ImageLoad::corrupt : runtime::ImageLoad::missing;
      g_firmware.no_params(load);
    }
  } else {
    g_firmware.no_params(runtime::ImageLoad::missing);
  }
  char line[160];
  protocol::TextWriter w(line, sizeof line);
  w.text("params qspi_id=")
      .hex32(id)
      .text(" slots=")
      .text(g_qspi_present ? to_string(slots) : "absent")
      .text(" slot=")
      .decimal(static_cast<std::uint32_t>(g_store.newest_slot() + 1))
      .text(" seq=")
      .decimal(g_store.newest_sequence())
      .text(" load=")
      .text(runtime::to_string(load))
      .text(" key=")
      .text(g_firmware.has_key() ? "present" : "none")
      .text("\n");
  say(console, w, line);
}

// One step of a parameter save: started when the firmware asks, answered when written.
bool step_save() {
  std::size_t n = 0;
  const std::uint8_t* image = g_firmware.save_request(n);
  if (image != nullptr && !g_store.saving() && (!g_qspi_present || !g_store.begin_save(image, n))) {
    g_firmware.save_done(false);
    return true;
  }
  if (!g_store.saving()) return false;
  const runtime::SlotStore::Progress p = g_store.poll(g_qspi);
  if (p == runtime::SlotStore::Progress::done || p == runtime::SlotStore::Progress::failed) {
    g_firmware.save_done(p == runtime::SlotStore::Progress::done);
  }
  return true;
}

// The first kCheckTicks periods of the tick, timed on the global timer.
bool check_tick(Uart& console) {
  const std::uint32_t nominal = kBoard.private_timer_hz / static_cast<std::uint32_t>(params::kFastLoop.tick_hz);
  const std::uint32_t start = g_ticks.load(std::memory_order_acquire);
  std::uint32_t t_first = 0, seen = start;
  std::uint32_t spin = 0;
  for (; spin < kCheckSpin && seen - start < kCheckTicks + 1U; ++spin) {
    const std::uint32_t now = g_ticks.load(std::memory_order_acquire);
    if (now != seen && now - start == 1U) t_first = GlobalTimer::now();
    seen = now;
  }
  const std::uint32_t elapsed = GlobalTimer::now() - t_first;
  const std::uint32_t period = (seen - start) > 1U ? elapsed / (seen - start - 1U) : 0U;
  char line[160];
  protocol::TextWriter w(line, sizeof line);
  const std::uint32_t slack = nominal / 100U * kCheckTolerancePercent;
  const bool ok = seen - start >= kCheckTicks + 1U && period + slack >= nominal && period <= nominal + slack;
  w.text("tick_irq ticks=")
      .decimal(seen - start)
      .text(" period_counts=")
      .decimal(period)
      .text(" nominal=")
      .decimal(nominal)
      .text(" pl_io=")
      .text(g_pl_present ? "present" : "absent")
      .text(" fast_loop=")
      .text(g_pl_fast_loop ? "fabric" : "cpu")
      .text(" faults=")
      .hex32(g_firmware.faults())
      .text(ok ? " selftest=pass\n" : " selftest=FAIL\n");
  say(console, w, line);
  return ok;
}

}  // namespace

extern "C" void zynq_drives_off() {
  if (g_pl_present) PlIo::drives_off();
  if (g_pl_fast_loop) PlFastLoop::hand_back();
}

extern "C" STEWART_TICK_CODE void zynq_irq() {
  const std::uint32_t iar = Gic::acknowledge();
  const std::uint32_t id = iar & 0x3FFU;
  if (id == kIrqSpurious) {
    g_spurious.store(g_spurious.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
    return;  // no end of interrupt for a spurious one
  }
  if (id == kIrqPrivateTimer || id == kIrqPlTick) {
    on_tick();
  } else if (id == kIrqUart0) {
    g_imu.on_interrupt();
  } else if (id == kIrqUart1) {
    g_link.on_interrupt();
  }
  Gic::end(iar);
}

extern "C" int main() {
  GlobalTimer::start();
  Uart console(kUart1Base);
  console.configure(UartDivisors{kBoard.uart_cd, kBoard.uart_bdiv});
  const char banner[] = "stewart_fw zynq: boot\n";
  console.write(banner, sizeof banner - 1);
  if (!self_tests(console)) {
    const char stop[] = "stewart_fw zynq: self test failed, drives stay off\n";
    console.write(stop, sizeof stop - 1);
    return 0;
  }

  g_firmware.set_local_provisioning(true);
  load_params(console);

  std::uint32_t id = 0;
  g_pl_present = probe_read32(kPlIoBase + PlIo::kId, id) && id == PlIo::kExpectedId;
  if (g_pl_present) PlIo::configure(kBoard.pl_clock_hz / kBoard.pwm_hz, kBoard.watchdog_us);
  // A block with the fast loop in the fabric steps it; the CPU's step stays for a block
  // without it and for QEMU (no block at all).
  g_pl_fast_loop = g_pl_present && PlFastLoop::present();
  if (g_pl_fast_loop) g_firmware.set_fast_stepper(runtime::FastStepper{&PlFastLoop::step, nullptr});

  Gic::init();
  if (g_pl_present) {
    // The PL's strobe is the tick, raised as the fabric's step of it ends: its codes are
    // 11-37 us old at each interrupt.
    PlIo::acknowledge_tick();
    Gic::level_high(kIrqPlTick);
    Gic::enable(kIrqPlTick);
  } else {
    Gic::enable(kIrqPrivateTimer);
    PrivateTimer::start_periodic(kBoard.private_timer_hz / static_cast<std::uint32_t>(params::kFastLoop.tick_hz));
  }
  Gic::enable(kIrqUart0);
  Gic::enable(kIrqUart1);
  asm volatile("cpsie i" ::: "memory");
  if (!check_tick(console)) return 0;

  g_imu.start(UartDivisors{kBoard.uart_cd, kBoard.uart_bdiv});
  g_link.start(UartDivisors{kBoard.uart_cd, kBoard.uart_bdiv});
  std::uint8_t buf[256];
  for (;;) {
    bool busy = false;
    for (std::size_t n; (n = g_imu.read(buf, sizeof buf)) > 0; busy = true) g_firmware.on_imu_bytes(buf, n);
    for (std::size_t n; (n = g_link.read(buf, sizeof buf)) > 0; busy = true) g_firmware.on_link_bytes(buf, n);
    if (g_firmware.slow_step_due()) {
      g_firmware.run_pending();
      busy = true;
    }
    for (std::size_t n; (n = g_firmware.take_link_bytes(buf, sizeof buf)) > 0; busy = true) g_link.write(buf, n);
    if (step_save()) busy = true;
    if (!busy) {
      // Sleep until an interrupt, without missing one that lands between the check and WFI.
      asm volatile("cpsid i" ::: "memory");
      if (!g_firmware.slow_step_due() && !g_imu.rx_pending() && !g_link.rx_pending()) asm volatile("wfi");
      asm volatile("cpsie i" ::: "memory");
    }
  }
}
