#include "fastloop/pi_trace.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using stewart::fastloop::format_pi_trace_report;
using stewart::fastloop::PiTrace;
using stewart::fastloop::run_pi_trace;

TEST(PiTrace, IsAPureFunctionOfTheStepCount) {
  const PiTrace a = run_pi_trace(50'000);
  const PiTrace b = run_pi_trace(50'000);
  EXPECT_EQ(a.crc32, b.crc32);
  EXPECT_EQ(a.steps, 50'000U);
  EXPECT_NE(run_pi_trace(50'001).crc32, a.crc32);
}

TEST(PiTrace, ExercisesBothTrackingAndSaturation) {
  const PiTrace t = run_pi_trace(stewart::fastloop::kPiTraceSteps);
  // The trace is only worth its CRC if it covers both regimes: between 5 % and 50 % of the
  // steps saturated (the saturation phase alone is a quarter of the run).
  EXPECT_GT(t.saturated_steps, t.steps / 20U);
  EXPECT_LT(t.saturated_steps, t.steps / 2U);
}

TEST(PiTrace, MatchesTheCommittedGolden) {
  const PiTrace t = run_pi_trace(stewart::fastloop::kPiTraceSteps);
  const unsigned long golden = std::strtoul(STEWART_PI_TRACE_GOLDEN_TEXT, nullptr, 16);
  EXPECT_EQ(t.crc32, golden) << "tests/golden/pi_trace.txt is stale or the arithmetic changed";
}

TEST(PiTraceReport, FormatsPassAndFail) {
  const PiTrace t{1200000U, 0x95d875a4U, 7U};
  char buf[96];
  const std::size_t n = format_pi_trace_report(t, 0x95d875a4U, buf, sizeof buf);
  EXPECT_EQ(std::string(buf), "pi_trace steps=1200000 crc32=0x95d875a4 golden=0x95d875a4 selftest=pass\n");
  EXPECT_EQ(n, std::strlen(buf));
  format_pi_trace_report(t, 0x12345678U, buf, sizeof buf);
  EXPECT_EQ(std::string(buf), "pi_trace steps=1200000 crc32=0x95d875a4 golden=0x12345678 selftest=FAIL\n");
  const PiTrace zero{0U, 0U, 0U};
  format_pi_trace_report(zero, 0U, buf, sizeof buf);
  EXPECT_EQ(std::string(buf), "pi_trace steps=0 crc32=0x00000000 golden=0x00000000 selftest=pass\n");
}

TEST(PiTraceReport, TooSmallBufferGivesEmptyStringAndNoOverrun) {
  const PiTrace t{1200000U, 0x95d875a4U, 7U};
  char buf[40];
  std::memset(buf, 'x', sizeof buf);
  EXPECT_EQ(format_pi_trace_report(t, 1U, buf, 20), 0U);
  EXPECT_EQ(buf[0], '\0');
  for (std::size_t i = 20; i < sizeof buf; ++i) EXPECT_EQ(buf[i], 'x') << "wrote past the size";
  EXPECT_EQ(format_pi_trace_report(t, 1U, nullptr, 10), 0U);
  EXPECT_EQ(format_pi_trace_report(t, 1U, buf, 0), 0U);
}

}  // namespace
