// The simulated sensors, as the firmware sees them: potentiometer ADC codes and the HFI-A9
// IMU's byte stream with its serial timing. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <deque>
#include <random>

#include "model/types.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"
#include "plant/ode_plant.hpp"
#include "plant/plant_params.hpp"

namespace stewart::sim {

// Leg length -> 12-bit code through each pot's true calibration (the nominal one, moved by
// the seeded errors of SensorParams::pot_*), with Gaussian noise and quantisation; faults
// replace a channel's code.
class Potentiometers {
 public:
  Potentiometers(const params::Profile& p, const SensorParams& s, std::uint64_t seed);
  void sample(const model::Vec6& legs_m, std::uint16_t out[6]);

  // The codes leg i reads, without noise, fully retracted and fully extended: what a
  // perfect calibration would find.
  double true_retracted_code(int i) const { return retracted_[i]; }
  double true_extended_code(int i) const { return extended_[i]; }

  std::uint8_t open_mask = 0;   // these channels read 0 (a broken wiper)
  std::uint8_t spike_mask = 0;  // these channels read a random code this sample

 private:
  double leg_min_m_;
  SensorParams s_;
  std::mt19937_64 rng_;
  double retracted_[6];
  double extended_[6];
};

// The HFI-A9: a 0x2C frame (gyro, accel, mag) every 1/150 s and its 0x14 frame (Euler
// angles) 3.4 ms later, each byte arriving at 921600 baud (10 bits per byte). Noise and a
// constant bias per axis (drawn once from the seed) as docs/hardware.md gives them.
class ImuSim {
 public:
  ImuSim(const SensorParams& s, double gravity_m_s2, std::uint64_t seed);
  // Produces the frames due up to t_s from the plant's state.
  void advance(double t_s, const PlantState& state);
  // Moves the bytes that have arrived by t_s into out; returns how many.
  std::size_t take(double t_s, std::uint8_t* out, std::size_t size);

  // The gyro's constant error drawn from the seed (what the firmware learns at init).
  const model::Vec3& rate_bias_rad_s() const { return rate_bias_rad_s_; }

  bool dropout = false;  // frames are not produced
  bool corrupt = false;  // one byte of every frame is flipped (CRC errors)

 private:
  void emit(double t_s, const std::uint8_t* bytes, std::size_t n);

  SensorParams s_;
  double gravity_;
  std::mt19937_64 rng_;
  model::Vec3 euler_bias_rad_;
  model::Vec3 rate_bias_rad_s_;
  double next_sample_s_ = 0.0;
  std::uint32_t stamp_ = 0;
  double line_free_s_ = 0.0;  // when the serial line has sent everything queued
  model::Vec3 last_velocity_ = model::Vec3::Zero();
  double last_t_ = 0.0;
  struct Pending {
    double t_s;  // when the 0x14 frame is due
    model::Vec3 euler_deg;
    bool valid = false;
  } pending_;
  std::deque<std::pair<double, std::uint8_t>> bytes_;  // arrival time, byte
};

}  // namespace stewart::sim
