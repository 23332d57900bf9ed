#include "sil/sil_session.hpp"

#include "model/kinematics.hpp"

namespace stewart::sim {

// The seeds are drawn in run_sil's order (pots, then the IMU), so that a session and a run
// of the same configuration see the same sensor noise.
SilSession::SilSession(const SilConfig& c)
    : profile_(*c.profile), seeds_(c.seed),
      plant_(profile_, c.plant, c.payload, c.has_start_pose ? c.start_pose : model::home_pose(profile_.geometry)),
      pots_(profile_, c.sensors, seeds_()), imu_(c.sensors, profile_.mass.gravity_m_s2, seeds_()),
      dev_(plant_, pots_, imu_), target_(std::make_unique<LocalTarget>(profile_, dev_, c.rtl_fast_loop)) {}

bool SilSession::advance(std::uint64_t ticks) {
  for (std::uint64_t n = 0; n < ticks; ++n, ++k_) {
    const double t = static_cast<double>(k_) * 1e-3;
    dev_.t_s = t;
    if (heartbeat_ && k_ % kHeartbeatTicks == 0)
      dev_.send_command(protocol::make_command(protocol::MsgType::heartbeat));
    imu_.advance(t, plant_.state());
    if (!target_->run_tick(true)) return false;
    plant_.step(1e-3);
    if (dev_.replies.size() > 2 * kRepliesKept) {
      dev_.replies.erase(dev_.replies.begin(), dev_.replies.end() - static_cast<std::ptrdiff_t>(kRepliesKept));
    }
  }
  return true;
}

bool SilSession::advance_until(runtime::Mode mode, std::uint64_t limit_ticks) {
  for (std::uint64_t n = 0; n < limit_ticks; ++n) {
    if (target_->mode() == mode) return true;
    if (!advance(1)) return false;
  }
  return target_->mode() == mode;
}

}  // namespace stewart::sim
