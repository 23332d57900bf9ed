// Boot self test of the slow loop on the target's floating-point unit: forward kinematics
// of a known pose, the profile's LQR design, fifty EKF steps on steady measurements and
// one FL-LQR step. It proves the image links and runs the whole 100 Hz chain (heap-free,
// within the stack) before the loops start, and reports what it saw.
#pragma once

#include <cstddef>
#include <cstdint>

#include "params/profile.hpp"

namespace stewart::runtime {

struct SlowLoopSelfTest {
  bool fk_ok;
  std::uint32_t fk_iterations;
  std::uint32_t fk_error_nm;  // pose error of forward kinematics, nanometres (or urad)
  bool lqr_ok;
  std::uint32_t lqr_iterations;
  bool ekf_ok;      // no fault, estimate within 0.1 mm / 0.1 mrad of the pose
  bool control_ok;  // valid, unclamped forces that hold the platform up
  bool pass() const { return fk_ok && lqr_ok && ekf_ok && control_ok; }
};

SlowLoopSelfTest run_slow_loop_selftest(const params::Profile& p) noexcept;

// "slow_loop fk_iterations=4 fk_error_nm=0 lqr_iterations=13 ekf=ok control=ok selftest=pass\n"
std::size_t format_slow_loop_report(const SlowLoopSelfTest& t, char* out, std::size_t size) noexcept;

// Both boot self tests as every board runs them: the fixed-point PI trace against the
// board's golden CRC-32, then the slow loop. Their two report lines go into `out`
// (NUL-terminated; `length` excludes it).
struct BootSelfTest {
  bool pass;
  std::size_t length;
};
BootSelfTest run_boot_selftests(const params::Profile& p, std::uint32_t golden_crc32, char* out,
                                std::size_t size) noexcept;

}  // namespace stewart::runtime
