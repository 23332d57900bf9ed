// A program the PIL runner starts (an emulator), killed and reaped when this goes.
#pragma once

#include <sys/types.h>

#include <initializer_list>
#include <string>

namespace stewart::sim {

class ChildProcess {
 public:
  ChildProcess() = default;
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Starts argv[0] (searched on PATH) with its stdin and stdout on the given descriptors
  // (-1: this process's own), closing `close_in_child` there. False with the reason.
  bool spawn(const char* const* argv, int stdin_fd, int stdout_fd, std::initializer_list<int> close_in_child,
             std::string& error);
  // True once it has exited (checked without waiting).
  bool exited();
  // Asks it to stop (SIGTERM: QEMU then flushes its drives, as a flash file needs), waits
  // for it, and kills it if it has not gone after `timeout_ms`.
  void stop(int timeout_ms);

 private:
  pid_t pid_ = -1;
};

}  // namespace stewart::sim
