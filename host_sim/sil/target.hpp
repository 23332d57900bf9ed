// The firmware under test, as the SIL runner drives and observes it: the firmware object
// itself through bsp/host's shell (software in the loop), or a cross-compiled image in QEMU
// (processor in the loop, host_sim/pil). Either samples the runner's devices, ticks and
// applies the duties, one simulated millisecond per run_tick.
#pragma once

#include <cstdint>
#include <string>

#include "model/types.hpp"
#include "runtime/firmware.hpp"

namespace stewart::sim {

class Target {
 public:
  virtual ~Target() = default;
  // One millisecond. `run_background` false leaves the main loop out (the slow-step overrun
  // fault). False when the target stopped answering; error() says why.
  virtual bool run_tick(bool run_background) = 0;
  virtual const std::string& error() const = 0;

  // What the firmware reports, as of the last tick (mode and faults) or the last slow step.
  virtual runtime::Mode mode() const = 0;
  virtual std::uint32_t faults() const = 0;
  virtual model::Vec12 estimate() const = 0;
  virtual model::Vec6 legs_measured_m() const = 0;
  virtual model::Vec6 force_n() const = 0;
  virtual std::uint32_t slow_overruns() const = 0;
  virtual std::uint64_t heap_allocs() const = 0;
  // The fast loop's reference and position of each leg (m of stroke), when the target
  // exposes them: what the firmware asks each leg to do.
  virtual bool leg_reference_m(model::Vec6& reference, model::Vec6& position) const {
    (void)reference;
    (void)position;
    return false;
  }
  // The gyro bias the estimator learned, when the target exposes it.
  virtual bool rate_bias(model::Vec3& out) const = 0;
  // Instructions of the longest fast tick and slow step, when the target counts them
  // (-1 otherwise).
  virtual long long fast_tick_insns_max() const { return -1; }
  virtual long long slow_step_insns_max() const { return -1; }
};

}  // namespace stewart::sim
