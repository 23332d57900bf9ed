#include "process/child_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

extern char** environ;

namespace stewart::sim {

ChildProcess::~ChildProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);  // nothing to save, and SIGTERM makes QEMU print a notice
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

bool ChildProcess::spawn(const char* const* argv, int stdin_fd, int stdout_fd,
                         std::initializer_list<int> close_in_child, std::string& error) {
  // A write to a child that has exited must become an error, not kill the runner.
  signal(SIGPIPE, SIG_IGN);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&fa, stdin_fd, 0);
  if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&fa, stdout_fd, 1);
  for (int fd : close_in_child) posix_spawn_file_actions_addclose(&fa, fd);
  const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    pid_ = -1;
    error = std::string("cannot start ") + argv[0] + ": " + std::strerror(rc);
    return false;
  }
  return true;
}

void ChildProcess::stop(int timeout_ms) {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int status = 0;
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    usleep(10000);
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

bool ChildProcess::exited() {
  int status = 0;
  if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
  return pid_ <= 0;
}

}  // namespace stewart::sim
