#include "link/param_client.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "params/param_table.hpp"

namespace stewart::station {

bool read_param_table(LinkSession& s, int timeout_ms, std::vector<ParamRow>& rows, std::string& error) {
  rows.clear();
  std::uint16_t total = 1;
  // Bounded: the table has at most 65535 rows, in pages of kParamPageEntries.
  for (std::uint32_t first = 0; first < total && first < 0xFFFFU;) {
    protocol::Command c{};
    c.type = protocol::MsgType::param_list;
    c.param_first = static_cast<std::uint16_t>(first);
    c.param_count = protocol::kParamPageEntries;
    const Outcome o = s.request(c, timeout_ms);
    if (!o.acked() || o.pages.empty()) {
      error = "param_list from " + std::to_string(first) + ": " + (o.acked() ? "no page came" : describe(o));
      return false;
    }
    const protocol::ParamPage& p = o.pages.front();
    total = p.total;
    if (p.count == 0) break;
    for (int i = 0; i < p.count && i < protocol::kParamPageEntries; ++i) {
      const protocol::ParamEntry& e = p.entry[i];
      ParamRow r;
      r.id = e.id;
      r.integer = e.type == static_cast<std::uint8_t>(params::ParamType::integer);
      r.modes = e.modes;
      r.value = e.value;
      r.default_value = e.default_value;
      r.min = e.min;
      r.max = e.max;
      r.modified = e.modified != 0;
      r.name.assign(e.name, strnlen(e.name, sizeof e.name));
      r.unit.assign(e.unit, strnlen(e.unit, sizeof e.unit));
      rows.push_back(r);
    }
    first = p.first + p.count;
  }
  return true;
}

const ParamRow* find_row(const std::vector<ParamRow>& rows, const std::string& name_or_id) {
  for (const ParamRow& r : rows) {
    if (r.name == name_or_id) return &r;
  }
  if (!name_or_id.empty() && name_or_id.find_first_not_of("0123456789") == std::string::npos && name_or_id.size() < 6) {
    const long id = std::strtol(name_or_id.c_str(), nullptr, 10);
    for (const ParamRow& r : rows) {
      if (r.id == id) return &r;
    }
  }
  return nullptr;
}

std::string modes_text(std::uint8_t modes) {
  if (modes == 0) return "read-only";
  if (modes == params::kAnyMode) return "any mode";
  if (modes == params::kNotRunning) return "not while running";
  std::string s;
  const char* names[] = {"boot", "init", "idle", "run", "fault", "calibrate"};
  for (int b = 0; b < 6; ++b) {
    if ((modes & (1U << b)) == 0U) continue;
    if (!s.empty()) s += ", ";
    s += names[b];
  }
  return s;
}

nlohmann::ordered_json row_json(const ParamRow& r) {
  // An integer row's numbers as integers, so a backup reads as the table does.
  const auto number = [&r](double v) {
    return r.integer ? nlohmann::ordered_json(static_cast<long long>(std::llround(v))) : nlohmann::ordered_json(v);
  };
  return {{"id", r.id},
          {"name", r.name},
          {"unit", r.unit},
          {"type", r.integer ? "integer" : "real"},
          {"value", number(r.value)},
          {"default", number(r.default_value)},
          {"min", number(r.min)},
          {"max", number(r.max)},
          {"modified", r.modified},
          {"settable", modes_text(r.modes)}};
}

nlohmann::ordered_json backup_json(const std::vector<ParamRow>& rows) {
  nlohmann::ordered_json values = nlohmann::ordered_json::object();
  for (const ParamRow& r : rows) {
    if (r.modes == 0) continue;
    if (r.integer) {
      values[r.name] = static_cast<long long>(std::llround(r.value));
    } else {
      values[r.name] = r.value;
    }
  }
  return {{"format", "stewart-params"}, {"version", 1}, {"params", values}};
}

bool plan_restore(const nlohmann::ordered_json& backup, const std::vector<ParamRow>& rows,
                  std::vector<RestoreStep>& steps, std::vector<std::string>& problems) {
  steps.clear();
  problems.clear();
  if (!backup.is_object() || backup.value("format", "") != "stewart-params") {
    problems.push_back("not a parameter backup (its \"format\" is not \"stewart-params\")");
    return false;
  }
  if (!backup.contains("version") || backup["version"] != 1) {
    problems.push_back("a backup of another version (this program reads version 1)");
    return false;
  }
  const auto it = backup.find("params");
  if (it == backup.end() || !it->is_object()) {
    problems.push_back("no \"params\" object");
    return false;
  }
  for (const auto& [name, v] : it->items()) {
    const ParamRow* r = nullptr;
    for (const ParamRow& row : rows) {
      if (row.name == name) r = &row;
    }
    if (r == nullptr) {
      problems.push_back(name + ": the platform has no such parameter");
      continue;
    }
    if (!v.is_number()) {
      problems.push_back(name + ": not a number");
      continue;
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
      problems.push_back(name + ": not finite");
    } else if (r->modes == 0) {
      if (x != r->value) problems.push_back(name + ": read-only on this platform, and the backup's value differs");
    } else if (r->integer && x != std::floor(x)) {
      problems.push_back(name + ": an integer parameter, got " + v.dump());
    } else if (x < r->min || x > r->max) {
      problems.push_back(name + ": " + v.dump() + " is outside " + nlohmann::ordered_json(r->min).dump() + " .. " +
                         nlohmann::ordered_json(r->max).dump() + " " + r->unit);
    } else if (x != r->value) {
      steps.push_back(RestoreStep{r, x});
    }
  }
  if (!problems.empty()) steps.clear();
  return problems.empty();
}

std::vector<RestoreResult> send_restore(LinkSession& s, const std::vector<RestoreStep>& steps, int timeout_ms) {
  std::vector<RestoreResult> results;
  results.reserve(steps.size());
  for (const RestoreStep& step : steps) {
    protocol::Command set = protocol::make_command(protocol::MsgType::param_set);
    set.param_id = step.row->id;
    set.param_value = step.value;
    results.push_back({step.row, step.value, s.request(set, timeout_ms)});
  }
  return results;
}

}  // namespace stewart::station
