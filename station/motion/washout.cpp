#include "motion/washout.hpp"

#include <cmath>
#include <sstream>

#include "cli/parse_number.hpp"
#include "motion/record_csv.hpp"

namespace stewart::motion {
namespace {

constexpr std::size_t kMinRows = 16;
constexpr double kTransferShare = 0.6;  // of the speed the margin leaves, for the rise and descent
constexpr const char* kColumns[7] = {"t", "fx", "fy", "fz", "wx", "wy", "wz"};

// A second-order filter in state-space form, x'' + 2 zeta w x' + w^2 x = w^2 u, integrated
// semi-implicitly at dt (stable for w dt well below 1; check_washout keeps it below 0.21).
// Its low-pass is x; its high-pass, s^2 / (s^2 + 2 zeta w s + w^2), is u - x - 2 zeta x' / w.
struct SecondOrder {
  double w, zeta, x = 0, v = 0;
  double low_pass(double u, double dt) {
    v += dt * (w * w * (u - x) - 2.0 * zeta * w * v);
    x += dt * v;
    return x;
  }
  double high_pass(double u, double dt) {
    low_pass(u, dt);
    return u - x - 2.0 * zeta * v / w;
  }
};

// The first-order high-pass y' = u' - w y.
struct FirstOrderHighPass {
  double w, last_u = 0, y = 0;
  bool started = false;
  double step(double u, double dt) {
    if (!started) {
      started = true;
      last_u = u;
    }
    y = (y + (u - last_u)) / (1.0 + w * dt);
    last_u = u;
    return y;
  }
};

}  // namespace

bool parse_vehicle_record(const std::string& text, VehicleRecord& out, std::string& error) {
  out = VehicleRecord{};
  CsvLines lines(text);
  int line_no = 0;
  int col[7] = {-1, -1, -1, -1, -1, -1, -1};
  std::size_t fields = 0;
  std::vector<double> t;
  auto fail = [&](const std::string& why) {
    error = line_no > 0 ? "line " + std::to_string(line_no) + ": " + why : why;
    out = VehicleRecord{};
    return false;
  };
  std::vector<std::string> cells;
  while (lines.next(cells)) {
    line_no = lines.line();
    if (fields == 0) {
      fields = cells.size();
      for (std::size_t i = 0; i < cells.size(); ++i) {
        for (int c = 0; c < 7; ++c) {
          if (cells[i] == kColumns[c]) col[c] = static_cast<int>(i);
        }
      }
      for (int c = 0; c < 7; ++c) {
        if (col[c] < 0) return fail(std::string("the header has no column ") + kColumns[c] + " (t,fx,fy,fz,wx,wy,wz)");
      }
      continue;
    }
    if (cells.size() != fields) {
      return fail("expected " + std::to_string(fields) + " fields, got " + std::to_string(cells.size()));
    }
    double v[7];
    for (int c = 0; c < 7; ++c) {
      if (!apps::parse_number(cells[static_cast<std::size_t>(col[c])], v[c]))
        return fail("a value is not a finite number");
    }
    t.push_back(v[0]);
    out.samples.push_back({{v[1], v[2], v[3]}, {v[4], v[5], v[6]}});
  }
  line_no = 0;
  if (fields == 0) return fail("no header");
  double dt = 0.0;
  std::string why;
  if (!uniform_step(t, kMinRows, dt, why)) return fail(why);
  out.dt_s = dt;
  return true;
}

bool load_vehicle_record(const std::string& path, VehicleRecord& out, std::string& error) {
  return load_record(
      path, [&](const std::string& text, std::string& e) { return parse_vehicle_record(text, out, e); }, error);
}

bool check_washout(const WashoutParams& w, double dt_s, std::string& error) {
  const double nyquist = 0.5 / dt_s;
  const double freqs[4] = {w.translation_break_hz, w.translation_washout_hz, w.tilt_hz, w.rotation_washout_hz};
  const double damps[3] = {w.translation_damping, w.tilt_damping, w.rotation_damping};
  bool ok = std::isfinite(w.scale_translation) && w.scale_translation >= 0 && w.scale_translation <= 1 &&
            std::isfinite(w.scale_rotation) && w.scale_rotation >= 0 && w.scale_rotation <= 1 &&
            std::isfinite(w.tilt_rate_deg_s) && w.tilt_rate_deg_s >= 0 && w.tilt_rate_deg_s <= 20 &&
            std::isfinite(w.tilt_max_deg) && w.tilt_max_deg >= 0 && w.tilt_max_deg <= 30 &&
            std::isfinite(w.tilt_accel_deg_s2) && w.tilt_accel_deg_s2 > 0 && w.tilt_accel_deg_s2 <= 100 &&
            std::isfinite(w.margin) && w.margin >= 0 && w.margin < 1 && std::isfinite(w.gravity_m_s2) &&
            w.gravity_m_s2 > 0 && std::isfinite(w.rest_s) && w.rest_s >= 0 && w.rest_s <= 60;
  // The filters are integrated at the record's step: each corner at most a thirtieth of the
  // sampling rate keeps w dt below 0.2.
  for (double f : freqs) ok = ok && std::isfinite(f) && f > 0 && f <= nyquist / 15.0;
  for (double d : damps) ok = ok && std::isfinite(d) && d >= 0.1 && d <= 3.0;
  if (!ok) {
    error =
        "washout wants scales 0-1, frequencies above 0 and at most a thirtieth of the record's sampling rate, "
        "dampings 0.1-3, a tilt rate 0-20 deg/s and acceleration 0-100 deg/s^2, a largest tilt 0-30 deg and a "
        "margin 0-1";
  }
  return ok;
}

WashoutResult washout(const params::Profile& p, const VehicleRecord& record, const WashoutParams& w) {
  WashoutResult out;
  if (record.samples.size() < kMinRows || !(record.dt_s > 0.0)) {
    out.error = "the record is empty";
    return out;
  }
  if (!check_washout(w, record.dt_s, out.error)) return out;
  const double dt = record.dt_s;
  const double two_pi = 2.0 * model::kPi;
  FirstOrderHighPass hp[3] = {
      {two_pi * w.translation_break_hz}, {two_pi * w.translation_break_hz}, {two_pi * w.translation_break_hz}};
  // The washout's second order, driven by the high-passed acceleration: x'' = a - 2 zeta w x' - w^2 x.
  double x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  const double ww = two_pi * w.translation_washout_hz;
  SecondOrder tilt_lp[2] = {{two_pi * w.tilt_hz, w.tilt_damping}, {two_pi * w.tilt_hz, w.tilt_damping}};
  double tilt[2] = {0, 0}, tilt_rate[2] = {0, 0};  // roll, pitch
  const double max_rate = w.tilt_rate_deg_s * model::kDegToRad, max_tilt = w.tilt_max_deg * model::kDegToRad;
  const double max_accel = w.tilt_accel_deg_s2 * model::kDegToRad;
  // The rotation's second-order high-pass, then integrated: a sustained rate turns the
  // platform and then brings it back.
  SecondOrder rot_hp[3] = {{two_pi * w.rotation_washout_hz, w.rotation_damping},
                           {two_pi * w.rotation_washout_hz, w.rotation_damping},
                           {two_pi * w.rotation_washout_hz, w.rotation_damping}};
  double angle[3] = {0, 0, 0};
  const runtime::CommandLimits limits = runtime::make_command_limits(p);
  const model::Vec6 home = model::home_pose(p.geometry);
  const model::Vec6 centre = motion_centre(limits, home);
  out.cues.dt_s = dt;
  const long rest = std::lround(w.rest_s / dt);
  const long n = static_cast<long>(record.samples.size());
  for (long k = -rest; k < n + rest; ++k) {
    // At rest before and after: the vehicle standing, its specific force gravity's alone.
    VehicleSample s{{0.0, 0.0, w.gravity_m_s2}, {0.0, 0.0, 0.0}};
    if (k >= 0 && k < n) s = record.samples[static_cast<std::size_t>(k)];
    const double a_in[3] = {s.specific_force_m_s2[0], s.specific_force_m_s2[1],
                            s.specific_force_m_s2[2] - w.gravity_m_s2};
    for (int i = 0; i < 3; ++i) {
      const double a = hp[i].step(w.scale_translation * a_in[i], dt);
      v[i] += dt * (a - 2.0 * w.translation_damping * ww * v[i] - ww * ww * x[i]);
      x[i] += dt * v[i];
    }
    // Tilt coordination: the sustained part of surge and sway as gravity along the tilted
    // platform. With R = Rz Ry Rx, gravity seen in the platform's frame is
    // R^T (0, 0, g) = (-g sin pitch, g sin roll, ...): a forward specific force fx is a
    // pitch of -asin(fx / g) (nose up), a leftward fy a roll of asin(fy / g).
    auto clamp_unit = [](double u) { return std::fmax(-1.0, std::fmin(1.0, u)); };
    const double want[2] = {std::asin(clamp_unit(w.scale_translation * a_in[1] / w.gravity_m_s2)),
                            -std::asin(clamp_unit(w.scale_translation * a_in[0] / w.gravity_m_s2))};
    for (int i = 0; i < 2; ++i) {
      // Towards the low-passed target, the rate and the acceleration bounded: the rate that
      // still stops at the target, sqrt(2 a |error|), at most max_rate, reached at most at
      // max_accel. A bare rate limit would reverse the rate in one step, an acceleration no
      // platform follows.
      const double error = std::fmax(-max_tilt, std::fmin(max_tilt, tilt_lp[i].low_pass(want[i], dt))) - tilt[i];
      const double want_rate = std::copysign(std::fmin(max_rate, std::sqrt(2.0 * max_accel * std::fabs(error))), error);
      tilt_rate[i] += std::fmax(-max_accel * dt, std::fmin(max_accel * dt, want_rate - tilt_rate[i]));
      tilt[i] += tilt_rate[i] * dt;
      out.peak_tilt_rate_deg_s = std::fmax(out.peak_tilt_rate_deg_s, std::fabs(tilt_rate[i]) / model::kDegToRad);
    }
    for (int i = 0; i < 3; ++i) {
      const double u = w.scale_rotation * s.rate_rad_s[i];
      angle[i] += dt * rot_hp[i].high_pass(u, dt);
    }
    model::Vec6 q = centre;
    q(0) += x[0];
    q(1) += x[1];
    q(2) += x[2];
    q(3) += tilt[0] + angle[0];
    q(4) += tilt[1] + angle[1];
    q(5) += angle[2];
    out.cues.poses.push_back(q);
  }
  // Scaled about the centre until every point passes, by bisection (50 halvings at most).
  auto scaled = [&](double kk) {
    MotionPlan m;
    m.dt_s = dt;
    for (const model::Vec6& q : out.cues.poses) m.poses.push_back(centre + kk * (q - centre));
    return m;
  };
  if (!check_plan(limits, scaled(1.0), w.margin).ok()) {
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 50 && hi - lo > 1e-4; ++k) {
      const double mid = 0.5 * (lo + hi);
      (check_plan(limits, scaled(mid), w.margin).ok() ? lo : hi) = mid;
    }
    out.scale = lo;
  }
  out.plan = from_home_and_back(scaled(out.scale), home, limits, kTransferShare * (1.0 - w.margin));
  out.check = check_plan(limits, out.plan, w.margin);
  out.ok = out.check.ok() && out.scale > 0.0;
  if (!out.ok) out.error = "no scale of these cues fits the workspace";
  return out;
}

}  // namespace stewart::motion
