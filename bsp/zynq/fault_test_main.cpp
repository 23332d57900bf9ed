// A test image for the exception path (not for a board): it boots like the real one, then
// loads from 0xC0000000, which the translation table leaves unmapped. The data abort must
// end in zynq_exception's report on UART1, with the drives off and the address named.
#include <cstdint>

#include "exceptions.hpp"
#include "uart.hpp"

extern "C" void zynq_drives_off() {
  const char s[] = "fault_test: drives off\n";
  stewart::bsp::zynq::Uart(stewart::bsp::zynq::kUart1Base).write(s, sizeof s - 1);
}

extern "C" void zynq_irq() {}  // no interrupt is enabled here

extern "C" int main() {
  stewart::bsp::zynq::Uart console(stewart::bsp::zynq::kUart1Base);
  console.enable();
  const char s[] = "fault_test: loading from an unmapped address\n";
  console.write(s, sizeof s - 1);
  const std::uint32_t v = *reinterpret_cast<volatile std::uint32_t*>(0xC0000000U);
  const char t[] = "fault_test: the load returned (no abort)\n";
  console.write(t, sizeof t - 1);
  return static_cast<int>(v);
}
