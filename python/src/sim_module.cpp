// The stepped simulation for Python (`stewart._sim`): sil/sil_session.hpp, the firmware
// object and the ODE plant in this process, stepped by the caller. The Gymnasium
// environment (issue 33) is to be written on it; stewart/sim.py is its interface.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "params/profile.hpp"
#include "protocol/link_messages.hpp"
#include "sil/sil_session.hpp"

namespace py = pybind11;

namespace stewart::python {
namespace {

using protocol::MsgType;

py::array_t<double> array(const double* v, py::ssize_t n) {
  py::array_t<double> a(n);
  auto A = a.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) A(i) = v[i];
  return a;
}

class Sim {
 public:
  Sim(std::uint64_t seed, const std::string& profile, double payload_mass_kg) {
    const params::Profile* p = params::find_profile(profile.c_str());
    if (p == nullptr) throw py::value_error("unknown profile '" + profile + "' (paper or default)");
    if (!(payload_mass_kg >= 0.0) || payload_mass_kg > 5.0) throw py::value_error("payload_mass_kg wants 0..5");
    sim::SilConfig c;
    c.seed = seed;
    c.profile = p;
    c.payload.mass_kg = payload_mass_kg;
    session_ = std::make_unique<sim::SilSession>(c);
  }
  // Ticks until IDLE (boot, the estimator's start), at most limit_ticks.
  bool boot(std::uint64_t limit_ticks) {
    py::gil_scoped_release unlocked;
    return session_->advance_until(runtime::Mode::idle, limit_ticks);
  }
  void advance(std::uint64_t ticks) {
    bool ok = false;
    {
      py::gil_scoped_release unlocked;
      ok = session_->advance(ticks);
    }
    if (!ok) throw std::runtime_error("the firmware stopped: " + session_->error());
  }
  // A command now (handled in the next tick); its seq. Replies: reply().
  std::uint16_t simple(const std::string& verb) {
    static const std::pair<const char*, MsgType> kVerbs[] = {{"arm", MsgType::arm},
                                                             {"disarm", MsgType::disarm},
                                                             {"hold", MsgType::hold},
                                                             {"clear_faults", MsgType::clear_fault}};
    for (const auto& v : kVerbs) {
      if (verb == v.first) return session_->send(protocol::make_command(v.second));
    }
    throw py::value_error("no command '" + verb + "'");
  }
  std::uint16_t go_to(const std::vector<double>& pose, double duration_s) {
    if (pose.size() != 6) throw py::value_error("goto wants a pose of 6");
    if (!(duration_s > 0.0) || duration_s > 600.0) throw py::value_error("goto wants 0 < duration_s <= 600");
    protocol::Command g = protocol::make_command(MsgType::goto_pose);
    for (int i = 0; i < 6; ++i) {
      const double v = pose[static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) throw py::value_error("goto: a pose that is not finite");
      g.pose[i] = static_cast<float>(v);
    }
    g.duration_ms = static_cast<std::uint32_t>(std::llround(duration_s * 1000.0));
    return session_->send(g);
  }
  // {"result": "ack" | "nack", "reason", "meaning"} of command `seq`, None while none came.
  py::object reply(std::uint16_t seq) const {
    const protocol::Reply* r = session_->reply_to(seq);
    if (r == nullptr) return py::none();
    py::dict d;
    d["result"] = r->type == MsgType::ack ? "ack" : "nack";
    d["reason"] = protocol::to_string(r->reason);
    d["meaning"] = r->type == MsgType::ack ? "" : protocol::meaning(r->reason);
    return std::move(d);
  }

  double time_s() const { return session_->time_s(); }
  std::string mode() const { return runtime::to_string(session_->firmware().mode()); }
  std::uint32_t faults() const { return session_->firmware().faults(); }
  // What the firmware has: its estimate [pose; Euler rates] and legs measured.
  py::array_t<double> estimate() const { return array(session_->firmware().estimate().data(), 12); }
  py::array_t<double> legs_m() const { return array(session_->firmware().legs_measured_m().data(), 6); }
  py::array_t<double> duty() const { return array(session_->duty().data(), 6); }
  // The simulator's truth (not what a controller on the board sees).
  py::array_t<double> true_pose() const { return array(session_->truth().q.data(), 6); }
  py::array_t<double> true_rates() const { return array(session_->truth().qdot.data(), 6); }

 private:
  std::unique_ptr<sim::SilSession> session_;
};

}  // namespace
}  // namespace stewart::python

PYBIND11_MODULE(_sim, m) {
  using stewart::python::Sim;
  m.doc() = "the stepped simulation (sil/sil_session.hpp) for Python";
  py::class_<Sim>(m, "Sim")
      .def(py::init<std::uint64_t, const std::string&, double>(), py::arg("seed"), py::arg("profile"),
           py::arg("payload_mass_kg"))
      .def("boot", &Sim::boot)
      .def("advance", &Sim::advance)
      .def("simple", &Sim::simple)
      .def("goto", &Sim::go_to)
      .def("reply", &Sim::reply)
      .def_property_readonly("time_s", &Sim::time_s)
      .def_property_readonly("mode", &Sim::mode)
      .def_property_readonly("faults", &Sim::faults)
      .def("estimate", &Sim::estimate)
      .def("legs_m", &Sim::legs_m)
      .def("duty", &Sim::duty)
      .def("true_pose", &Sim::true_pose)
      .def("true_rates", &Sim::true_rates);
}
