#include <gtest/gtest.h>

#include <cstdio>

#include "check_count.hpp"

namespace fxtest {
std::uint64_t& check_count() {
  static std::uint64_t n = 0;
  return n;
}
int& reported_failures() {
  static int n = 0;
  return n;
}
}  // namespace fxtest

namespace {
// What the suite promises: at least five million checks when every test runs.
constexpr std::uint64_t kMinimumChecks = 5'000'000U;
}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const bool filtered = ::testing::GTEST_FLAG(filter) != "*";
  const int rc = RUN_ALL_TESTS();
  const std::uint64_t n = fxtest::check_count();
  std::printf("fixedpoint: %llu checks run\n", static_cast<unsigned long long>(n));
  if (!filtered && n < kMinimumChecks) {
    std::printf("fixedpoint: FAILED, fewer than %llu checks\n", static_cast<unsigned long long>(kMinimumChecks));
    return 1;
  }
  return rc;
}
