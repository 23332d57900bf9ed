// What the native module's binding files share: the station's JSON answers (finding_json,
// telemetry_json, the motion summaries) as Python objects, through Python's own json module,
// and a profile by its name as Python's error when it is unknown.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include <nlohmann/json.hpp>

#include "params/profile.hpp"

namespace stewart::python {

inline pybind11::object json_to_python(const nlohmann::ordered_json& j) {
  return pybind11::module_::import("json").attr("loads")(j.dump());
}

inline const params::Profile& profile_named(const std::string& profile) {
  const params::Profile* p = params::find_profile(profile.c_str());
  if (p == nullptr) throw pybind11::value_error("unknown profile '" + profile + "' (paper or default)");
  return *p;
}

}  // namespace stewart::python
