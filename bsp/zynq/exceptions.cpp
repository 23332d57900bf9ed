#include "exceptions.hpp"

#include <cstddef>

#include "protocol/text_writer.hpp"
#include "uart.hpp"

extern "C" {
stewart::bsp::zynq::FaultRecord zynq_fault_record;
volatile std::uint32_t zynq_probe_active = 0;
volatile std::uint32_t zynq_probe_faulted = 0;
}

namespace stewart::bsp::zynq {

const char* to_string(ExceptionKind k) noexcept {
  switch (k) {
    case ExceptionKind::none: return "none";
    case ExceptionKind::undefined: return "undefined_instruction";
    case ExceptionKind::svc: return "supervisor_call";
    case ExceptionKind::prefetch_abort: return "prefetch_abort";
    case ExceptionKind::data_abort: return "data_abort";
    case ExceptionKind::fiq: return "fiq";
  }
  return "unknown";
}

}  // namespace stewart::bsp::zynq

extern "C" [[noreturn]] void zynq_exception(std::uint32_t kind, stewart::bsp::zynq::FaultRecord* record) {
  using namespace stewart::bsp::zynq;
  zynq_drives_off();
  record->kind = static_cast<ExceptionKind>(kind);
  std::uint32_t far = 0, fsr = 0;
  if (record->kind == ExceptionKind::data_abort) {
    asm volatile("mrc p15, 0, %0, c6, c0, 0" : "=r"(far));  // DFAR
    asm volatile("mrc p15, 0, %0, c5, c0, 0" : "=r"(fsr));  // DFSR
  } else if (record->kind == ExceptionKind::prefetch_abort) {
    asm volatile("mrc p15, 0, %0, c6, c0, 2" : "=r"(far));  // IFAR
    asm volatile("mrc p15, 0, %0, c5, c0, 1" : "=r"(fsr));  // IFSR
  }
  record->fault_address = far;
  record->fault_status = fsr;

  char line[160];
  stewart::protocol::TextWriter w(line, sizeof line);
  w.text("\nfault: exception=")
      .text(to_string(record->kind))
      .text(" pc=")
      .hex32(record->pc)
      .text(" lr=")
      .hex32(record->lr)
      .text(" sp=")
      .hex32(record->sp)
      .text(" address=")
      .hex32(far)
      .text(" status=")
      .hex32(fsr)
      .text(" drives=off\n");
  Uart(kUart1Base).write(line, w.finish());
  for (;;) asm volatile("wfi");
}
