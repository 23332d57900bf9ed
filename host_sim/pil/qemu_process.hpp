// qemu-system-arm -M xilinx-zynq-a9 running a bare-metal image, with UART1 on a pair of
// pipes (UART0 unused): start, write bytes to the image, read what it sends with a timeout.
// With icount, the private and global timers count instructions (pil/qemu_target.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "process/child_process.hpp"
#include "pil/pil_link.hpp"

namespace stewart::sim {

class QemuProcess final : public PilLink {
 public:
  QemuProcess() = default;
  ~QemuProcess() override;
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;

  // False with error() if the image is unreadable or QEMU cannot be started. `extra`: more
  // arguments for QEMU (a flash file: -drive if=mtd,...).
  bool start(const std::string& image, bool icount, const std::vector<std::string>& extra = {});
  // Stops QEMU as a shutdown would (its drives flushed).
  void stop() { child_.stop(5000); }
  bool send(const std::uint8_t* data, std::size_t n) override;
  long receive(std::uint8_t* out, std::size_t size, int timeout_ms) override;
  const std::string& error() const override { return error_; }

 private:
  bool fail(const std::string& why);
  int to_qemu_ = -1;
  int from_qemu_ = -1;
  std::string error_;
  ChildProcess child_;
};

}  // namespace stewart::sim
