#include "scenarios/streamed_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "runtime/command_check.hpp"

namespace stewart::scenarios {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kPi = 3.141592653589793;
constexpr double kCheckStep_s = 0.01;  // the constraints are checked at the slow loop's period
constexpr int kBisections = 30;        // the scale to ~1e-9

struct Sinusoid {
  double amplitude, omega_rad_s, phase_rad;
};

// Smoothstep: 0 with zero slope at 0, 1 with zero slope at fade.
double fade_in(double t, double fade_s) {
  if (t >= fade_s) return 1.0;
  const double u = t / fade_s;
  return u * u * (3.0 - 2.0 * u);
}

// The largest speed and the smallest stroke margin of any leg, over the trajectory at `scale`.
// `l`: the firmware's command limits with no soft margin, so its leg range is the stroke.
void legs_figures(const runtime::CommandLimits& l, const std::vector<model::Vec6>& excursion, const model::Vec6& home,
                  double scale, double& peak_speed_m_s, double& min_margin_m) {
  peak_speed_m_s = 0.0;
  min_margin_m = 1e9;
  model::Legs legs;
  model::Vec6 last = model::Vec6::Zero();
  for (std::size_t k = 0; k < excursion.size(); ++k) {
    model::inverse_kinematics(l.geometry, home + scale * excursion[k], legs);
    for (int i = 0; i < 6; ++i) {
      const double s = legs.length_m(i);
      min_margin_m = std::fmin(min_margin_m, std::fmin(s - l.leg_min_m, l.leg_max_m - s));
      if (k > 0) peak_speed_m_s = std::fmax(peak_speed_m_s, std::fabs(s - last(i)) / kCheckStep_s);
    }
    last = legs.length_m;
  }
}

// The sinusoids of each axis about home, faded in over fade_s, scaled by the largest factor
// at most 1 that keeps the legs inside stroke_margin_m of their ends and below
// speed_fraction of the loaded leg speed, as CSV rows sample_s apart.
RandomTrajectory scaled_sinusoids(const params::Profile& p, const std::vector<Sinusoid> (&axis)[6], double duration_s,
                                  double sample_s, double fade_s, double speed_fraction, double stroke_margin_m) {
  RandomTrajectory out;
  // The fade is zero with zero slope at t = 0: the excursion starts at zero, at rest.
  const auto excursion_at = [&](double t) {
    model::Vec6 e;
    for (int a = 0; a < 6; ++a) {
      double v = 0.0;
      for (const Sinusoid& s : axis[a]) v += s.amplitude * std::sin(s.omega_rad_s * t + s.phase_rad);
      e(a) = fade_in(t, fade_s) * v;
    }
    return e;
  };

  // The speed the firmware judges too_fast against, and the stroke itself (no soft margin).
  const runtime::CommandLimits limits = runtime::make_command_limits(p, 0.0);
  const model::Vec6 home = model::home_pose(p.geometry);
  const double speed_limit = speed_fraction * limits.max_leg_speed_m_s;
  const auto steps = static_cast<std::size_t>(std::ceil(duration_s / kCheckStep_s));
  std::vector<model::Vec6> excursion;
  excursion.reserve(steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) excursion.push_back(excursion_at(static_cast<double>(k) * kCheckStep_s));

  const auto fits = [&](double scale) {
    double speed = 0.0, margin = 0.0;
    legs_figures(limits, excursion, home, scale, speed, margin);
    return speed <= speed_limit && margin >= stroke_margin_m;
  };
  double lo = 0.0, hi = 1.0;
  if (fits(hi)) {
    lo = hi;
  } else {
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
  }
  out.scale = lo;
  legs_figures(limits, excursion, home, lo, out.peak_leg_speed_m_s, out.min_stroke_margin_m);

  out.csv = "t,x,y,z,roll,pitch,yaw\n";
  const auto rows = static_cast<std::size_t>(std::floor(duration_s / sample_s + 1e-9));
  char line[256];
  for (std::size_t k = 0; k <= rows; ++k) {
    const double t = static_cast<double>(k) * sample_s;
    const model::Vec6 q = home + lo * excursion_at(t);
    std::snprintf(line, sizeof line, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, q(0), q(1), q(2), q(3), q(4), q(5));
    out.csv += line;
  }
  return out;
}

}  // namespace

