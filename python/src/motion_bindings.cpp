#include "motion_bindings.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "motion/motion_report.hpp"
#include "py_common.hpp"
#include "workspace/workspace_view.hpp"

namespace py = pybind11;

namespace stewart::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> column(const std::vector<double>& v) {
  return doubles(v.data(), static_cast<py::ssize_t>(v.size()));
}

// {"t": [n], "poses": [n x 6], "motion_first", "summary": {...}, "series": {"t", names...}}.
py::dict motion_dict(const motion::MotionPlan& plan, const nlohmann::ordered_json& summary, const motion::Series& s) {
  const py::ssize_t n = static_cast<py::ssize_t>(plan.poses.size());
  py::array_t<double> t(n), poses({n, static_cast<py::ssize_t>(6)});
  auto T = t.mutable_unchecked<1>();
  auto P = poses.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    T(k) = static_cast<double>(k) * plan.dt_s;
    for (py::ssize_t i = 0; i < 6; ++i) P(k, i) = plan.poses[static_cast<std::size_t>(k)](static_cast<int>(i));
  }
  py::dict series;
  const std::size_t rows = s.columns.empty() ? 0 : s.columns.front().size();
  std::vector<double> st(rows);
  for (std::size_t k = 0; k < rows; ++k) st[k] = static_cast<double>(k) * s.dt_s;
  series["t"] = column(st);
  for (std::size_t c = 0; c < s.names.size(); ++c) series[s.names[c].c_str()] = column(s.columns[c]);
  py::dict d;
  d["t"] = t;
  d["poses"] = poses;
  d["motion_first"] = plan.motion_first;
  d["summary"] = json_to_python(summary);
  d["series"] = series;
  return d;
}

std::vector<double> values(const Doubles& a, const char* what) {
  if (a.ndim() != 1) throw py::value_error(std::string(what) + " wants a 1-D array");
  return std::vector<double>(a.data(), a.data() + a.size());
}

py::dict earthquake(const Doubles& accel_m_s2, double dt_s, const std::string& axis, const std::string& profile,
                    double margin) {
  motion::AccelRecord record{dt_s, values(accel_m_s2, "earthquake: accel_m_s2")};
  motion::EarthquakeFit fit;
  fit.axis = station::pose_axis(axis);
  if (fit.axis < 0 || fit.axis > 2) throw py::value_error("earthquake: axis is x, y or z");
  fit.margin = margin;
  const motion::EarthquakeResult r = motion::fit_earthquake(profile_named(profile), record, fit);
  if (!r.ok) throw py::value_error("earthquake: " + r.error);
  return motion_dict(r.plan, motion::earthquake_summary(r, axis), motion::earthquake_series(r));
}

py::dict sea(const std::string& spectrum, double hs_m, double tp_s, double heading_deg, double duration_s,
             std::uint64_t seed, const std::string& profile) {
  motion::SeaState s;
  if (!motion::parse_spectrum(spectrum, s.spectrum)) throw py::value_error("sea: spectrum is jonswap or pm");
  s.significant_height_m = hs_m;
  s.peak_period_s = tp_s;
  s.heading_deg = heading_deg;
  motion::set_duration(s, duration_s);
  s.seed = seed;
  const params::Profile& p = profile_named(profile);
  const motion::SeaResult r = motion::sea_motion(p, s);
  if (!r.ok) throw py::value_error("sea: " + r.error);
  return motion_dict(r.plan, motion::sea_summary(r, s), motion::sea_series(r, model::home_pose(p.geometry)));
}

py::dict washout(const Doubles& specific_force, const Doubles& rate, double dt_s, const py::dict& params,
                 const std::string& profile) {
  if (specific_force.ndim() != 2 || specific_force.shape(1) != 3 || rate.ndim() != 2 || rate.shape(1) != 3 ||
      rate.shape(0) != specific_force.shape(0)) {
    throw py::value_error("washout: specific_force and rate want the same number of rows of 3");
  }
  nlohmann::ordered_json values = nlohmann::ordered_json::object();
  for (const auto& item : params) values[py::str(item.first).cast<std::string>()] = item.second.cast<double>();
  motion::WashoutParams w;
  std::string error;
  if (!motion::washout_from_json(values, w, error)) throw py::value_error("washout: " + error);
  motion::VehicleRecord record;
  record.dt_s = dt_s;
  const double* sf = specific_force.data();
  const double* r = rate.data();
  for (py::ssize_t k = 0; k < specific_force.shape(0); ++k) {
    record.samples.push_back({{sf[3 * k], sf[3 * k + 1], sf[3 * k + 2]}, {r[3 * k], r[3 * k + 1], r[3 * k + 2]}});
  }
  const motion::WashoutResult res = motion::washout(profile_named(profile), record, w);
  if (!res.ok) throw py::value_error("washout: " + res.error);
  return motion_dict(res.plan, motion::washout_summary(res), motion::washout_series(res, record, w));
}

py::object washout_parameters() { return json_to_python(motion::washout_parameters_json()); }

}  // namespace

void add_motion(py::module_& m) {
  m.def("motion_earthquake", &earthquake, py::arg("accel_m_s2"), py::arg("dt_s"), py::arg("axis"), py::arg("profile"),
        py::arg("margin"));
  m.def("motion_sea", &sea, py::arg("spectrum"), py::arg("hs_m"), py::arg("tp_s"), py::arg("heading_deg"),
        py::arg("duration_s"), py::arg("seed"), py::arg("profile"));
  m.def("motion_washout", &washout, py::arg("specific_force"), py::arg("rate"), py::arg("dt_s"), py::arg("params"),
        py::arg("profile"));
  m.def("washout_parameters", &washout_parameters);
}

}  // namespace stewart::python
