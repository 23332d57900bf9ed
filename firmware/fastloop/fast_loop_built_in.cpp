#include "fastloop/fast_loop.hpp"

#include "fastloop/step_impl.hpp"

namespace stewart::fastloop {

void fast_step_built_in(const Calibration& cal, FastState& s, const FastInputs& in, FastOutputs& out) noexcept {
  step_impl::step(kFastConfig, cal, s, in, out);
}

}  // namespace stewart::fastloop
