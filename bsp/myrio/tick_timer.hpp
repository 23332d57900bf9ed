// The tick thread's clock: absolute CLOCK_MONOTONIC deadlines one period apart, and how late
// each wake-up came. Shared by the firmware's tick (board_loop.cpp) and the bench check's
// lateness measurement (bench_check.cpp), so the check measures the loop the board runs.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

namespace stewart::bsp::myrio {

class TickTimer {
 public:
  explicit TickTimer(long period_ns) noexcept : period_ns_(period_ns) {}

  void start() noexcept { clock_gettime(CLOCK_MONOTONIC, &next_); }

  // Sleeps until the next deadline and returns how many ns after it the thread woke. A
  // wake-up a whole period late sets `overrun` and restarts the deadlines from now: no
  // burst of catch-up ticks.
  std::uint32_t wait(bool& overrun) noexcept {
    next_.tv_nsec += period_ns_;
    while (next_.tv_nsec >= 1'000'000'000L) {
      next_.tv_nsec -= 1'000'000'000L;
      ++next_.tv_sec;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long late = (now.tv_sec - next_.tv_sec) * 1'000'000'000LL + (now.tv_nsec - next_.tv_nsec);
    overrun = late > period_ns_;
    if (overrun) next_ = now;
    if (late <= 0) return 0;
    return late > 0xFFFFFFFFLL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(late);
  }

 private:
  long period_ns_;
  timespec next_{};
};

}  // namespace stewart::bsp::myrio
