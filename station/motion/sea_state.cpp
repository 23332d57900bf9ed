#include "motion/sea_state.hpp"

#include <cmath>
#include <complex>
#include <random>

namespace stewart::motion {

namespace {

constexpr double kGravity = 9.81;
constexpr double kAngleShare = 0.5;  // of the angles' own fit, when they must be scaled

// The second-order response at natural period `period_s` with damping `zeta`, at w.
double response(double w, double period_s, double zeta) {
  const double r = w * period_s / (2.0 * model::kPi);
  return 1.0 / std::sqrt((1.0 - r * r) * (1.0 - r * r) + (2.0 * zeta * r) * (2.0 * zeta * r));
}

double phase_of(double w, double period_s, double zeta) {
  const double r = w * period_s / (2.0 * model::kPi);
  return -std::atan2(2.0 * zeta * r, 1.0 - r * r);
}

double stddev(const std::vector<model::Vec6>& v, int axis, const model::Vec6& centre) {
  double s = 0.0;
  for (const model::Vec6& q : v) s += (q(axis) - centre(axis)) * (q(axis) - centre(axis));
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

void set_duration(SeaState& s, double duration_s) {
  s.duration_s = duration_s;
  s.ramp_s = std::fmin(s.ramp_s, 0.25 * duration_s);
}

double wave_spectrum(const SeaState& s, double w) {
  if (!(w > 0.0)) return 0.0;
  const double wp = 2.0 * model::kPi / s.peak_period_s;
  const double hs = s.significant_height_m;
  const double pm = 5.0 / 16.0 * hs * hs * std::pow(wp, 4) / std::pow(w, 5) * std::exp(-1.25 * std::pow(wp / w, 4));
  if (s.spectrum == WaveSpectrum::pierson_moskowitz) return pm;
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double r = std::exp(-(w - wp) * (w - wp) / (2.0 * sigma * sigma * wp * wp));
  // The normalising factor keeps Hs the given one (Goda's approximation).
  return pm * (1.0 - 0.287 * std::log(s.gamma)) * std::pow(s.gamma, r);
}

SeaResult sea_motion(const params::Profile& p, const SeaState& s) {
  SeaResult out;
  const bool finite = std::isfinite(s.significant_height_m) && std::isfinite(s.peak_period_s) &&
                      std::isfinite(s.gamma) && std::isfinite(s.heading_deg) && std::isfinite(s.duration_s) &&
                      std::isfinite(s.dt_s) && std::isfinite(s.margin) && std::isfinite(s.ramp_s);
  if (!finite || s.significant_height_m <= 0 || s.peak_period_s <= 0 || s.gamma < 1 || s.gamma > 10 ||
      s.duration_s <= 0 || s.duration_s > 3600 || s.dt_s <= 0 || s.dt_s > 0.1 || s.waves < 8 || s.waves > 2000 ||
      s.margin < 0 || s.margin >= 1 || s.ramp_s < 0 || 2 * s.ramp_s > s.duration_s || s.heave_period_s <= 0 ||
      s.roll_period_s <= 0 || s.pitch_period_s <= 0 || s.heave_damping <= 0 || s.roll_damping <= 0 ||
      s.pitch_damping <= 0) {
    out.error =
        "a sea state wants Hs, Tp, periods and dampings > 0, gamma 1-10, 8-2000 waves, a duration up to 1 h at "
        "least twice the ramp, a step up to 0.1 s and a margin 0-1";
    return out;
  }
  const double wp = 2.0 * model::kPi / s.peak_period_s;
  const double w0 = 0.3 * wp, w1 = 4.0 * wp, dw = (w1 - w0) / s.waves;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * model::kPi), jitter(-0.5, 0.5);
  struct Wave {
    double w, a, phi;
  };
  std::vector<Wave> waves;
  for (int i = 0; i < s.waves; ++i) {
    // Frequencies jittered within their bins: equal spacing would repeat the sea every
    // 2 pi / dw seconds.
    const double w = w0 + (i + 0.5 + jitter(rng)) * dw;
    waves.push_back({w, std::sqrt(2.0 * wave_spectrum(s, w) * dw), phase(rng)});
  }
  const double beta = s.heading_deg * model::kDegToRad;
  const model::Vec6 home = model::home_pose(p.geometry);
  const runtime::CommandLimits limits = runtime::make_command_limits(p);
  const model::Vec6 centre = motion_centre(limits, home);
  const long rows = static_cast<long>(std::floor(s.duration_s / s.dt_s)) + 1;
  out.ship.dt_s = out.plan.dt_s = s.dt_s;
  double elevation2 = 0.0;
  for (long k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) * s.dt_s;
    double eta = 0, heave = 0, roll = 0, pitch = 0;
    for (const Wave& v : waves) {
      const double kwave = v.w * v.w / kGravity;
      const double arg = v.w * t + v.phi;
      eta += v.a * std::cos(arg);
      heave += v.a * response(v.w, s.heave_period_s, s.heave_damping) *
               std::cos(arg + phase_of(v.w, s.heave_period_s, s.heave_damping));
      // The surface's slope along the ship (pitch) and across it (roll).
      const double slope = kwave * v.a;
      pitch += slope * std::cos(beta) * response(v.w, s.pitch_period_s, s.pitch_damping) *
               std::sin(arg + phase_of(v.w, s.pitch_period_s, s.pitch_damping));
      roll += slope * std::sin(beta) * response(v.w, s.roll_period_s, s.roll_damping) *
              std::sin(arg + phase_of(v.w, s.roll_period_s, s.roll_damping));
    }
    elevation2 += eta * eta;
    // Faded in and out, so that the stream starts and ends at home at rest.
    const double edge = std::fmin(t, s.duration_s - t);
    const double fade =
        s.ramp_s > 0 && edge < s.ramp_s ? 0.5 - 0.5 * std::cos(model::kPi * std::fmax(edge, 0.0) / s.ramp_s) : 1.0;
    model::Vec6 q = centre;
    q(model::idx::kZ) += fade * heave;
    q(model::idx::kRoll) += fade * roll;
    q(model::idx::kPitch) += fade * pitch;
    out.ship.poses.push_back(q);
  }
  out.elevation_std_m = std::sqrt(elevation2 / static_cast<double>(rows));
  out.heave_std_m = stddev(out.ship.poses, model::idx::kZ, centre);
  out.roll_std_rad = stddev(out.ship.poses, model::idx::kRoll, centre);
  out.pitch_std_rad = stddev(out.ship.poses, model::idx::kPitch, centre);

