#include "hmi/hmi_requests.hpp"

#include <cmath>

#include "link/plugin_names.hpp"
#include "workspace/workspace_view.hpp"

namespace stewart::hmi {

using json = nlohmann::json;

namespace {

struct OpName {
  Op op;
  const char* name;
  bool control;
};

constexpr OpName kOps[] = {
    {Op::alive, "alive", false},
    {Op::take_control, "take_control", false},
    {Op::release_control, "release_control", false},
    {Op::arm, "arm", true},
    {Op::disarm, "disarm", false},
    {Op::hold, "hold", true},
    {Op::clear, "clear", true},
    {Op::go_to, "goto", true},
    {Op::check_pose, "check_pose", false},
    {Op::user_pose, "user_pose", false},
    {Op::workspace_slice, "workspace_slice", false},
    {Op::run, "run", true},
    {Op::motion_plan, "motion_plan", false},
    {Op::stream, "stream", true},
    {Op::stop_stream, "stop_stream", true},
    {Op::select_controller, "select_controller", true},
    {Op::select_estimator, "select_estimator", true},
    {Op::calibrate, "calibrate", true},
    {Op::calibrate_save, "calibrate_save", true},
    {Op::calibrate_discard, "calibrate_discard", true},
    {Op::param_list, "param_list", false},
    {Op::param_set, "param_set", true},
    {Op::param_save, "param_save", true},
    {Op::param_reset, "param_reset", true},
    {Op::param_backup, "param_backup", false},
    {Op::param_restore, "param_restore", true},
    {Op::record_start, "record_start", false},
    {Op::record_stop, "record_stop", false},
    {Op::recordings, "recordings", false},
    {Op::replay, "replay", false},
    {Op::replay_stop, "replay_stop", false},
};

bool number(const json& j, const char* key, double& out, std::string& error) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) {
    error = std::string("'") + key + "' must be a number";
    return false;
  }
  out = it->get<double>();
  if (!std::isfinite(out)) {
    error = std::string("'") + key + "' must be finite";
    return false;
  }
  return true;
}

bool text(const json& j, const char* key, std::string& out, std::size_t max, std::string& error) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) {
    error = std::string("'") + key + "' must be a string";
    return false;
  }
  out = it->get<std::string>();
  if (out.size() > max) {
    error = std::string("'") + key + "' is longer than " + std::to_string(max) + " bytes";
    return false;
  }
  return true;
}

bool flag(const json& j, const char* key, bool& out, std::string& error) {
  const auto it = j.find(key);
  if (it == j.end()) return true;
  if (!it->is_boolean()) {
    error = std::string("'") + key + "' must be true or false";
    return false;
  }
  out = it->get<bool>();
  return true;
}

bool pose(const json& j, model::Vec6& out, std::string& error) {
  const auto it = j.find("pose");
  if (it == j.end() || !it->is_array() || it->size() != 6) {
    error = "'pose' must be [x, y, z, roll, pitch, yaw] in m and rad";
    return false;
  }
  for (int i = 0; i < 6; ++i) {
    const json& v = (*it)[static_cast<std::size_t>(i)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      error = "'pose' must be six finite numbers";
      return false;
    }
    out(i) = v.get<double>();
  }
  return true;
}

}  // namespace

const char* to_string(Op op) {
  for (const OpName& o : kOps) {
    if (o.op == op) return o.name;
  }
  return "unknown";
}

bool needs_control(Op op) {
  for (const OpName& o : kOps) {
    if (o.op == op) return o.control;
  }
  return true;
}

