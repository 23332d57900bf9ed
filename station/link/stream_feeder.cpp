#include "link/stream_feeder.hpp"

#include <cmath>
#include <cstdio>

#include "runtime/firmware.hpp"

namespace stewart::station {

protocol::Command stream_point_at(const scenarios::Trajectory& trajectory, double t_s) {
  const control::Reference pt = trajectory.sample(trajectory.start_s() + t_s);
  protocol::Command p = protocol::make_command(protocol::MsgType::stream_point);
  p.t_ms = static_cast<std::uint32_t>(std::llround(t_s * 1000.0));
  for (int i = 0; i < 6; ++i) {
    p.pose[i] = static_cast<float>(pt.q(i));
    p.rate[i] = static_cast<float>(pt.qdot(i));
    p.accel[i] = static_cast<float>(pt.qddot(i));
  }
  return p;
}

StreamFeeder::State StreamFeeder::step(LinkSession& s, int timeout_ms) {
  if (s.telemetry().mode != static_cast<std::uint8_t>(runtime::Mode::run)) return State::stopped;
  progress_s_ = started_ ? (s.telemetry().time_ms - t0_ms_) * 1e-3 : 0.0;
  if (started_ && progress_s_ > length_s() + kSettle_s) return State::done;
  if (next_s_ > length_s() + 1e-9 || next_s_ > progress_s_ + kStreamAhead_s) return State::feeding;
  const Outcome a = s.request(stream_point_at(traj_, next_s_), timeout_ms);
  if (a.kind == Outcome::Kind::nack && a.reason == protocol::NackReason::queue_full) {
    ++retries_;
    return State::feeding;
  }
  if (!a.acked()) {
    char at[48];
    std::snprintf(at, sizeof at, "the point at %.3f s: ", next_s_);
    failure_ = at + describe(a);
    return State::failed;
  }
  if (!started_) {
    started_ = true;
    t0_ms_ = s.telemetry().time_ms;
  }
  ++sent_;
  next_s_ += kStreamSpacing_s;
  return State::feeding;
}

}  // namespace stewart::station
