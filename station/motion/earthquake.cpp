#include "motion/earthquake.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cli/parse_number.hpp"
#include "motion/record_csv.hpp"
#include "model/kinematics.hpp"
#include "runtime/workspace_query.hpp"

namespace stewart::motion {
namespace {

constexpr double kStandardGravity = 9.80665;
constexpr std::size_t kMinRows = 16;
constexpr int kCorners = 16;        // the high-pass corners tried
constexpr double kFitShare = 0.99;  // of the limits a scaled motion fills
constexpr int kRefits = 8;
constexpr double kFade_s = 0.5;  // the record's ends faded over this

double peak(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::fmax(m, std::fabs(x));
  return m;
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// The filtered motion brought to rest over the pads: a low corner's slow answer reaches into
// them (and a zero-phase filter's answer comes before its cause). The displacement is faded
// to zero there, and the velocity and acceleration are its differences, so that the three
// stay one motion.
Filtered at_rest(Filtered m, std::size_t pad, double dt_s) {
  const std::size_t n = m.displacement.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t edge = std::min(k, n - 1 - k);
    if (edge < pad)
      m.displacement[k] *= 0.5 - 0.5 * std::cos(model::kPi * static_cast<double>(edge) / static_cast<double>(pad));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    m.velocity[k] = (m.displacement[b] - m.displacement[a]) / (static_cast<double>(b - a) * dt_s);
    m.accel[k] =
        k > 0 && k + 1 < n ? (m.displacement[b] - 2.0 * m.displacement[k] + m.displacement[a]) / (dt_s * dt_s) : 0.0;
  }
  return m;
}

}  // namespace

bool parse_accel_record(const std::string& text, const std::string& column, bool in_g, AccelRecord& out,
                        std::string& error) {
  out = AccelRecord{};
  CsvLines lines(text);
  int line_no = 0;
  std::vector<std::string> header;
  int t_col = -1, a_col = -1;
  std::vector<double> t, a;
  auto fail = [&](const std::string& why) {
    error = line_no > 0 ? "line " + std::to_string(line_no) + ": " + why : why;
    out = AccelRecord{};
    return false;
  };
  std::vector<std::string> cells;
  while (lines.next(cells)) {
    line_no = lines.line();
    if (header.empty()) {
      header = cells;
      for (std::size_t i = 0; i < header.size(); ++i) {
        if (header[i] == "t" || header[i] == "time") t_col = static_cast<int>(i);
      }
      if (t_col < 0) return fail("the header has no time column (t or time)");
      for (std::size_t i = 0; i < header.size(); ++i) {
        if (static_cast<int>(i) == t_col) continue;
        if ((column.empty() && a_col < 0) || header[i] == column) a_col = static_cast<int>(i);
      }
      if (a_col < 0)
        return fail(column.empty() ? "the header has no acceleration column" : "no column '" + column + "'");
      continue;
    }
    if (cells.size() != header.size()) {
      return fail("expected " + std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
    }
    double tv = 0, av = 0;
    if (!apps::parse_number(cells[static_cast<std::size_t>(t_col)], tv) ||
        !apps::parse_number(cells[static_cast<std::size_t>(a_col)], av)) {
      return fail("a value is not a finite number");
    }
    t.push_back(tv);
    a.push_back(in_g ? av * kStandardGravity : av);
  }
  line_no = 0;  // what follows is of the whole file
  if (header.empty()) return fail("no header");
  double dt = 0.0;
  std::string why;
  if (!uniform_step(t, kMinRows, dt, why)) return fail(why);
  out.dt_s = dt;
  out.accel_m_s2 = a;
  return true;
}

bool load_accel_record(const std::string& path, const std::string& column, bool in_g, AccelRecord& out,
                       std::string& error) {
  return load_record(
      path, [&](const std::string& text, std::string& e) { return parse_accel_record(text, column, in_g, out, e); },
      error);
}

EarthquakeResult fit_earthquake(const params::Profile& p, const AccelRecord& record, const EarthquakeFit& fit) {
  EarthquakeResult r;
  if (fit.axis < 0 || fit.axis > 2) {
    r.error = "the axis is x, y or z";
    return r;
  }
  if (record.accel_m_s2.size() < kMinRows || !(record.dt_s > 0.0) || !std::isfinite(record.dt_s)) {
    r.error = "the record is empty (fewer than 16 samples, or no step)";
    return r;
  }
  for (double a : record.accel_m_s2) {
    if (!std::isfinite(a)) {
      r.error = "the record has a value that is not a finite number";
      return r;
    }
  }
  if (fit.lowpass_hz >= 0.5 / record.dt_s) {
    r.error = "the record's step is too long for a low-pass at " + std::to_string(fit.lowpass_hz) + " Hz";
    return r;
  }
  const runtime::CommandLimits limits = runtime::make_command_limits(p);
  const model::Vec6 home = model::home_pose(p.geometry);
  const model::Vec6 centre = motion_centre(limits, home);
  model::Vec6 dir = model::Vec6::Zero();
  dir(fit.axis) = 1.0;
  const double keep = 1.0 - fit.margin;
  r.reach_plus_m = keep * runtime::reach_along(limits, centre, dir, 0.5, 1e-3, 1e-6).distance;
  r.reach_minus_m = keep * runtime::reach_along(limits, centre, -dir, 0.5, 1e-3, 1e-6).distance;
  // The fastest leg's share of a speed along the axis, at the centre.
  model::Legs legs;
  model::inverse_kinematics(limits.geometry, centre, legs);
  const double share = (model::leg_pose_jacobian(legs, centre.tail<3>()) * dir).cwiseAbs().maxCoeff();
  r.speed_limit_m_s = keep * limits.max_leg_speed_m_s / share;

  // How far past the limits a corner's motion is: below 1 it fits.
  auto excess = [&](const Filtered& m) {
    const double up = *std::max_element(m.displacement.begin(), m.displacement.end());
    const double down = -*std::min_element(m.displacement.begin(), m.displacement.end());
    return std::fmax(std::fmax(up / r.reach_plus_m, down / r.reach_minus_m), peak(m.velocity) / r.speed_limit_m_s);
  };
  // The baseline: the record's mean and trend (a least-squares line) removed, and its ends
  // faded over kFade_s, so that it starts and ends at zero.
  std::vector<double> baseline = record.accel_m_s2;
  {
    const double n = static_cast<double>(baseline.size());
    double st = 0, sa = 0, stt = 0, sta = 0;
    for (std::size_t k = 0; k < baseline.size(); ++k) {
      const double t = static_cast<double>(k);
      st += t;
      sa += baseline[k];
      stt += t * t;
      sta += t * baseline[k];
    }
    const double slope = (n * sta - st * sa) / (n * stt - st * st), offset = (sa - slope * st) / n;
    const std::size_t fade =
        std::min(baseline.size() / 4, static_cast<std::size_t>(std::lround(kFade_s / record.dt_s)));
    for (std::size_t k = 0; k < baseline.size(); ++k) {
      baseline[k] -= offset + slope * static_cast<double>(k);
      const std::size_t edge = std::min(k, baseline.size() - 1 - k);
      if (edge < fade)
        baseline[k] *= 0.5 - 0.5 * std::cos(model::kPi * static_cast<double>(edge) / static_cast<double>(fade));
    }
  }
  const std::size_t pad = static_cast<std::size_t>(std::lround(fit.pad_s / record.dt_s));
  // Each corner on a log grid gives the largest scale that fits (1 when it fits whole); the
  // corner kept is the one whose fitted motion keeps the most acceleration (its RMS), the
  // lowest of equals. A displacement-bound record raises the corner; a speed-bound one (slow
  // legs) scales instead, since raising the corner would cut the band it lives in.
  Filtered best;
  double best_rms = -1.0;
  for (int k = 0; k < kCorners; ++k) {
    const double corner = fit.min_highpass_hz *
                          std::pow(fit.max_highpass_hz / fit.min_highpass_hz, static_cast<double>(k) / (kCorners - 1));
    Filtered m =
        at_rest(band_limited_motion(baseline, record.dt_s, corner, fit.lowpass_hz, fit.pad_s), pad, record.dt_s);
    const double over = excess(m);
    const double scale = over > kFitShare ? kFitShare / over : 1.0;
    const double kept = scale * rms(m.accel);
    if (kept > best_rms * (1.0 + 1e-9)) {
      best_rms = kept;
      best = std::move(m);
      r.highpass_hz = corner;
      r.scale = scale;
    }
  }
  for (std::vector<double>* v : {&best.accel, &best.velocity, &best.displacement}) {
    for (double& x : *v) x *= r.scale;
  }
  r.series_dt_s = record.dt_s;
  r.asked_m_s2.assign(pad, 0.0);
  r.asked_m_s2.insert(r.asked_m_s2.end(), record.accel_m_s2.begin(), record.accel_m_s2.end());
  r.asked_m_s2.resize(best.accel.size(), 0.0);
  r.done_m_s2 = best.accel;
  r.done_m = best.displacement;
  r.peak_asked_m_s2 = peak(r.asked_m_s2);
  r.peak_done_m_s2 = peak(r.done_m_s2);
  r.rms_asked_m_s2 = rms(r.asked_m_s2);
  r.rms_done_m_s2 = rms(r.done_m_s2);
  r.peak_displacement_m = peak(r.done_m);
  r.peak_velocity_m_s = peak(best.velocity);

  // The trajectory at its own step, linearly between the series' samples.
  r.plan.dt_s = fit.out_dt_s;
  const double length_s = static_cast<double>(r.done_m.size() - 1) * record.dt_s;
  const long rows = static_cast<long>(std::floor(length_s / fit.out_dt_s)) + 1;
  for (long k = 0; k < rows; ++k) {
    const double s = static_cast<double>(k) * fit.out_dt_s / record.dt_s;
    const std::size_t i = std::min(static_cast<std::size_t>(s), r.done_m.size() - 2);
    const double w = s - static_cast<double>(i);
    model::Vec6 q = centre;
    q(fit.axis) += (1.0 - w) * r.done_m[i] + w * r.done_m[i + 1];
    r.plan.poses.push_back(q);
  }
  r.check = check_plan(limits, r.plan, fit.margin);
  // Away from home a leg's share of the motion differs a little from its share at home:
  // should a point still be refused, the whole motion is scaled down a little more, a
  // bounded number of times.
  for (int k = 0; k < kRefits && !r.check.ok() && r.check.finding.limit == runtime::PoseLimit::leg_speed; ++k) {
    const double shrink = 0.97 * r.check.finding.bound / r.check.finding.value;
    r.scale *= shrink;
    for (std::vector<double>* v : {&r.done_m_s2, &r.done_m}) {
      for (double& x : *v) x *= shrink;
    }
    for (model::Vec6& q : r.plan.poses) q = centre + shrink * (q - centre);
    r.peak_done_m_s2 *= shrink;
    r.rms_done_m_s2 *= shrink;
    r.peak_displacement_m *= shrink;
    r.peak_velocity_m_s *= shrink;
    r.check = check_plan(limits, r.plan, fit.margin);
  }
  // Streamed from home, where the platform is armed, and back; the series' displacement is
  // from home too, as a run's reference is.
  r.plan = from_home_and_back(r.plan, home, limits, 0.6 * (1.0 - fit.margin));
  r.check = check_plan(limits, r.plan, fit.margin);
  for (double& x : r.done_m) x += centre(fit.axis) - home(fit.axis);
  r.ok = r.check.ok();
  if (!r.ok) r.error = "the fitted motion is refused at row " + std::to_string(r.check.index + 1);
  return r;
}

}  // namespace stewart::motion