bool recording_name_ok(const std::string& name) {
  if (name.size() < 6 || name.size() > 100 || name[0] == '.' || name.compare(name.size() - 5, 5, ".mcap") != 0)
    return false;
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
                    ch == '_' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

bool parse_request(const std::string& body, Request& out, std::string& error) {
  out = Request{};
  const json j = json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = "not a JSON object";
    return false;
  }
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) {
    error = "no 'op'";
    return false;
  }
  const std::string name = op->get<std::string>();
  bool known = false;
  for (const OpName& o : kOps) {
    if (name == o.name) {
      out.op = o.op;
      known = true;
    }
  }
  if (!known) {
    error = "unknown op '" + name.substr(0, 40) + "'";
    return false;
  }
  if (j.contains("id") && !number(j, "id", out.id, error)) return false;
  if (!flag(j, "confirmed", out.confirmed, error) || !flag(j, "force", out.force, error) ||
      !flag(j, "all", out.all, error) || !flag(j, "save", out.save, error)) {
    return false;
  }
  switch (out.op) {
    case Op::arm:
    case Op::calibrate:
      if (!out.confirmed) {
        error = std::string(name) + " moves the platform: the operator must confirm it";
        return false;
      }
      return true;
    case Op::go_to:
      if (!pose(j, out.pose, error) || !number(j, "duration_s", out.duration_s, error)) return false;
      if (!(out.duration_s > 0.0) || out.duration_s > kMaxGotoS) {
        error = "'duration_s' must be more than 0 and at most 600 s";
        return false;
      }
      return true;
    case Op::check_pose:
    case Op::user_pose: return pose(j, out.pose, error);
    case Op::workspace_slice: {
      if (!pose(j, out.pose, error)) return false;
      const auto axes = j.find("axes");
      if (axes == j.end() || !axes->is_array() || axes->size() != 2 || !(*axes)[0].is_string() ||
          !(*axes)[1].is_string()) {
        error = "'axes' must be two of x, y, z, roll, pitch, yaw";
        return false;
      }
      for (int k = 0; k < 2; ++k) {
        out.axes[k] = station::pose_axis((*axes)[static_cast<std::size_t>(k)].get<std::string>());
        if (out.axes[k] < 0) {
          error = "'axes' must be two of x, y, z, roll, pitch, yaw";
          return false;
        }
      }
      if (out.axes[0] == out.axes[1]) {
        error = "'axes' must be two different axes";
        return false;
      }
      const auto half = j.find("half");
      if (half != j.end()) {
        if (!half->is_array() || half->size() != 2) {
          error = "'half' must be two half-widths, m or rad";
          return false;
        }
        for (int k = 0; k < 2; ++k) {
          const json& v = (*half)[static_cast<std::size_t>(k)];
          const double limit = out.axes[k] < 3 ? 0.5 : 3.2;
          if (!v.is_number() || !(v.get<double>() > 0.0) || !(v.get<double>() <= limit)) {
            error = "'half' must be more than 0 and at most 0.5 m or 3.2 rad";
            return false;
          }
          out.half[k] = v.get<double>();
        }
      }
      return true;
    }
    case Op::run: {
      std::string s;
      if (!text(j, "scenario", s, 40, error)) return false;
      if (!control::parse_scenario(s.c_str(), out.scenario) || out.scenario == control::Scenario::stream) {
        error = "unknown scenario '" + s + "'";
        return false;
      }
      return true;
    }
    case Op::motion_plan: {
      if (!text(j, "source", out.source, 20, error)) return false;
      if (out.source == "earthquake" || out.source == "vehicle") {
        if (!text(j, "csv", out.csv, kMaxCsvBytes, error)) return false;
      }
      if (out.source == "earthquake") {
        std::string axis = "x";
        if (j.contains("axis") && !text(j, "axis", axis, 8, error)) return false;
        out.axis = station::pose_axis(axis);
        if (j.contains("units") && !text(j, "units", out.units, 8, error)) return false;
        if (out.axis < 0 || out.axis > 2 || (out.units != "g" && out.units != "m/s2")) {
          error = "an earthquake's 'axis' is x, y or z and its 'units' g or m/s2";
          return false;
        }
        return true;
      }
      if (out.source == "sea") {
        double seed = 1;
        std::string spectrum = motion::spectrum_name(out.spectrum);
        out.duration_s = 60.0;
        if ((j.contains("hs_m") && !number(j, "hs_m", out.hs_m, error)) ||
            (j.contains("tp_s") && !number(j, "tp_s", out.tp_s, error)) ||
            (j.contains("heading_deg") && !number(j, "heading_deg", out.heading_deg, error)) ||
            (j.contains("duration_s") && !number(j, "duration_s", out.duration_s, error)) ||
            (j.contains("seed") && !number(j, "seed", seed, error)) ||
            (j.contains("spectrum") && !text(j, "spectrum", spectrum, 10, error))) {
          return false;
        }
        if (!(seed >= 0 && seed <= 1e9 && seed == std::floor(seed)) ||
            !motion::parse_spectrum(spectrum, out.spectrum) || !(out.duration_s > 0.0 && out.duration_s <= kMaxGotoS)) {
          error = "a sea's 'spectrum' is jonswap or pm, its 'duration_s' at most 600 s and its 'seed' a whole number";
          return false;
        }
        out.seed = static_cast<std::uint64_t>(seed);
        return true;
      }
      if (out.source == "vehicle") {
        if (!j.contains("washout")) return true;
        out.washout = j["washout"];
        if (!out.washout.is_object() || out.washout.size() > 32) {
          error = "a vehicle's 'washout' is an object of the filter's parameters by name";
          return false;
        }
        return true;
      }
      error = "'source' is earthquake, sea or vehicle";
      return false;
    }
    case Op::stream:
      if (!text(j, "csv", out.csv, kMaxCsvBytes, error)) return false;
      if (j.contains("name") && !text(j, "name", out.name, 200, error)) return false;
      if (j.contains("smoothing") && !number(j, "smoothing", out.smoothing, error)) return false;
      if (out.smoothing < 0.0) {
        error = "'smoothing' must be >= 0";
        return false;
      }
      return true;
    case Op::select_controller: {
      std::string c;
      if (!text(j, "controller", c, 20, error)) return false;
      if (!control::parse_controller(c.c_str(), out.controller)) {
        error = "unknown controller '" + c + "' (" + station::controller_names() + ")";
        return false;
      }
      return true;
    }
    case Op::select_estimator: {
      std::string e;
      if (!text(j, "estimator", e, 20, error)) return false;
      if (!estimation::parse_estimator(e.c_str(), out.estimator)) {
        error = "unknown estimator '" + e + "' (" + station::estimator_names() + ")";
        return false;
      }
      return true;
    }
    case Op::param_set: return text(j, "name", out.name, 64, error) && number(j, "value", out.value, error);
    case Op::param_reset:
      if (out.all) return true;
      return text(j, "name", out.name, 64, error);
    case Op::param_restore: {
      const auto b = j.find("backup");
      if (b == j.end() || !b->is_object()) {
        error = "'backup' must be the backup file's JSON object";
        return false;
      }
      out.backup = nlohmann::ordered_json::parse(b->dump());
      return true;
    }
    case Op::replay:
      if (!text(j, "file", out.file, 100, error)) return false;
      if (!recording_name_ok(out.file)) {
        error = "'file' must be the name of a recording in the recordings folder";
        return false;
      }
      if (j.contains("speed") && !number(j, "speed", out.speed, error)) return false;
      if (!(out.speed >= 0.1 && out.speed <= 20.0)) {
        error = "'speed' must be 0.1 to 20";
        return false;
      }
      return true;
    default: return true;
  }
}

}  // namespace stewart::hmi
