#include "fastloop/fast_loop.hpp"

#include "fastloop/step_impl.hpp"

namespace stewart::fastloop {

FastState initial_fast_state() noexcept {
  FastState s{};
  for (ChannelState& ch : s.ch) ch.interp_tick = static_cast<std::uint8_t>(kInterpolationTicks);
  s.tune = tuning_of(kFastConfig);
  return s;
}

void clear_fast_faults(FastState& s) noexcept {
  s.open_pot = 0U;
  s.tracking = 0U;
  s.stale_setpoint = false;
  s.ticks_since_setpoint = 0U;
  for (ChannelState& ch : s.ch) {
    ch.invalid_ticks = 0U;
    ch.tracking_ticks = 0U;
    ch.stall_ticks = 0U;
  }
}

void rebase_stall_windows(FastState& s) noexcept {
  for (ChannelState& ch : s.ch) step_impl::set_stall_window(ch, s.tune);
}

void fast_step(const FastConfig& c, FastState& s, const FastInputs& in, FastOutputs& out) noexcept {
  step_impl::step(c, tuning_of(c), s, in.adc_code, in, out);
}

}  // namespace stewart::fastloop
