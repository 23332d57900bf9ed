// The Zynq image's boot report as the QEMU tests read it: the text it writes on UART1 up to
// the end of the tick check's line, after which UART1 carries the link.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "pil/qemu_process.hpp"

namespace stewart::sim {

// Reads until the "tick_irq " line is complete (or `limit_s` passes). Returns the offset of
// that line in `text`, or npos; a QEMU that stopped answering also gives npos, and `error`.
inline std::size_t read_boot_report(QemuProcess& q, std::string& text, std::string& error, int limit_s = 120) {
  std::uint8_t buf[512];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(limit_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const long n = q.receive(buf, sizeof buf, 1000);
    if (n < 0) {
      error = q.error();
      return std::string::npos;
    }
    text.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
    const std::size_t tick = text.find("tick_irq ");
    if (tick != std::string::npos && text.find('\n', tick) != std::string::npos) return tick;
  }
  error = "no tick check in the boot report:\n" + text;
  return std::string::npos;
}

}  // namespace stewart::sim
