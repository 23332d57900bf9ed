#include "support/alloc_guard.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
thread_local bool g_active = false;
thread_local std::uint64_t g_count = 0;

inline void note() {
  if (g_active) ++g_count;
}
}  // namespace

namespace stewart::test {
AllocGuard::AllocGuard() : start_(g_count), was_active_(g_active) { g_active = true; }
AllocGuard::~AllocGuard() { g_active = was_active_; }
std::uint64_t AllocGuard::count() const { return g_count - start_; }
}  // namespace stewart::test

#if defined(__SANITIZE_ADDRESS__)
bool stewart::test::AllocGuard::watches_malloc() { return false; }
#else
bool stewart::test::AllocGuard::watches_malloc() { return true; }
// glibc's own entry points, so the replacements below can forward without recursion.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  note();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
#endif

void* operator new(std::size_t n) {
  note();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
