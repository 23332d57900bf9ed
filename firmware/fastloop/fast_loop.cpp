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

void retune(FastState& s, const Tuning& t) noexcept {
  s.tune = t;
  rebase_stall_windows(s);
}

void fast_step(const FastConfig& c, FastState& s, const FastInputs& in, FastOutputs& out) noexcept {
  // The configuration may differ from the last call's (the tests change it between ticks):
  // the windows of a push in progress are rebased on it, as a retune would rebase them.
  const Tuning t = tuning_of(c);
  for (ChannelState& ch : s.ch) step_impl::set_stall_window(ch, t);
  step_impl::step(c, t, s, in.adc_code, in, out);
}

}  // namespace stewart::fastloop
