#include "pil/qemu_process.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace stewart::sim {

QemuProcess::~QemuProcess() {
  if (to_qemu_ >= 0) close(to_qemu_);
  if (from_qemu_ >= 0) close(from_qemu_);
  if (pid_ > 0) {
    kill(pid_, SIGKILL);  // nothing to save, and SIGTERM makes QEMU print a notice
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

bool QemuProcess::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool QemuProcess::start(const std::string& image, bool icount) {
  if (access(image.c_str(), R_OK) != 0) return fail("cannot read the image '" + image + "'");
  int in[2], out[2];
  if (pipe(in) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
  if (pipe(out) != 0) {
    close(in[0]);
    close(in[1]);
    return fail(std::string("pipe: ") + std::strerror(errno));
  }
  // A write to a QEMU that has exited must become an error here, not kill the caller.
  signal(SIGPIPE, SIG_IGN);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  for (int fd : {in[0], in[1], out[0], out[1]}) posix_spawn_file_actions_addclose(&fa, fd);
  const char* argv[] = {"qemu-system-arm", "-M", "xilinx-zynq-a9", "-display", "none", "-monitor", "none",
                        "-serial", "null", "-serial", "chardev:uart1", "-chardev", "stdio,id=uart1,signal=off",
                        "-kernel", image.c_str(), icount ? "-icount" : nullptr, "shift=0", nullptr};
  const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(in[0]);
  close(out[1]);
  to_qemu_ = in[1];
  from_qemu_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    return fail(std::string("cannot start qemu-system-arm: ") + std::strerror(rc));
  }
  return true;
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
