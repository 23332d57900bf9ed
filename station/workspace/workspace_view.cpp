#include "workspace/workspace_view.hpp"

#include <cmath>
#include <cstdio>

#include "model/types.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::station {

using json = nlohmann::ordered_json;
using runtime::PoseLimit;

const char* const kPoseAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

int pose_axis(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kPoseAxisNames[i]) return i;
  }
  return -1;
}

namespace {

bool is_angle(PoseLimit l) { return l == PoseLimit::base_joint || l == PoseLimit::platform_joint; }

const char* unit_of(PoseLimit l) {
  switch (l) {
    case PoseLimit::leg_short:
    case PoseLimit::leg_long: return "m";
    case PoseLimit::base_joint:
    case PoseLimit::platform_joint: return "rad";
    case PoseLimit::leg_speed: return "m/s";
    default: return "";
  }
}

std::string printf_string(const char* fmt, double a, double b, int leg) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, leg, a, b);
  return buf;
}

}  // namespace

std::string finding_text(const runtime::PoseFinding& f) {
  const int leg = f.leg + 1;
  std::string s;
  switch (f.limit) {
    case PoseLimit::none: return "inside the workspace";
    case PoseLimit::not_finite: return "a value is not a finite number";
    case PoseLimit::workspace: return "no platform pose: below the base or tilted past 90 deg";
    case PoseLimit::duration: return "the duration is not positive";
    case PoseLimit::leg_short:
      s = printf_string("leg %d is %.1f mm short of its soft minimum of %.1f mm", f.over * 1e3, f.bound * 1e3, leg);
      break;
    case PoseLimit::leg_long:
      s = printf_string("leg %d is %.1f mm past its soft maximum of %.1f mm", f.over * 1e3, f.bound * 1e3, leg);
      break;
    case PoseLimit::base_joint:
      s = printf_string("the base joint of leg %d tilts %.1f deg, past its %.1f deg", f.value / model::kDegToRad,
                        f.bound / model::kDegToRad, leg);
      break;
    case PoseLimit::platform_joint:
      s = printf_string("the platform joint of leg %d tilts %.1f deg, past its %.1f deg", f.value / model::kDegToRad,
                        f.bound / model::kDegToRad, leg);
      break;
    case PoseLimit::leg_speed:
      s = printf_string("leg %d would move at %.1f mm/s, past its %.1f mm/s: give it more time", f.value * 1e3,
                        f.bound * 1e3, leg);
      break;
  }
  return s;
}

json finding_json(const runtime::PoseFinding& f, bool on_a_path) {
  json j;
  j["ok"] = f.ok();
  j["reason"] = protocol::to_string(f.reason);
  j["limit"] = runtime::to_string(f.limit);
  if (f.leg >= 0) {
    j["leg"] = f.leg + 1;
    j["value"] = f.value;
    j["bound"] = f.bound;
    j["over"] = f.over;
    j["unit"] = unit_of(f.limit);
    if (is_angle(f.limit)) {
      j["value_deg"] = f.value / model::kDegToRad;
      j["bound_deg"] = f.bound / model::kDegToRad;
    }
  }
  if (on_a_path && !f.ok()) j["at"] = f.at;
  j["text"] = finding_text(f);
  return j;
}

json joint_angles_json(const runtime::CommandLimits& l, const model::Vec6& q) {
  double base[params::kLegs], platform[params::kLegs];
  runtime::joint_angles(l, q, base, platform);
  json b = json::array(), p = json::array();
  for (int i = 0; i < params::kLegs; ++i) {
    b.push_back(std::isfinite(base[i]) ? json(base[i] / model::kDegToRad) : json());
    p.push_back(std::isfinite(platform[i]) ? json(platform[i] / model::kDegToRad) : json());
  }
  return {{"base_deg", b},
          {"platform_deg", p},
          {"base_max_deg", l.base_joint_max_rad / model::kDegToRad},
          {"platform_max_deg", l.platform_joint_max_rad / model::kDegToRad}};
}

json pose_check_json(const runtime::CommandLimits& l, const model::Vec6& q, const model::Vec6* from, double duration_s,
                     const model::UserFrames* frames) {
  const model::Vec6 platform = frames != nullptr ? frames->to_platform(q) : q;
  const runtime::PoseFinding f =
      from != nullptr ? runtime::explain_goto(l, *from, q, duration_s, frames) : runtime::explain_pose(l, platform);
  json j = finding_json(f, from != nullptr);
  if (platform.allFinite()) j["joints"] = joint_angles_json(l, platform);
  return j;
}

