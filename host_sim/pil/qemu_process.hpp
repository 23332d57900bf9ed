// qemu-system-arm -M xilinx-zynq-a9 running a bare-metal image, with UART1 on a pair of
// pipes (UART0 unused): start, write bytes to the image, read what it sends with a timeout.
// With icount, the private and global timers count instructions (pil/qemu_target.hpp).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace stewart::sim {

class QemuProcess {
 public:
  QemuProcess() = default;
  ~QemuProcess();
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;

  // False with error() if the image is unreadable or QEMU cannot be started.
  bool start(const std::string& image, bool icount);
  bool send(const std::uint8_t* data, std::size_t n);
  // Up to `size` bytes; 0 after timeout_ms without any, -1 when QEMU has gone (error() why).
  long receive(std::uint8_t* out, std::size_t size, int timeout_ms);
  const std::string& error() const { return error_; }

 private:
  bool fail(const std::string& why);
  pid_t pid_ = -1;
  int to_qemu_ = -1;
  int from_qemu_ = -1;
  std::string error_;
};

}  // namespace stewart::sim
