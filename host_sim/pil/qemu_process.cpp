#include "pil/qemu_process.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace stewart::sim {

QemuProcess::~QemuProcess() {
  if (to_qemu_ >= 0) close(to_qemu_);
  if (from_qemu_ >= 0) close(from_qemu_);
}

bool QemuProcess::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool QemuProcess::start(const std::string& image, bool icount, const std::vector<std::string>& extra) {
  if (access(image.c_str(), R_OK) != 0) return fail("cannot read the image '" + image + "'");
  int in[2], out[2];
  if (pipe(in) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
  if (pipe(out) != 0) {
    close(in[0]);
    close(in[1]);
    return fail(std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<const char*> argv = {"qemu-system-arm",
                                   "-M",
                                   "xilinx-zynq-a9",
                                   "-display",
                                   "none",
                                   "-monitor",
                                   "none",
                                   "-serial",
                                   "null",
                                   "-serial",
                                   "chardev:uart1",
                                   "-chardev",
                                   "stdio,id=uart1,signal=off"};
  for (const std::string& a : extra) argv.push_back(a.c_str());
  argv.insert(argv.end(), {"-kernel", image.c_str()});
  if (icount) argv.insert(argv.end(), {"-icount", "shift=0"});
  argv.push_back(nullptr);
  std::string why;
  const bool started = child_.spawn(argv.data(), in[0], out[1], {in[0], in[1], out[0], out[1]}, why);
  close(in[0]);
  close(out[1]);
  to_qemu_ = in[1];
  from_qemu_ = out[0];
  return started || fail(why);
}

bool QemuProcess::send(const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = write(to_qemu_, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return fail("the image stopped reading (QEMU exited?)");
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

long QemuProcess::receive(std::uint8_t* out, std::size_t size, int timeout_ms) {
  for (;;) {
    pollfd p{from_qemu_, POLLIN, 0};
    const int ready = poll(&p, 1, timeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return 0;
    const ssize_t n = read(from_qemu_, out, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      fail("QEMU exited");
      return -1;
    }
    return static_cast<long>(n);
  }
}

}  // namespace stewart::sim
