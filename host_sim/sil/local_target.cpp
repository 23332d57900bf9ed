#include "sil/local_target.hpp"

#include <chrono>

#include "sil/alloc_counter.hpp"
#include "sil/sim_devices.hpp"

namespace stewart::sim {
namespace {

std::uint32_t sim_clock(void* ctx) {
  // The host's steady clock in nanoseconds: task timing as a target's cycle counter would.
  (void)ctx;
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace

LocalTarget::LocalTarget(const params::Profile& p, bsp::HostDevices& dev, bool rtl_fast_loop)
    : fw_(std::make_unique<runtime::Firmware>(p, runtime::Clock{sim_clock, nullptr, 1000})),
      shell_(*fw_, dev, &allocation_count), leg_min_m_(p.geometry.leg_min_m) {
  // The local provisioning step a user does once; the shell stores it like a save.
  fw_->provision_key(kSimKeyId, kSimKey, kSimSalt);
  if (rtl_fast_loop) {
    rtl_ = std::make_unique<PlFastLoop>();
    fw_->set_fast_stepper(runtime::FastStepper{&PlFastLoop::step_for_firmware, rtl_.get()});
  }
}

bool LocalTarget::run_tick(bool run_background) {
  shell_.run_tick(run_background);
  return true;
}

model::Vec6 LocalTarget::legs_measured_m() const {
  model::Vec6 l;
  for (int i = 0; i < 6; ++i) l(i) = leg_min_m_ + fw_->last_fast_outputs().position[i].to_double();
  return l;
}

bool LocalTarget::leg_reference_m(model::Vec6& reference, model::Vec6& position) const {
  const fastloop::FastOutputs& o = fw_->last_fast_outputs();
  for (int i = 0; i < 6; ++i) {
    reference(i) = o.reference[i].to_double();
    position(i) = o.position[i].to_double();
  }
  return true;
}

bool LocalTarget::rate_bias(model::Vec3& out) const {
  if (!fw_->estimators().initialised()) return false;
  out = fw_->estimators().rate_bias_rad_s();
  return true;
}

}  // namespace stewart::sim
