// The gyro's bias, learnt while the platform rests (INIT: the drives are off), and how noisy
// the gyro was meanwhile against the noise configured for it. An estimator opens the window
// at init, adds every rate sample, and closes it when its learning time is up.
#pragma once

#include <cmath>

#include "model/types.hpp"

namespace stewart::estimation {

class RateBiasWindow {
 public:
  void clear() noexcept {
    count_ = 0;
    sum_.setZero();
    sq_sum_.setZero();
    variance_sum_.setZero();
  }
  // A sample of the body rates and the variance configured for it.
  void add(const model::Vec3& rate_rad_s, const model::Vec3& variance) noexcept {
    sum_ += rate_rad_s;
    sq_sum_ += rate_rad_s.cwiseAbs2();
    variance_sum_ += variance;
    ++count_;
  }
  int count() const noexcept { return count_; }
  // The bias (the samples' mean) and its variance; false, and both left, when there was no
  // sample (an IMU that sends angles only).
  bool close(model::Vec3& bias_rad_s, model::Vec3& bias_variance) const noexcept {
    if (count_ <= 0) return false;
    const double m = static_cast<double>(count_);
    bias_rad_s = sum_ / m;
    bias_variance = variance_sum_ / (m * m);
    return true;
  }
  // The samples' spread about their mean against the variance configured for them (the mean
  // of the per-sample variances): the largest over the three axes of measured / configured
  // standard deviation. A lone sample has no spread to judge: 0.
  double noise_ratio() const noexcept {
    double ratio = 0.0;
    if (count_ < 2) return ratio;
    const double m = static_cast<double>(count_);
    for (int k = 0; k < 3; ++k) {
      const double spread = (sq_sum_(k) - sum_(k) * sum_(k) / m) / (m - 1.0);
      const double expected = variance_sum_(k) / m;
      if (expected > 0.0 && spread > 0.0) ratio = std::fmax(ratio, std::sqrt(spread / expected));
    }
    return ratio;
  }

 private:
  int count_ = 0;
  model::Vec3 sum_ = model::Vec3::Zero();
  model::Vec3 sq_sum_ = model::Vec3::Zero();
  model::Vec3 variance_sum_ = model::Vec3::Zero();
};

}  // namespace stewart::estimation
