// One program on the FPGA at a time: the firmware and the bench check both take an exclusive
// flock on the same file before they open the FPGA, since opening resets the personality and
// would take the outputs from under a firmware that is driving the legs. The lock goes with
// the process (a crash releases it), and the file is left in place.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

namespace stewart::bsp::myrio {

class InstanceLock {
 public:
  InstanceLock() = default;
  ~InstanceLock() {
    if (fd_ >= 0) close(fd_);
  }
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

  bool take(const char* path, const char*& error) noexcept {
    fd_ = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      error = "cannot open the lock file (--lock PATH)";
      return false;
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      error = errno == EWOULDBLOCK
                  ? "another stewart_fw holds the FPGA (opening it would reset the outputs under it): stop it first "
                    "(/etc/init.d/stewart_fw stop)"
                  : "cannot lock the lock file";
      close(fd_);
      fd_ = -1;
      return false;
    }
    return true;
  }

 private:
  int fd_ = -1;
};

}  // namespace stewart::bsp::myrio
