// Processor in the loop, in lockstep with the plant: each run_tick sends the link bytes the
// runner queued and one SensorFrame, and waits for the ActuatorFrame of that tick. The image
// is either
//   the zynq-pil image (bsp/zynq/pil_main.cpp) in qemu-system-arm -M xilinx-zynq-a9
//     -icount shift=0, its UART1 on a pair of pipes; costs in instructions (10 per count), or
//   the myRIO binary (bsp/myrio) under qemu-arm in its --pil mode, over UDP; its costs are
//     emulated nanoseconds, which say nothing, so none are reported.
// Which one it is comes from the file: a Linux executable names a program interpreter.
// The firmware's replies and telemetry go to the runner's devices as they would from a board;
// the estimate, legs and forces are read back from the telemetry (float, as on the wire).
#pragma once

#include <cstdint>
#include <string>

#include "host_shell.hpp"
#include <memory>

#include "pil/pil_link.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "sil/target.hpp"

namespace stewart::sim {

class QemuTarget final : public Target {
 public:
  // `telemetry` is where the runner's devices keep the last telemetry they decoded.
  QemuTarget(const std::string& image, bsp::HostDevices& devices, const protocol::Telemetry& telemetry);
  QemuTarget(const QemuTarget&) = delete;
  QemuTarget& operator=(const QemuTarget&) = delete;

  // False (with error()) when the emulator could not be started.
  bool started() const { return error_.empty(); }

  bool run_tick(bool run_background) override;
  const std::string& error() const override { return error_; }
  runtime::Mode mode() const override { return mode_; }
  std::uint32_t faults() const override { return faults_; }
  model::Vec12 estimate() const override;
  model::Vec6 legs_measured_m() const override;
  model::Vec6 force_n() const override;
  std::uint32_t slow_overruns() const override;
  // The image holds no allocator at all (the no-heap test inspects it), so nothing counts.
  std::uint64_t heap_allocs() const override { return 0; }
  bool rate_bias(model::Vec3&) const override { return false; }
  long long fast_tick_insns_max() const override { return counts_insns_ ? fast_max_counts_ * kInsnsPerCount : -1; }
  long long slow_step_insns_max() const override { return counts_insns_ ? slow_max_counts_ * kInsnsPerCount : -1; }

 private:
  // QEMU's private timer counts every 10 ns of virtual time; -icount shift=0 makes one
  // instruction 1 ns.
  static constexpr long long kInsnsPerCount = 10;

  bool wait_ready();
  bool fail(const std::string& why);

  bsp::HostDevices& dev_;
  const protocol::Telemetry& telemetry_;
  std::unique_ptr<PilLink> link_;
  bool counts_insns_ = false;
  std::string error_;
  protocol::LinkDecoder decoder_;
  std::uint32_t tick_ = 0;
  bool ready_ = false;
  runtime::Mode mode_ = runtime::Mode::boot;
  std::uint32_t faults_ = 0;
  long long fast_max_counts_ = 0;
  long long slow_max_counts_ = 0;
};

}  // namespace stewart::sim
