#include "motion/motion_plan.hpp"

#include <cmath>
#include <complex>
#include <cstdio>

#include <unsupported/Eigen/FFT>

#include "model/kinematics.hpp"
#include "runtime/workspace_query.hpp"

namespace stewart::motion {

PlanCheck check_plan(const runtime::CommandLimits& l, const MotionPlan& plan, double speed_margin) {
  PlanCheck c;
  runtime::CommandLimits slower = l;
  slower.max_leg_speed_m_s = l.max_leg_speed_m_s * (1.0 - speed_margin);
  c.leg_speed_limit_m_s = slower.max_leg_speed_m_s;
  const long n = static_cast<long>(plan.poses.size());
  for (long k = 0; k < n; ++k) {
    const model::Vec6& q = plan.poses[static_cast<std::size_t>(k)];
    const model::Vec6& before = plan.poses[static_cast<std::size_t>(k > 0 ? k - 1 : k)];
    const model::Vec6& after = plan.poses[static_cast<std::size_t>(k + 1 < n ? k + 1 : k)];
    const double span = (k > 0 && k + 1 < n) ? 2.0 * plan.dt_s : plan.dt_s;
    const model::Vec6 rate = n > 1 ? model::Vec6((after - before) / span) : model::Vec6::Zero();
    double fastest = 0.0;
    const runtime::PoseFinding f = runtime::explain_stream_point(slower, q, rate, &fastest);
    c.peak_leg_speed_m_s = std::fmax(c.peak_leg_speed_m_s, fastest);
    if (!f.ok() && c.index < 0) {
      c.finding = f;
      c.index = k;
    }
  }
  return c;
}

model::Vec6 motion_centre(const runtime::CommandLimits& l, const model::Vec6& home) {
  model::Vec6 up = model::Vec6::Zero();
  up(model::idx::kZ) = 1.0;
  const double rise = runtime::reach_along(l, home, up, 0.5, 1e-3, 1e-6).distance;
  const double fall = runtime::reach_along(l, home, -up, 0.5, 1e-3, 1e-6).distance;
  model::Vec6 c = home;
  c(model::idx::kZ) += 0.5 * (rise - fall);
  return c;
}

void append_transfer(const model::Vec6& a, const model::Vec6& b, const runtime::CommandLimits& l, double speed_share,
                     double dt_s, std::vector<model::Vec6>& out) {
  model::Legs la, lb;
  model::inverse_kinematics(l.geometry, a, la);
  model::inverse_kinematics(l.geometry, b, lb);
  // A half-cosine's peak rate is pi / 2 of its mean.
  const double delta = (lb.length_m - la.length_m).cwiseAbs().maxCoeff();
  const double t = std::fmax(kMinTransfer_s, 0.5 * model::kPi * delta / (speed_share * l.max_leg_speed_m_s));
  const long steps = static_cast<long>(std::ceil(t / dt_s));
  for (long k = 0; k < steps; ++k) {
    const double w = 0.5 - 0.5 * std::cos(model::kPi * static_cast<double>(k) / static_cast<double>(steps));
    out.push_back(a + w * (b - a));
  }
}

MotionPlan from_home_and_back(const MotionPlan& motion, const model::Vec6& home, const runtime::CommandLimits& l,
                              double speed_share) {
  MotionPlan out;
  out.dt_s = motion.dt_s;
  if (motion.poses.empty()) return out;
  append_transfer(home, motion.poses.front(), l, speed_share, motion.dt_s, out.poses);
  out.motion_first = static_cast<long>(out.poses.size());
  out.poses.insert(out.poses.end(), motion.poses.begin(), motion.poses.end());
  append_transfer(motion.poses.back(), home, l, speed_share, motion.dt_s, out.poses);
  out.poses.push_back(home);
  return out;
}

std::string trajectory_text(const MotionPlan& plan) {
  std::string out = "t,x,y,z,roll,pitch,yaw\n";
  char row[200];
  for (std::size_t k = 0; k < plan.poses.size(); ++k) {
    const model::Vec6& q = plan.poses[k];
    std::snprintf(row, sizeof row, "%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<double>(k) * plan.dt_s, q(0),
                  q(1), q(2), q(3), q(4), q(5));
    out += row;
  }
  return out;
}

bool write_trajectory(const MotionPlan& plan, const std::string& path, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = "cannot write " + path;
    return false;
  }
  const std::string text = trajectory_text(plan);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fclose(f) == 0;
  if (!ok) error = "cannot write " + path;
  return ok;
}

Filtered band_limited_motion(const std::vector<double>& accel, double dt_s, double highpass_hz, double lowpass_hz,
                             double pad_s) {
  const std::size_t pad = static_cast<std::size_t>(std::lround(pad_s / dt_s));
  const std::size_t n = accel.size() + 2 * pad;
  // Zero padding to twice the length at least: the filters' responses do not wrap round.
  std::size_t m = 1;
  while (m < 2 * n) m <<= 1;
  std::vector<double> x(m, 0.0);
  for (std::size_t k = 0; k < accel.size(); ++k) x[pad + k] = accel[k];
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, x);
  std::vector<std::complex<double>> a(m), v(m), d(m);
  const double df = 1.0 / (static_cast<double>(m) * dt_s);
  for (std::size_t k = 0; k < m; ++k) {
    // The bin's signed frequency: the upper half are the negative ones.
    const double f = (k <= m / 2 ? static_cast<double>(k) : static_cast<double>(k) - static_cast<double>(m)) * df;
    const double af = std::fabs(f);
    if (af == 0.0) continue;
    const double h = std::pow(af / highpass_hz, 4) / (1.0 + std::pow(af / highpass_hz, 4));
    const double low = 1.0 / (1.0 + std::pow(af / lowpass_hz, 4));
    const std::complex<double> ak = spectrum[k] * (h * low);
    const std::complex<double> iw(0.0, 2.0 * model::kPi * f);
    a[k] = ak;
    v[k] = ak / iw;
    d[k] = ak / (iw * iw);
  }
  // Complex inverses, the real part kept: the spectra are conjugate-symmetric but for the
  // Nyquist bin, which the low-pass has emptied.
  std::vector<std::complex<double>> ta, tv, td;
  fft.inv(ta, a);
  fft.inv(tv, v);
  fft.inv(td, d);
  Filtered out;
  for (std::size_t k = 0; k < n; ++k) {
    out.accel.push_back(ta[k].real());
    out.velocity.push_back(tv[k].real());
    out.displacement.push_back(td[k].real());
  }
  return out;
}

}  // namespace stewart::motion
