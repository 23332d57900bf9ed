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

}  // namespace

const WashoutField kWashoutFields[kWashoutFieldCount] = {
    {"scale_translation", "--scale-translation", &WashoutParams::scale_translation, "of the specific force"},
    {"scale_rotation", "--scale-rotation", &WashoutParams::scale_rotation, "of the angular rates"},
    {"translation_break_hz", "--break-hz", &WashoutParams::translation_break_hz,
     "the translation's first-order high-pass, Hz"},
    {"translation_washout_hz", "--washout-hz", &WashoutParams::translation_washout_hz,
     "the translation's return (second order), Hz"},
    {"translation_damping", "--washout-damping", &WashoutParams::translation_damping, "the return's damping ratio"},
    {"tilt_hz", "--tilt-hz", &WashoutParams::tilt_hz, "tilt coordination's low-pass, Hz"},
    {"tilt_damping", "--tilt-damping", &WashoutParams::tilt_damping, "the low-pass's damping ratio"},
    {"tilt_rate_deg_s", "--tilt-rate", &WashoutParams::tilt_rate_deg_s, "the tilt's largest rate, deg/s"},
    {"tilt_max_deg", "--tilt-max", &WashoutParams::tilt_max_deg, "the largest tilt, deg"},
    {"tilt_accel_deg_s2", "--tilt-accel", &WashoutParams::tilt_accel_deg_s2, "the tilt rate's largest change, deg/s^2"},
    {"rotation_washout_hz", "--rotation-hz", &WashoutParams::rotation_washout_hz,
     "the rotation's high-pass (second order), Hz"},
    {"rotation_damping", "--rotation-damping", &WashoutParams::rotation_damping, "the high-pass's damping ratio"},
    {"gravity_m_s2", "--gravity", &WashoutParams::gravity_m_s2, "the specific force at rest, m/s^2"},
    {"margin", "--margin", &WashoutParams::margin, "of the workspace and the legs' speed kept spare"},
    {"rest_s", "--rest", &WashoutParams::rest_s, "at rest before and after, s"},
};

