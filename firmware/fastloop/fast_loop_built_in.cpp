#include "fastloop/fast_loop.hpp"

#include "fastloop/step_impl.hpp"

namespace stewart::fastloop {

void fast_step_built_in(FastState& s, const std::uint16_t (&code)[kChannels], const FastInputs& in,
                        FastOutputs& out) noexcept {
  step_impl::step(kFastConfig, s.tune, s, code, in, out);
}

}  // namespace stewart::fastloop
