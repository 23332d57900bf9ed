// The host shell (SIL): the third board beside zynq and myrio. It does what their shells
// do, in the same order, against devices the simulator provides, in lockstep with it:
//
//   timer interrupt   sample the ADC codes, on_tick, apply the duties
//   main loop         IMU bytes, link bytes, run_pending, send the link bytes
//
// once per simulated millisecond. Nothing here schedules: that lives in firmware/runtime.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/firmware.hpp"

namespace stewart::bsp {

// What a board provides, as the simulator implements it.
class HostDevices {
 public:
  virtual ~HostDevices() = default;
  // The ADC codes latched at this tick.
  virtual void sample_adc(std::uint16_t codes[6]) = 0;
  // Drives the actuators with the tick's outputs until the next tick.
  virtual void apply(const runtime::TickOutputs& out) = 0;
  // Bytes that arrived since the last call (IMU UART, link).
  virtual std::size_t read_imu(std::uint8_t* out, std::size_t size) = 0;
  virtual std::size_t read_link(std::uint8_t* out, std::size_t size) = 0;
  virtual void write_link(const std::uint8_t* data, std::size_t n) = 0;
  // Persists a parameter image (param_save, a provisioning); false if it could not. A board
  // without storage keeps the default.
  virtual bool store_params(const std::uint8_t* image, std::size_t n) {
    (void)image;
    (void)n;
    return false;
  }
};

// Counts heap allocations made by the firmware: the simulator's allocator hook (ODE and
// the simulator itself may allocate; the firmware may not).
using AllocationCounter = std::uint64_t (*)();

class HostShell {
 public:
  HostShell(runtime::Firmware& fw, HostDevices& devices, AllocationCounter allocations = nullptr)
      : fw_(fw), dev_(devices), allocations_(allocations) {}

  // One millisecond. `run_background` false leaves the main loop out (a stuck background:
  // the slow-step overrun fault).
  runtime::TickOutputs run_tick(bool run_background = true);

  std::uint64_t fw_heap_allocs() const { return fw_allocs_; }

 private:
  std::uint64_t count() const { return allocations_ != nullptr ? allocations_() : 0U; }

  runtime::Firmware& fw_;
  HostDevices& dev_;
  AllocationCounter allocations_;
  std::uint64_t fw_allocs_ = 0;
};

}  // namespace stewart::bsp
