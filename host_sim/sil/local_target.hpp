// Software in the loop: the firmware object itself, through bsp/host's shell, as the SIL
// runner's Target (the other is the QEMU image of host_sim/pil).
#pragma once

#include <memory>
#include <string>

#include "host_shell.hpp"
#include "params/profile.hpp"
#include "rtl/pl_fastloop_model.hpp"
#include "sil/target.hpp"

namespace stewart::sim {

class LocalTarget final : public Target {
 public:
  // rtl_fast_loop: the fabric fast loop's RTL (Verilated) steps the legs in place of the C++.
  LocalTarget(const params::Profile& p, bsp::HostDevices& dev, bool rtl_fast_loop);

  bool run_tick(bool run_background) override;
  const std::string& error() const override { return error_; }
  runtime::Mode mode() const override { return fw_->mode(); }
  std::uint32_t faults() const override { return fw_->faults(); }
  model::Vec12 estimate() const override { return fw_->estimate(); }
  model::Vec6 legs_measured_m() const override;
  model::Vec6 force_n() const override { return fw_->force_n(); }
  bool leg_reference_m(model::Vec6& reference, model::Vec6& position) const override;
  std::uint32_t slow_overruns() const override { return fw_->counter(runtime::kSlowOverruns); }
  std::uint64_t heap_allocs() const override { return shell_.fw_heap_allocs(); }
  bool rate_bias(model::Vec3& out) const override;

 private:
  std::unique_ptr<runtime::Firmware> fw_;  // large: on the heap, not the stack
  std::unique_ptr<PlFastLoop> rtl_;        // --fastloop rtl: the fast step's RTL
  bsp::HostShell shell_;
  double leg_min_m_;
  std::string error_;
};

}  // namespace stewart::sim
