// A thread under SCHED_FIFO at a given priority, as the board's real-time threads run
// (board_loop.cpp) and the bench check measures them (bench_check.cpp).
#pragma once

#include <pthread.h>
#include <sched.h>

#include <cerrno>

namespace stewart::bsp::myrio {

inline bool start_fifo_thread(pthread_t& t, void* (*fn)(void*), void* arg, int priority, const char*& error) noexcept {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
  sched_param sp{};
  sp.sched_priority = priority;
  pthread_attr_setschedparam(&attr, &sp);
  const int rc = pthread_create(&t, &attr, fn, arg);
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    error = rc == EPERM ? "cannot start a SCHED_FIFO thread: run as root (or with CAP_SYS_NICE)"
                        : "cannot start the real-time threads";
    return false;
  }
  return true;
}

}  // namespace stewart::bsp::myrio
