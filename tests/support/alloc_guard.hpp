// Counts heap allocations made while a guard is active on this thread. The test binary
// that links alloc_guard.cpp replaces operator new/delete and (outside sanitizer builds,
// whose runtime owns malloc) malloc, calloc and realloc.
//
//   { stewart::test::AllocGuard guard; firmware_call(); EXPECT_EQ(guard.count(), 0); }
#pragma once

#include <cstdint>

namespace stewart::test {

class AllocGuard {
 public:
  AllocGuard();
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;
  // Allocations seen since this guard started.
  std::uint64_t count() const;
  // Whether malloc itself is watched in this build (false under ASan).
  static bool watches_malloc();

 private:
  std::uint64_t start_;
  bool was_active_;
};

}  // namespace stewart::test
