// What a user does at the console in a SIL run, as commands over the link (SimDevices):
// wait for IDLE after boot, calibrate when asked (saving what it finds), select the
// estimator, the parameters and the controller when asked, arm, after a calibration move to the scenario's first
// pose, start the scenario or stream the trajectory, and send heartbeats throughout.
#pragma once

#include <cstdint>

#include "control/reference.hpp"
#include "plant/ode_plant.hpp"
#include "sil/sil_run.hpp"
#include "sil/sim_devices.hpp"
#include "trajectory/trajectory.hpp"

namespace stewart::sim {

class OperatorScript {
 public:
  // Both directions and the way home at their timeout, and the rests: a calibration that
  // takes longer is broken.
  static double calibration_limit_s();

  enum class Next {
    kWait,   // not started yet
    kStart,  // the scenario starts (its commands are handled in the next millisecond)
    kStop,   // give up: the calibration never started, or the arm was refused (the nack is in the replies)
  };

  // traj: the streamed trajectory, nullptr for a scenario.
  OperatorScript(const SilConfig& c, const scenarios::Trajectory* traj);

  // Every millisecond until it says kStart: the firmware's mode after the tick, the true
  // state, the scenario's reference generator (for its first pose). Fills r.boot_s and
  // r.calibration's timing and placement.
  Next before_start(std::uint64_t k, double t, runtime::Mode mode, const PlantState& truth,
                    control::ReferenceGenerator& gen, SimDevices& dev, SilResult& r);

  // Every millisecond of the scenario, `since_start` of them after its start: heartbeats,
  // and a streamed trajectory's points a little ahead of the firmware, as a host would send
  // them, until the platform faults (a host stops there too: a faulted firmware refuses
  // them).
  void during(std::uint64_t since_start, double ts, double duration_s, runtime::Mode mode, SimDevices& dev);

  // A calibration was asked for and came back to IDLE.
  bool calibration_done() const { return calibration_ == Calibration::kDone; }

 private:
  enum class Calibration { kNotAsked, kAsked, kRunning, kDone };

  const SilConfig& c_;
  const scenarios::Trajectory* traj_;
  Calibration calibration_ = Calibration::kNotAsked;
  std::uint64_t cal_tick_ = 0;
  std::uint64_t approach_end_ = 0;   // the tick at which the approach to the first pose is over
  double next_point_s_ = 0.0;        // trajectory time of the next point to stream
  bool estimator_selected_ = false;  // the estimator asked for is the firmware's
  bool params_sent_ = false;         // the --set parameters
  bool arm_sent_ = false;
  bool armed_ = false;             // its ack seen (after sets), or sent (without: the same tick)
  bool approach_decided_ = false;  // the move to the first pose started, or not needed
  std::uint16_t arm_seq_ = 0;      // the last arm's, whose reply is awaited after sets
  int arm_tries_ = 0;
  std::uint64_t arm_retry_at_ = 0;  // the tick to ask again (or to give up on a reply)
};

}  // namespace stewart::sim
