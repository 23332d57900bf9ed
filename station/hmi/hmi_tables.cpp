#include "hmi/hmi_tables.hpp"

#include <cmath>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"
#include "control/reference.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/param_table.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "link/link_session.hpp"
#include "link/telemetry_view.hpp"

namespace stewart::hmi {

using json = nlohmann::ordered_json;

namespace {

json vec3(const model::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

template <class E>
json names(int first, int last) {
  json a = json::array();
  for (int i = first; i <= last; ++i) a.push_back(runtime::to_string(static_cast<E>(i)));
  return a;
}

}  // namespace

json telemetry_message(const char* type, const protocol::Telemetry& t, std::int64_t host_ns) {
  return {{"type", type}, {"host_ns", host_ns}, {"t", station::telemetry_json(t)}};
}

json protocol_tables_json() {
  json t;
  t["modes"] = names<runtime::Mode>(0, static_cast<int>(runtime::Mode::calibrate));
  json faults = json::array();
  for (const runtime::FaultInfo& f : runtime::kFaultTable) {
    for (std::uint32_t k = 0; k < f.bits; ++k) {
      char name[32];
      if (!runtime::fault_name(f.first_bit + k, name, sizeof name)) continue;
      faults.push_back(
          {{"bit", f.first_bit + k}, {"name", name}, {"meaning", f.meaning}, {"action", f.action}, {"clear", f.clear}});
    }
  }
  t["faults"] = faults;
  json counters = json::array();
  for (const runtime::CounterInfo& c : runtime::kCounterTable)
    counters.push_back({{"name", c.name}, {"meaning", c.meaning}});
  t["counters"] = counters;
  json nacks = json::object();  // every reason the platform sends (pending stays inside it)
#define STEWART_HMI_NACK(name, code, words) \
  if (protocol::NackReason::name != protocol::NackReason::pending) nacks[#name] = words;
  STEWART_NACK_REASONS(STEWART_HMI_NACK)
#undef STEWART_HMI_NACK
  t["nack_reasons"] = nacks;
  json scenarios = json::array();
  for (const control::Scenario s :
       {control::Scenario::step, control::Scenario::sine, control::Scenario::sine_paper, control::Scenario::hold}) {
    control::ReferenceGenerator g;
    g.start(s, model::Vec6::Zero());
    const double d = g.duration_s();
    scenarios.push_back({{"name", control::to_string(s)}, {"duration_s", std::isfinite(d) ? json(d) : json()}});
  }
  t["scenarios"] = scenarios;
  json controllers = json::array();
  for (const control::ControllerInfo& c : control::kControllerTable) {
    controllers.push_back({{"id", static_cast<int>(c.id)}, {"name", c.name}, {"about", c.about}});
  }
  t["controllers"] = controllers;
  json estimators = json::array();
  for (const estimation::EstimatorInfo& e : estimation::kEstimatorTable) {
    estimators.push_back({{"id", static_cast<int>(e.id)}, {"name", e.name}, {"about", e.about}});
  }
  t["estimators"] = estimators;
  t["cal_phases"] = names<runtime::CalPhase>(0, static_cast<int>(runtime::CalPhase::aborted));
  t["cal_reasons"] = names<runtime::CalReason>(0, static_cast<int>(runtime::CalReason::storage_failed));
  t["cal_results"] = names<runtime::CalLegResult>(0, static_cast<int>(runtime::CalLegResult::span));
  json meanings = json::object();
  for (std::size_t i = 0; i < params::kParamCount; ++i)
    meanings[params::kParamTable[i].name] = params::kParamTable[i].meaning;
  t["param_meanings"] = meanings;
  return t;
}

void axis_range(const runtime::CommandLimits& limits, const model::Vec6& home, int axis, double& low, double& high,
                const model::UserFrames* frames) {
  const bool angle = axis >= 3;
  for (int dir = -1; dir <= 1; dir += 2) {
    model::Vec6 d = model::Vec6::Zero();
    d(axis) = dir;
    // The firmware's own reach search, to 0.1 mm or 0.01 deg.
    const runtime::Reach r = runtime::reach_along(limits, home, d, angle ? kAxisReachRad : kAxisReachM,
                                                  angle ? 0.01 : 1e-3, angle ? 1.745e-4 : 1e-4, frames);
    (dir < 0 ? low : high) = home(axis) + dir * r.distance;
  }
}

json axis_ranges_json(const runtime::CommandLimits& limits, const model::Vec6& home, const model::UserFrames* frames) {
  json axes = json::array();
  for (int a = 0; a < 6; ++a) {
    double lo = 0, hi = 0;
    axis_range(limits, home, a, lo, hi, frames);
    axes.push_back({lo, hi});
  }
  return axes;
}

json geometry_json(const params::Profile& p, const runtime::CommandLimits& limits) {
  const model::JointGeometry g = model::make_geometry(p.geometry);
  json base = json::array(), platform = json::array();
  for (int i = 0; i < params::kLegs; ++i) {
    base.push_back(vec3(g.base[i]));
    platform.push_back(vec3(g.platform[i]));
  }
  const model::Vec6 home = model::home_pose(p.geometry);
  const json axes = axis_ranges_json(limits, home);
  json h = json::array();
  for (int i = 0; i < 6; ++i) h.push_back(home(i));
  return {{"base_m", base},
          {"platform_m", platform},
          {"leg_min_m", g.leg_min_m},
          {"leg_max_m", g.leg_max_m},
          {"soft_min_m", limits.leg_min_m},
          {"soft_max_m", limits.leg_max_m},
          {"max_leg_speed_m_s", limits.max_leg_speed_m_s},
          {"home", h},
          {"axis_range", axes},
          {"euler", "R = Rz(yaw) Ry(pitch) Rx(roll), {P} to {B}"}};
}

json pose_check_json(const runtime::CommandLimits& limits, const model::Vec6& user_pose,
                     const model::UserFrames& frames) {
  const model::Vec6 pose = frames.to_platform(user_pose);
  const protocol::NackReason r = runtime::check_pose(limits, pose);
  json legs = json::array(), inside = json::array();
  bool finite = true;
  for (int i = 0; i < 6; ++i) finite = finite && std::isfinite(pose(i));
  if (finite) {
    model::Legs l;
    model::inverse_kinematics(limits.geometry, pose, l);
    for (int i = 0; i < params::kLegs; ++i) {
      const double len = l.length_m(i);
      legs.push_back(std::isfinite(len) ? json(len) : json());
      inside.push_back(std::isfinite(len) && len >= limits.leg_min_m && len <= limits.leg_max_m);
    }
  }
  json j{{"ok", r == protocol::NackReason::none}, {"legs_m", legs}, {"inside", inside}};
  if (r != protocol::NackReason::none) {
    j["reason"] = protocol::to_string(r);
    j["meaning"] = protocol::meaning(r);
  }
  // Which limit, by how much, in words (the same words as stewart_model check), and the
  // joints' tilts.
  j["finding"] = station::finding_json(runtime::explain_pose(limits, pose));
  if (finite) j["joints"] = station::joint_angles_json(limits, pose);
  return j;
}

}  // namespace stewart::hmi
