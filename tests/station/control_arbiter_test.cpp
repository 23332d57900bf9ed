// The shared platform's rule of control (shared/control_arbiter.hpp): one tab at a time, taken over only
// when asked, lost on closing or on silence.
#include <gtest/gtest.h>

#include "shared/control_arbiter.hpp"

namespace stewart::station {
namespace {

constexpr std::int64_t kMs = 1000000;

TEST(ControlArbiter, OneTabAtATimeAndATakeOverOnlyWhenAsked) {
  ControlArbiter a;
  a.opened(1, "10.0.0.1:5000", 0);
  a.opened(2, "10.0.0.2:5000", 0);
  EXPECT_EQ(a.controller(), 0U);
  EXPECT_FALSE(a.in_control(1));
  std::uint64_t previous = 99;
  EXPECT_EQ(a.take(1, false, previous), ControlArbiter::Take::kTaken);
  EXPECT_EQ(previous, 0U);
  EXPECT_TRUE(a.in_control(1));
  // Taking it again is no take-over.
  EXPECT_EQ(a.take(1, false, previous), ControlArbiter::Take::kTaken);
  EXPECT_EQ(previous, 1U);
  // The second tab is refused, and nothing changes, unless its operator confirms.
  EXPECT_EQ(a.take(2, false, previous), ControlArbiter::Take::kRefused);
  EXPECT_EQ(previous, 1U);
  EXPECT_TRUE(a.in_control(1));
  EXPECT_FALSE(a.in_control(2));
  EXPECT_EQ(a.take(2, true, previous), ControlArbiter::Take::kTakenOver);
  EXPECT_EQ(previous, 1U);
  EXPECT_TRUE(a.in_control(2));
  EXPECT_FALSE(a.in_control(1));
}

TEST(ControlArbiter, OnlyTheTabInControlReleasesIt) {
  ControlArbiter a;
  a.opened(1, "a", 0);
  a.opened(2, "b", 0);
  std::uint64_t previous = 0;
  a.take(1, false, previous);
  EXPECT_FALSE(a.release(2));
  EXPECT_TRUE(a.in_control(1));
  EXPECT_TRUE(a.release(1));
  EXPECT_EQ(a.controller(), 0U);
  EXPECT_FALSE(a.release(1));
  // No tab is ever "in control" as tab 0.
  EXPECT_FALSE(a.in_control(0));
  EXPECT_FALSE(a.release(0));
}

TEST(ControlArbiter, ClosingTheTabInControlLeavesNoneInControl) {
  ControlArbiter a;
  a.opened(1, "a", 0);
  a.opened(2, "b", 0);
  std::uint64_t previous = 0;
  a.take(1, false, previous);
  EXPECT_FALSE(a.closed(2));
  EXPECT_TRUE(a.in_control(1));
  EXPECT_EQ(a.tabs(), 1U);
  EXPECT_TRUE(a.closed(1));
  EXPECT_EQ(a.controller(), 0U);
  EXPECT_EQ(a.tabs(), 0U);
  // A closed tab's messages are not heard, and its name no longer has a peer.
  EXPECT_FALSE(a.heard(1, 5 * kMs));
  EXPECT_EQ(a.who(1), "party 1");
}

TEST(ControlArbiter, SilenceBeyondTheLimitLosesControlAndNotBefore) {
  ControlArbiter a;
  a.opened(7, "10.1.2.3:4", 0);
  EXPECT_EQ(a.who(7), "tab 7 (10.1.2.3:4)");
  std::uint64_t previous = 0;
  a.take(7, false, previous);
  std::uint64_t dropped = 0;
  std::int64_t silent_ms = 0;
  EXPECT_TRUE(a.heard(7, 1000 * kMs));
  // Exactly at the limit it keeps control; one millisecond past, it loses it.
  EXPECT_FALSE(a.drop_silent(4000 * kMs, 3000, dropped, silent_ms));
  EXPECT_TRUE(a.in_control(7));
  EXPECT_TRUE(a.drop_silent(4001 * kMs, 3000, dropped, silent_ms));
  EXPECT_EQ(dropped, 7U);
  EXPECT_EQ(silent_ms, 3001);
  EXPECT_EQ(a.controller(), 0U);
  // The tab is still open and may take control again.
  EXPECT_TRUE(a.is_open(7));
  EXPECT_FALSE(a.drop_silent(9000 * kMs, 3000, dropped, silent_ms));
}

}  // namespace
}  // namespace stewart::station
