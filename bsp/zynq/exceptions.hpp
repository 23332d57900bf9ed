// What the startup code does with an exception nothing expects (an undefined instruction,
// an abort outside a probe, a supervisor call, an FIQ): startup.S saves the interrupted
// registers here and calls zynq_exception, which takes the drives off, reports on UART1
// and stops. The record stays in RAM for a debugger; no watchdog kick follows, so the PL
// keeps the drives off even if the report could not be sent.
#pragma once

#include <cstdint>

namespace stewart::bsp::zynq {

enum class ExceptionKind : std::uint32_t {
  none = 0,
  undefined = 1,
  svc = 2,
  prefetch_abort = 3,
  data_abort = 4,
  fiq = 5
};

struct FaultRecord {
  std::uint32_t r[12];   // r0-r11
  std::uint32_t sp, lr;  // of the interrupted (System mode) code
  std::uint32_t pc;      // the instruction that faulted
  std::uint32_t cpsr;    // its mode and flags
  ExceptionKind kind;
  std::uint32_t fault_address;  // DFAR / IFAR for aborts
  std::uint32_t fault_status;   // DFSR / IFSR
};

const char* to_string(ExceptionKind k) noexcept;

}  // namespace stewart::bsp::zynq

extern "C" {
extern stewart::bsp::zynq::FaultRecord zynq_fault_record;
[[noreturn]] void zynq_exception(std::uint32_t kind, stewart::bsp::zynq::FaultRecord* record);
// Each image's way to take the drives off at once (safe from any mode, interrupts masked).
void zynq_drives_off();
// Each image's interrupt handler (startup.S calls it on the IRQ stack).
void zynq_irq();
}
