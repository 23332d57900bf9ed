// The verbs that look: status, watch, timing, ping.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "link/telemetry_view.hpp"

namespace stewart::ctl {

int verb_status(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  c.session().poll(20);
  // The user's frames come in their own report, ten a second: the pose in them waits for it
  // (a platform that sends none, an older one, is shown in the defaults after 300 ms).
  c.session().wait_until([&] { return c.session().have_frames(); }, 300);
  if (o.json) {
    print_json({{"verb", "status"},
                {"link", station::health_json(c.session())},
                {"telemetry", station::telemetry_json(c.session().telemetry())}});
  } else {
    std::fputs(station::status_text(c.session(), {c.name(), true, isatty(STDOUT_FILENO) != 0}).c_str(), stdout);
  }
  return rc >= 0 ? rc : kExitOk;
}

// The board's timing message comes once a second: wait for the next one (up to --timeout,
// at least the message's period and a half).
int verb_timing(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  const int wait_ms = std::max(c.timeout_ms(), 1500);
  if (!c.session().wait_until([&] { return g_interrupted != 0 || c.session().have_timing(); }, wait_ms) ||
      !c.session().have_timing()) {
    std::fprintf(stderr, "stewartctl: no timing message within %.1f s (firmware older than this stewartctl?)\n",
                 wait_ms * 1e-3);
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "timing"}, {"timing", station::timing_json(c.session().timing())}});
  } else {
    std::fputs(station::timing_table(c.session().timing()).c_str(), stdout);
  }
  return kExitOk;
}

int verb_watch(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  watch_loop(o, c, nullptr, nullptr);
  return kExitOk;
}

// Heartbeats one after another, each waiting for its ack: the command round trip.
int verb_ping(const Options& o, int count) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  c.session().set_heartbeat(false);  // only the measured ones
  std::vector<double> rtt;
  int lost = 0;
  for (int k = 0; k < count && g_interrupted == 0; ++k) {
    const Outcome r = c.session().request(protocol::make_command(MsgType::heartbeat), c.timeout_ms());
    if (r.acked()) {
      rtt.push_back(r.rtt_ms);
    } else {
      ++lost;
    }
    c.session().poll(5);  // and whatever telemetry came meanwhile
  }
  std::sort(rtt.begin(), rtt.end());
  const auto at = [&rtt](double q) {
    return rtt.empty() ? -1.0 : rtt[static_cast<std::size_t>(q * static_cast<double>(rtt.size() - 1))];
  };
  if (o.json) {
    print_json({{"verb", "ping"},
                {"result", lost == 0 ? "ack" : "lost"},
                {"count", count},
                {"lost", lost},
                {"rtt_ms", {{"p50", at(0.5)}, {"p99", at(0.99)}, {"max", at(1.0)}}}});
  } else {
    std::printf("ping: %d of %d answered; round trip p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", count - lost, count,
                at(0.5), at(0.99), at(1.0));
  }
  return lost == 0 ? kExitOk : kExitFailed;
}

}  // namespace stewart::ctl