const WashoutField* find_washout_field(const std::string& name) {
  for (const WashoutField& f : kWashoutFields) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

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

double WashoutFilter::SecondOrder::low_pass(double u, double dt) {
  v += dt * (w * w * (u - x) - 2.0 * zeta * w * v);
  x += dt * v;
  return x;
}

double WashoutFilter::SecondOrder::high_pass(double u, double dt) {
  low_pass(u, dt);
  return u - x - 2.0 * zeta * v / w;
}

double WashoutFilter::FirstOrderHighPass::step(double u, double dt) {
  if (!started) {
    started = true;
    last_u = u;
  }
  y = (y + (u - last_u)) / (1.0 + w * dt);
  last_u = u;
  return y;
}

WashoutFilter::WashoutFilter(const WashoutParams& w, double dt_s)
    : w_(w), dt_(dt_s), hp_{{2.0 * model::kPi * w.translation_break_hz},
                            {2.0 * model::kPi * w.translation_break_hz},
                            {2.0 * model::kPi * w.translation_break_hz}},
      ww_(2.0 * model::kPi * w.translation_washout_hz), tilt_lp_{{2.0 * model::kPi * w.tilt_hz, w.tilt_damping},
                                                                 {2.0 * model::kPi * w.tilt_hz, w.tilt_damping}},
      rot_hp_{{2.0 * model::kPi * w.rotation_washout_hz, w.rotation_damping},
              {2.0 * model::kPi * w.rotation_washout_hz, w.rotation_damping},
              {2.0 * model::kPi * w.rotation_washout_hz, w.rotation_damping}} {}

model::Vec6 WashoutFilter::step(const VehicleSample& s) {
  const double dt = dt_;
  const double max_rate = w_.tilt_rate_deg_s * model::kDegToRad, max_tilt = w_.tilt_max_deg * model::kDegToRad;
  const double max_accel = w_.tilt_accel_deg_s2 * model::kDegToRad;
  const double a_in[3] = {s.specific_force_m_s2[0], s.specific_force_m_s2[1],
                          s.specific_force_m_s2[2] - w_.gravity_m_s2};
  // The washout's second order, driven by the high-passed acceleration: x'' = a - 2 zeta w x' - w^2 x.
  for (int i = 0; i < 3; ++i) {
    const double a = hp_[i].step(w_.scale_translation * a_in[i], dt);
    v_[i] += dt * (a - 2.0 * w_.translation_damping * ww_ * v_[i] - ww_ * ww_ * x_[i]);
    x_[i] += dt * v_[i];
  }
  // Tilt coordination: the sustained part of surge and sway as gravity along the tilted
  // platform. With R = Rz Ry Rx, gravity seen in the platform's frame is
  // R^T (0, 0, g) = (-g sin pitch, g sin roll, ...): a forward specific force fx is a
  // pitch of -asin(fx / g) (nose up), a leftward fy a roll of asin(fy / g).
  auto clamp_unit = [](double u) { return std::fmax(-1.0, std::fmin(1.0, u)); };
  const double want[2] = {std::asin(clamp_unit(w_.scale_translation * a_in[1] / w_.gravity_m_s2)),
                          -std::asin(clamp_unit(w_.scale_translation * a_in[0] / w_.gravity_m_s2))};
  for (int i = 0; i < 2; ++i) {
    // Towards the low-passed target, the rate and the acceleration bounded: the rate that
    // still stops at the target, sqrt(2 a |error|), at most max_rate, reached at most at
    // max_accel. A bare rate limit would reverse the rate in one step, an acceleration no
    // platform follows.
    const double error = std::fmax(-max_tilt, std::fmin(max_tilt, tilt_lp_[i].low_pass(want[i], dt))) - tilt_[i];
    const double want_rate = std::copysign(std::fmin(max_rate, std::sqrt(2.0 * max_accel * std::fabs(error))), error);
    tilt_rate_[i] += std::fmax(-max_accel * dt, std::fmin(max_accel * dt, want_rate - tilt_rate_[i]));
    tilt_[i] += tilt_rate_[i] * dt;
    peak_tilt_rate_deg_s_ = std::fmax(peak_tilt_rate_deg_s_, std::fabs(tilt_rate_[i]) / model::kDegToRad);
  }
  // The rotation's second-order high-pass, then integrated: a sustained rate turns the
  // platform and then brings it back.
  for (int i = 0; i < 3; ++i) angle_[i] += dt * rot_hp_[i].high_pass(w_.scale_rotation * s.rate_rad_s[i], dt);
  model::Vec6 q;
  q << x_[0], x_[1], x_[2], tilt_[0] + angle_[0], tilt_[1] + angle_[1], angle_[2];
  return q;
}

WashoutResult washout(const params::Profile& p, const VehicleRecord& record, const WashoutParams& w) {
  WashoutResult out;
  if (record.samples.size() < kMinRows || !(record.dt_s > 0.0) || !std::isfinite(record.dt_s)) {
    out.error = "the record is empty (fewer than 16 samples, or no step)";
    return out;
  }
  for (const VehicleSample& s : record.samples) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(s.specific_force_m_s2[i]) || !std::isfinite(s.rate_rad_s[i])) {
        out.error = "the record has a value that is not a finite number";
        return out;
      }
    }
  }
  if (!check_washout(w, record.dt_s, out.error)) return out;
  const double dt = record.dt_s;
  WashoutFilter filter(w, dt);
  const runtime::CommandLimits limits = runtime::make_command_limits(p);
  const model::Vec6 home = model::home_pose(p.geometry);
  const model::Vec6 centre = motion_centre(limits, home);
  out.cues.dt_s = dt;
  const long rest = std::lround(w.rest_s / dt);
  const long n = static_cast<long>(record.samples.size());
  // At rest before and after: the vehicle standing.
  for (long k = -rest; k < n + rest; ++k) {
    const VehicleSample s = k >= 0 && k < n ? record.samples[static_cast<std::size_t>(k)] : at_rest(w);
    out.cues.poses.push_back(centre + filter.step(s));
  }
  out.peak_tilt_rate_deg_s = filter.peak_tilt_rate_deg_s();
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