RandomTrajectory random_trajectory(const params::Profile& p, std::uint64_t seed, const RandomTrajectorySpec& spec) {
  RandomTrajectory out;
  if (!(spec.duration_s > 0.0) || !(spec.sample_s > 0.0) || !(spec.fade_s > 0.0) || !(spec.f_min_hz > 0.0) ||
      !(spec.f_max_hz >= spec.f_min_hz) || spec.components < 1 || spec.components > 16 ||
      !(spec.speed_fraction > 0.0) || !spec.amplitude_max.allFinite()) {
    return out;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sinusoid> axis[6];
  for (int a = 0; a < 6; ++a) {
    // Each axis its own share of its largest excursion, split among its components.
    const double share = 0.3 + 0.7 * unit(rng);
    double weight_sum = 0.0;
    for (int k = 0; k < spec.components; ++k) {
      const double f = spec.f_min_hz + (spec.f_max_hz - spec.f_min_hz) * unit(rng);
      const double w = 0.2 + 0.8 * unit(rng);
      axis[a].push_back(Sinusoid{w, kTwoPi * f, kTwoPi * unit(rng)});
      weight_sum += w;
    }
    for (Sinusoid& s : axis[a]) s.amplitude *= share * spec.amplitude_max(a) / weight_sum;
  }
  return scaled_sinusoids(p, axis, spec.duration_s, spec.sample_s, spec.fade_s, spec.speed_fraction,
                          spec.stroke_margin_m);
}

Multisine multisine_trajectory(const params::Profile& p, const MultisineSpec& spec) {
  Multisine out;
  if (!(spec.period_s > 0.0) || spec.periods < 2 || spec.periods > 100 || !(spec.sample_s > 0.0) ||
      !(spec.f_min_hz > 0.0) || !(spec.f_max_hz > spec.f_min_hz) || spec.lines < 1 || spec.lines > 240 ||
      !(spec.speed_fraction > 0.0) || !(spec.corner_hz > 0.0) || !spec.amplitude_max.allFinite()) {
    return out;
  }
  int axes[6];
  int n_axes = 0;
  for (int a = 0; a < 6; ++a) {
    if ((spec.axes & (1U << a)) != 0U) axes[n_axes++] = a;
  }
  if (n_axes == 0) return out;
  // Lines on the period's harmonics k / T, log-spaced from f_min to f_max, each harmonic once.
  const double df = 1.0 / spec.period_s;
  std::vector<int> harmonics;
  for (int i = 0; i < spec.lines; ++i) {
    const double f = spec.f_min_hz * std::pow(spec.f_max_hz / spec.f_min_hz,
                                              spec.lines > 1 ? static_cast<double>(i) / (spec.lines - 1) : 0.0);
    const int k = std::max(1, static_cast<int>(std::lround(f / df)));
    if (harmonics.empty() || k > harmonics.back()) harmonics.push_back(k);
  }
  // Zipped: line i to axis i mod n, so that every axis has lines across the band and no two
  // axes share one (each axis's response at its own lines is its own).
  std::vector<Sinusoid> axis[6];
  std::vector<int> count(6, 0);
  for (std::size_t i = 0; i < harmonics.size(); ++i) count[axes[i % n_axes]]++;
  std::vector<int> index(6, 0);
  for (std::size_t i = 0; i < harmonics.size(); ++i) {
    const int a = axes[i % n_axes];
    const double f = harmonics[i] * df;
    // A flat spectrum to the corner, then falling as 1 / f: the legs' speed bounds what a
    // high line may have, and a flat one would leave the low lines the scale's leftovers.
    const double weight = std::fmin(1.0, spec.corner_hz / f);
    // Schroeder's phases: a low crest factor, so the scale the stroke and speed allow is large.
    const double k = index[a]++;
    const double phase = -kPi * k * (k + 1.0) / count[a];
    axis[a].push_back(Sinusoid{weight * spec.amplitude_max(a) / count[a], kTwoPi * f, phase});
    out.lines_hz[a].push_back(f);
  }
  const double duration_s = spec.period_s * spec.periods;
  static_cast<RandomTrajectory&>(out) =
      scaled_sinusoids(p, axis, duration_s, spec.sample_s, spec.period_s, spec.speed_fraction, spec.stroke_margin_m);
  return out;
}

}  // namespace stewart::scenarios
