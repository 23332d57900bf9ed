// A simulation its caller steps: the firmware object and the ODE plant in this process, as
// run_sil has them, a millisecond tick at a time, with commands over the simulated link as
// an operator sends them. For programs that decide as they go (the Gymnasium environment of
// the Python package), where run_sil runs a scenario whole.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "devices/sensors.hpp"
#include "plant/ode_plant.hpp"
#include "protocol/link_messages.hpp"
#include "sil/local_target.hpp"
#include "sil/sil_run.hpp"
#include "sil/sim_devices.hpp"

namespace stewart::sim {

class SilSession {
 public:
  // The platform of `c` (profile, payload, plant, sensors, seed, start pose); its scenario,
  // faults, parameters and outputs are not used: the caller commands it.
  explicit SilSession(const SilConfig& c);

  // A heartbeat every kHeartbeatTicks, as an operator's program sends them (on by default):
  // without them a running platform stops on link loss, as it should.
  static constexpr std::uint64_t kHeartbeatTicks = 200;
  void set_heartbeat(bool on) { heartbeat_ = on; }

  // Runs `ticks` milliseconds. False once the firmware has stopped (error() says why).
  bool advance(std::uint64_t ticks);
  // Ticks until the firmware is in `mode`, at most `limit_ticks`; false if it is not then.
  bool advance_until(runtime::Mode mode, std::uint64_t limit_ticks);
  // Sends a command over the link (handled in the next tick); its seq, which its reply echoes.
  std::uint16_t send(const protocol::Command& c) { return dev_.send_command(c); }
  // The reply to command `seq`, nullptr while none has come. The last kRepliesKept replies
  // are kept (a session may run for millions of ticks).
  static constexpr std::size_t kRepliesKept = 1024;
  const protocol::Reply* reply_to(std::uint16_t seq) const { return dev_.reply_to(seq); }

  std::uint64_t ticks() const { return k_; }
  double time_s() const { return static_cast<double>(k_) * 1e-3; }
  PlantState truth() const { return plant_.state(); }
  const Target& firmware() const { return *target_; }
  const model::Vec6& duty() const { return dev_.duty(); }
  const protocol::Telemetry& telemetry() const { return dev_.telemetry; }
  const std::string& error() const { return target_->error(); }

 private:
  const params::Profile& profile_;
  std::mt19937_64 seeds_;
  OdePlant plant_;
  Potentiometers pots_;
  ImuSim imu_;
  SimDevices dev_;
  std::unique_ptr<Target> target_;
  std::uint64_t k_ = 0;
  bool heartbeat_ = true;
};

}  // namespace stewart::sim