bool axis_reach_json(const runtime::CommandLimits& l, const model::Vec6& from, const std::string& along, double max,
                     double step, json& j, std::string& error, const model::UserFrames* frames) {
  const bool negative = !along.empty() && along[0] == '-';
  const int axis = pose_axis(negative ? along.substr(1) : along);
  if (axis < 0) {
    error = "--along is one of [-]x y z roll pitch yaw, not '" + along + "'";
    return false;
  }
  const bool angle = axis >= 3;
  if (max == kDefaultSearch) max = angle ? model::kPi : 0.5;
  if (step == kDefaultSearch) step = angle ? 0.01 : 1e-3;
  model::Vec6 dir = model::Vec6::Zero();
  dir(axis) = negative ? -1.0 : 1.0;
  const runtime::Reach r = runtime::reach_along(l, from, dir, max, step, angle ? 1e-5 : 1e-6, frames);
  if (!r.valid) {
    error = protocol::meaning(r.stop.reason);
    return false;
  }
  j = json::object();
  j["along"] = along;
  j["unit"] = angle ? "rad" : "m";
  j["distance"] = r.distance;
  if (angle) j["distance_deg"] = r.distance / model::kDegToRad;
  j["limited"] = r.limited;
  j["max"] = max;
  j["stop"] = finding_json(r.stop);
  return true;
}

json workspace_slice_json(const runtime::CommandLimits& l, const SliceSpec& s) {
  if (s.axis_a < 0 || s.axis_a > 5 || s.axis_b < 0 || s.axis_b > 5 || s.axis_a == s.axis_b) {
    return {{"error", "the two axes must be two different pose axes"}};
  }
  if (s.n < 2 || s.n > kMaxSliceCells) return {{"error", "n must be 2.." + std::to_string(kMaxSliceCells)}};
  if (!(s.half_a > 0.0) || !(s.half_b > 0.0) || !std::isfinite(s.half_a) || !std::isfinite(s.half_b)) {
    return {{"error", "the half-widths must be positive and finite"}};
  }
  if (!s.centre.allFinite()) return {{"error", "the centre pose must be finite"}};
  json a = json::array(), b = json::array(), cells = json::array();
  const double da = 2.0 * s.half_a / (s.n - 1), db = 2.0 * s.half_b / (s.n - 1);
  for (int k = 0; k < s.n; ++k) {
    a.push_back(s.centre(s.axis_a) - s.half_a + k * da);
    b.push_back(s.centre(s.axis_b) - s.half_b + k * db);
  }
  long inside = 0;
  for (int r = 0; r < s.n; ++r) {
    json row = json::array();
    for (int c = 0; c < s.n; ++c) {
      model::Vec6 q = s.centre;
      q(s.axis_a) = a[c].get<double>();
      q(s.axis_b) = b[r].get<double>();
      const runtime::PoseFinding f = runtime::explain_pose(l, s.frames.to_platform(q));
      row.push_back(static_cast<int>(f.limit));
      inside += f.ok() ? 1 : 0;
    }
    cells.push_back(row);
  }
  json names = json::array();
  for (int k = 0; k <= static_cast<int>(PoseLimit::duration); ++k)
    names.push_back(runtime::to_string(static_cast<PoseLimit>(k)));
  json centre = json::array();
  for (int i = 0; i < 6; ++i) centre.push_back(s.centre(i));
  const double fraction = static_cast<double>(inside) / (static_cast<double>(s.n) * s.n);
  return {{"axes", {kPoseAxisNames[s.axis_a], kPoseAxisNames[s.axis_b]}},
          {"centre", centre},
          {"half", {s.half_a, s.half_b}},
          {"n", s.n},
          {"a", a},
          {"b", b},
          {"cells", cells},
          {"limits", names},
          {"inside_fraction", fraction},
          // The cells are samples: the area is the inside fraction of the sampled rectangle.
          {"inside_area", fraction * (2.0 * s.half_a + da) * (2.0 * s.half_b + db)}};
}

}  // namespace stewart::station
