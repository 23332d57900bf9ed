// The fabric fast loop (bsp/zynq/pl/pl_fastloop.v) as a C++ object: its Verilated model,
// driven clock by clock, with the interface of the C++ step. The bit-exactness test
// (tests/pl/pl_fastloop_tb.cpp) and stewart_sim --fastloop rtl both step the RTL through it.
#pragma once

#include <cstdint>
#include <memory>

#include "fastloop/fast_loop.hpp"

class Vpl_fastloop;

namespace stewart::sim {

class PlFastLoop {
 public:
  // random_init_seed non-zero: every register and memory bit of the model starts random
  // (Verilator's randReset), as a real power-up would, instead of zero; what reset does not
  // set must never reach an output.
  explicit PlFastLoop(std::uint32_t random_init_seed = 0);
  ~PlFastLoop();
  PlFastLoop(const PlFastLoop&) = delete;
  PlFastLoop& operator=(const PlFastLoop&) = delete;

  // The block's synchronous reset: every channel back to initial_fast_state().
  void reset();
  // The run-time tuning the next steps use (FastState::tune of the C++ step).
  void set_tuning(const fastloop::Tuning& t);
  // One step on these codes and inputs, clear_fast_faults first when `clear`: what
  // fast_step_built_in gives, in `out`. Returns the clocks from start to done, or -1 if
  // the block never finished (a broken RTL).
  int step(const std::uint16_t (&code)[fastloop::kChannels], const fastloop::FastInputs& in, bool clear,
           fastloop::FastOutputs& out);

  // As a runtime::FastStepper for the firmware's tick (ctx: this object).
  static void step_for_firmware(void* ctx, fastloop::FastState& s, const std::uint16_t (&code)[fastloop::kChannels],
                                const fastloop::FastInputs& in, fastloop::FastOutputs& out, bool cleared,
                                bool retuned) noexcept;

 private:
  void clock();
  std::unique_ptr<Vpl_fastloop> m_;
  long steps_ = 0;
};

}  // namespace stewart::sim
