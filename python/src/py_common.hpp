// What the native module's binding files share: the station's JSON answers (finding_json,
// telemetry_json, the motion summaries) as Python objects, through Python's own json module;
// a profile by its name as Python's error when it is unknown; and numbers as a numpy array.
#pragma once

#include <pybind11/numpy.h>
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

// n values (a fixed-point or float field, a std::vector's data) as doubles, times `scale`.
template <class T>
pybind11::array_t<double> doubles(const T* v, pybind11::ssize_t n, double scale = 1.0) {
  pybind11::array_t<double> a(n);
  double* o = a.mutable_data();
  for (pybind11::ssize_t i = 0; i < n; ++i) o[i] = static_cast<double>(v[i]) * scale;
  return a;
}

}  // namespace stewart::python
