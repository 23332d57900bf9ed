// Streams a trajectory file to the platform point by point, as the firmware's queue takes
// them: every kStreamSpacing_s of the file, kept kStreamAhead_s ahead of the firmware's own
// time (its queue holds ReferenceGenerator::kStreamCapacity points; the host stays well
// inside it), retried after a queue_full nack. One step at a time, so that the caller (the
// command line's loop, the HMI's) keeps doing everything else between points.
#pragma once

#include <cstdint>
#include <string>

#include "trajectory/trajectory.hpp"
#include "link/link_session.hpp"

namespace stewart::station {

// The trajectory's point `t_s` after its start as a stream_point command: the pose with its
// rates and accelerations, and t_ms, its time in the stream.
protocol::Command stream_point_at(const scenarios::Trajectory& trajectory, double t_s);

class StreamFeeder {
 public:
  static constexpr double kStreamSpacing_s = 0.05, kStreamAhead_s = 0.5;
  // After the last point, the firmware's time may pass the file's end by this before done.
  static constexpr double kSettle_s = 2.0;

  enum class State { feeding, done, stopped, failed };

  explicit StreamFeeder(const scenarios::Trajectory& trajectory) : traj_(trajectory) {}

  // Sends the next point if it is due (waiting up to `timeout_ms` for its answer), else
  // returns at once. `stopped`: the platform left RUN; `failed`: a point was refused
  // (failure() says why).
  State step(LinkSession& s, int timeout_ms);

  std::uint32_t sent() const { return sent_; }
  std::uint32_t retries() const { return retries_; }
  double length_s() const { return traj_.end_s() - traj_.start_s(); }
  // The file's time the firmware has reached, s (0 before the first point).
  double progress_s() const { return progress_s_; }
  const std::string& failure() const { return failure_; }

 private:
  const scenarios::Trajectory& traj_;
  double next_s_ = 0.0, progress_s_ = 0.0;
  std::uint32_t t0_ms_ = 0;
  bool started_ = false;
  std::uint32_t sent_ = 0, retries_ = 0;
  std::string failure_;
};

}  // namespace stewart::station
