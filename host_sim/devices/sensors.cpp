#include "devices/sensors.hpp"

#include <cmath>

#include "model/rotation.hpp"
#include "protocol/hfi_a9.hpp"

namespace stewart::sim {
namespace {
constexpr double kBitsPerByte = 10.0;  // 8N1
}  // namespace

Potentiometers::Potentiometers(const params::Profile& p, const SensorParams& s, std::uint64_t seed)
    : leg_min_m_(p.geometry.leg_min_m), s_(s), rng_(seed) {
  // The calibration errors come from a generator of their own, so that switching them on
  // or off leaves the noise of every other draw as it was.
  std::mt19937_64 cal(seed ^ 0x9E3779B97F4A7C15ULL);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const params::FastLoop& f = params::kFastLoop;
  // A wiper cannot read beyond the rails its pot is powered from: the extended end stays at
  // least as far below full scale as the lowest retracted end can lie above zero (the end
  // resistance of the part); a draw beyond that moves the whole span down.
  const double top_code = f.adc_max_code - (f.adc_code_retracted[0] - s.pot_offset_max_codes);
  for (int i = 0; i < 6; ++i) {
    const double offset = s.pot_offset_max_codes * unit(cal);
    const double span = (f.adc_code_extended[i] - f.adc_code_retracted[i]) * (1.0 + s.pot_span_error_max * unit(cal));
    retracted_[i] = f.adc_code_retracted[i] + offset;
    extended_[i] = retracted_[i] + span;
    if (extended_[i] > top_code) {
      retracted_[i] -= extended_[i] - top_code;
      extended_[i] = top_code;
    }
  }
}

void Potentiometers::sample(const model::Vec6& legs_m, std::uint16_t out[6]) {
  const params::FastLoop& f = params::kFastLoop;
  // A zero sigma means no noise (std::normal_distribution needs sigma > 0).
  std::normal_distribution<double> noise(0.0, s_.adc_noise_lsb > 0.0 ? s_.adc_noise_lsb : 1.0);
  const double noise_gain = s_.adc_noise_lsb > 0.0 ? 1.0 : 0.0;
  std::uniform_int_distribution<int> any_code(0, f.adc_max_code);
  for (int i = 0; i < 6; ++i) {
    const double x = (legs_m(i) - leg_min_m_) / f.stroke_m;
    const double code = retracted_[i] + x * (extended_[i] - retracted_[i]) + noise_gain * noise(rng_);
    long c = std::lround(code);
    c = c < 0 ? 0 : (c > f.adc_max_code ? f.adc_max_code : c);
    if ((spike_mask >> i) & 1U) c = any_code(rng_);
    if ((open_mask >> i) & 1U) c = 0;
    out[i] = static_cast<std::uint16_t>(c);
  }
}

ImuSim::ImuSim(const SensorParams& s, double gravity_m_s2, std::uint64_t seed)
    : s_(s), gravity_(gravity_m_s2), rng_(seed) {
  std::uniform_real_distribution<double> eb(-s.euler_bias_deg, s.euler_bias_deg);
  std::uniform_real_distribution<double> rb(-s.rate_bias_deg_s, s.rate_bias_deg_s);
  for (int i = 0; i < 3; ++i) {
    euler_bias_rad_(i) = eb(rng_) / model::kRadToDeg;
    rate_bias_rad_s_(i) = rb(rng_) / model::kRadToDeg;
  }
}

void ImuSim::emit(double t_s, const std::uint8_t* bytes, std::size_t n) {
  const double byte_s = kBitsPerByte / s_.imu_baud;
  double t = std::fmax(t_s, line_free_s_);
  for (std::size_t i = 0; i < n; ++i) {
    t += byte_s;
    bytes_.emplace_back(t, bytes[i]);
  }
  line_free_s_ = t;
}

void ImuSim::advance(double t_s, const PlantState& st) {
  const double euler_sigma = s_.euler_noise_deg / model::kRadToDeg;
  const double rate_sigma = s_.rate_noise_deg_s / model::kRadToDeg;
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto euler_noise = [&](std::mt19937_64& g) { return euler_sigma > 0.0 ? euler_sigma * unit(g) : 0.0; };
  const auto rate_noise = [&](std::mt19937_64& g) { return rate_sigma > 0.0 ? rate_sigma * unit(g) : 0.0; };
  std::uint8_t buf[protocol::kHfiLongFrame];
  const auto flip = [&](std::size_t n) {
    if (corrupt && n > 4) buf[3 + static_cast<std::size_t>(rng_() % (n - 4))] ^= 0x10U;
  };
  if (pending_.valid && t_s >= pending_.t_s) {
    protocol::HfiFrame e{protocol::HfiFrame::Type::euler, stamp_, {}};
    for (int i = 0; i < 3; ++i) e.value[i] = static_cast<float>(pending_.euler_deg(i));
    const std::size_t n = protocol::encode_hfi_frame(e, buf, sizeof buf);
    flip(n);
    if (!dropout) emit(pending_.t_s, buf, n);
    pending_.valid = false;
  }
  while (t_s >= next_sample_s_) {
    const model::Mat3 R = model::rotation(st.q.tail<3>());
    const model::Vec3 omega_p = R.transpose() * st.nu.tail<3>();
    const double dt = t_s - last_t_;
    const model::Vec3 v = st.nu.head<3>();
    const model::Vec3 accel = dt > 0.0 ? model::Vec3((v - last_velocity_) / dt) : model::Vec3::Zero();
    last_velocity_ = v;
    last_t_ = t_s;
    const model::Vec3 specific = R.transpose() * (accel + gravity_ * model::Vec3::UnitZ()) / gravity_;
    const model::Vec3 mag = R.transpose() * model::Vec3(s_.mag_field[0], s_.mag_field[1], s_.mag_field[2]);
    protocol::HfiFrame g{protocol::HfiFrame::Type::gyro_accel_mag, ++stamp_, {}};
    for (int i = 0; i < 3; ++i) {
      g.value[i] = static_cast<float>(omega_p(i) + rate_bias_rad_s_(i) + rate_noise(rng_));
      g.value[3 + i] = static_cast<float>(specific(i));
      g.value[6 + i] = static_cast<float>(mag(i));
    }
    const std::size_t n = protocol::encode_hfi_frame(g, buf, sizeof buf);
    flip(n);
    if (!dropout) emit(next_sample_s_, buf, n);
    pending_.t_s = next_sample_s_ + s_.imu_short_after_s;
    for (int i = 0; i < 3; ++i) {
      pending_.euler_deg(i) = (st.q(3 + i) + euler_bias_rad_(i) + euler_noise(rng_)) * model::kRadToDeg;
    }
    pending_.valid = true;
    next_sample_s_ += 1.0 / s_.imu_rate_hz;
  }
}

std::size_t ImuSim::take(double t_s, std::uint8_t* out, std::size_t size) {
  std::size_t n = 0;
  while (n < size && !bytes_.empty() && bytes_.front().first <= t_s) {
    out[n++] = bytes_.front().second;
    bytes_.pop_front();
  }
  return n;
}

}  // namespace stewart::sim