  // Heave and the angles are scaled apart: a sea's metres of heave would otherwise leave its
  // few degrees of roll and pitch at nothing. The angles keep their size where they fit with
  // room to spare (kAngleShare of the largest angle scale that fits alone); heave gets the
  // largest scale that then fits; each less the margin.
  auto scaled = [&](double heave_k, double angle_k) {
    MotionPlan m;
    m.dt_s = s.dt_s;
    for (const model::Vec6& q : out.ship.poses) {
      model::Vec6 d = q - centre;
      d(model::idx::kZ) *= heave_k;
      d.tail<3>() *= angle_k;
      m.poses.push_back(centre + d);
    }
    return m;
  };
  // The largest k in [0, 1] for which fits(k), by bisection (50 halvings at most).
  auto largest = [&](auto fits, double at_most) {
    if (fits(at_most)) return at_most;
    double lo = 0.0, hi = at_most;
    for (int k = 0; k < 50 && hi - lo > 1e-4 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
    return lo;
  };
  const double angles_alone =
      largest([&](double k) { return check_plan(limits, scaled(0.0, k), s.margin).ok(); }, 1.0 / kAngleShare);
  out.angle_scale = std::fmin(1.0, kAngleShare * angles_alone);
  out.scale = (1.0 - s.margin) *
              largest([&](double k) { return check_plan(limits, scaled(k, out.angle_scale), s.margin).ok(); }, 1.0);
  // Streamed from home, where the platform is armed, up to the centre, and back.
  out.plan = from_home_and_back(scaled(out.scale, out.angle_scale), home, limits, 0.6 * (1.0 - s.margin));
  out.check = check_plan(limits, out.plan, s.margin);
  out.ok = out.check.ok() && out.scale > 0.0 && out.angle_scale > 0.0;
  if (!out.ok) out.error = "no scale of this sea fits the workspace";
  return out;
}

}  // namespace stewart::motion
