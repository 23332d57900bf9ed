// Counting checks: the exhaustive tests make tens of millions of comparisons, too many for
// one gtest assertion each. Every comparison is counted here; a mismatch is reported
// through gtest (in full for the first 20 per process). main() prints the total, and the
// suite fails if it ran fewer checks than the exhaustiveness it promises.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace fxtest {

std::uint64_t& check_count();
int& reported_failures();

inline void report(const char* what, long long got, long long want, const std::string& context) {
  if (reported_failures()++ < 20) {
    ADD_FAILURE() << what << ": got " << got << ", want " << want << " (" << context << ")";
  } else {
    ADD_FAILURE() << "(further mismatches not shown)";
  }
}

// Records one check. The context is an expression evaluated only on a mismatch, so the
// passing path costs a compare and an increment.
#define FX_CHECK_EQ(got, want, context)                                            \
  do {                                                                             \
    const long long fx_got_ = static_cast<long long>(got);                         \
    const long long fx_want_ = static_cast<long long>(want);                       \
    ++::fxtest::check_count();                                                     \
    if (fx_got_ != fx_want_) ::fxtest::report(#got, fx_got_, fx_want_, (context)); \
  } while (0)

}  // namespace fxtest
