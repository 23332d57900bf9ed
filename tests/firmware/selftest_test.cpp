#include "runtime/selftest.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "support/alloc_guard.hpp"

namespace {

using namespace stewart;

TEST(SlowLoopSelfTest, PassesForBothProfiles) {
  for (const params::Profile* p : {&params::kDefault, &params::kPaper}) {
    const runtime::SlowLoopSelfTest t = runtime::run_slow_loop_selftest(*p);
    EXPECT_TRUE(t.fk_ok) << p->name;
    EXPECT_TRUE(t.lqr_ok) << p->name;
    EXPECT_TRUE(t.ekf_ok) << p->name;
    EXPECT_TRUE(t.control_ok) << p->name;
    EXPECT_TRUE(t.pass()) << p->name;
    EXPECT_LE(t.fk_iterations, 10U);
    EXPECT_LE(t.fk_error_nm, 1U);
  }
}

TEST(SlowLoopSelfTest, ReportsFailuresByName) {
  params::Profile broken = params::kDefault;
  broken.control.input_weight[2] = -1.0;  // O not positive definite: no LQR design
  const runtime::SlowLoopSelfTest t = runtime::run_slow_loop_selftest(broken);
  EXPECT_FALSE(t.lqr_ok);
  EXPECT_FALSE(t.pass());
  char line[128];
  ASSERT_GT(runtime::format_slow_loop_report(t, line, sizeof line), 0U);
  EXPECT_NE(std::string(line).find("selftest=FAIL"), std::string::npos) << line;
}

TEST(SlowLoopSelfTest, ReportFormat) {
  const runtime::SlowLoopSelfTest t{true, 4U, 0U, true, 13U, true, true};
  char line[128];
  const std::size_t n = runtime::format_slow_loop_report(t, line, sizeof line);
  EXPECT_EQ(std::string(line),
            "slow_loop fk_iterations=4 fk_error_nm=0 lqr_iterations=13 ekf=ok control=ok selftest=pass\n");
  EXPECT_EQ(n, std::strlen(line));
  EXPECT_EQ(runtime::format_slow_loop_report(t, line, 10), 0U);
  EXPECT_EQ(line[0], '\0');
}

TEST(SlowLoopSelfTest, AllocatesNothing) {
  test::AllocGuard guard;
  EXPECT_TRUE(runtime::run_slow_loop_selftest(params::kDefault).pass());
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
