// The stepped simulation for Python (`stewart._sim`): sil/sil_session.hpp, the firmware
// object and the ODE plant in this process, stepped by the caller. stewart/sim.py is its
// interface; the Gymnasium environment (stewart/gym.py) is written on it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "link/goto_command.hpp"
#include "model/geometry.hpp"
#include "params/profile.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/command_check.hpp"
#include "sil/platform_options.hpp"
#include "sil/sil_session.hpp"
#include "track_task.hpp"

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
  // `platform`: sil/platform_options.hpp's fields by name (payload_mass_kg, payload_offset_m,
  // pot_offset_codes, pot_span_error, noise_scale, backlash_m, friction_n), judged there.
  Sim(std::uint64_t seed, const std::string& profile, const py::dict& platform)
      : profile_(find_profile(profile)), limits_(runtime::make_command_limits(*profile_)) {
    sim::PlatformOptions o;
    for (const auto& kv : platform) {
      const std::string key = py::str(kv.first);
      if (key == "payload_offset_m") {
        const auto xyz = kv.second.cast<std::vector<double>>();
        if (xyz.size() != 3) throw py::value_error("payload_offset_m wants 3 values (m)");
        o.payload_offset_m = model::Vec3(xyz[0], xyz[1], xyz[2]);
        continue;
      }
      double* field = key == "payload_mass_kg"    ? &o.payload_mass_kg
                      : key == "pot_offset_codes" ? &o.pot_offset_codes
                      : key == "pot_span_error"   ? &o.pot_span_error
                      : key == "noise_scale"      ? &o.noise_scale
                      : key == "backlash_m"       ? &o.backlash_m
                      : key == "friction_n"       ? &o.friction_n
                                                  : nullptr;
      if (field == nullptr) throw py::value_error("no platform option '" + key + "'");
      *field = kv.second.cast<double>();
    }
    sim::SilConfig c;
    c.seed = seed;
    c.profile = profile_;
    std::string err;
    if (!sim::apply_platform(o, c, err)) throw py::value_error(err);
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
    // Finds the pots' ends and applies them, without saving (a simulation has nothing to keep).
    if (verb == "calibrate") return session_->send(protocol::make_command(MsgType::calibrate));
    throw py::value_error("no command '" + verb + "'");
  }
  std::uint16_t go_to(const std::vector<double>& pose, double duration_s) {
    if (pose.size() != 6) throw py::value_error("goto wants a pose of 6");
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = pose[static_cast<std::size_t>(i)];
    protocol::Command g{};
    const char* why = nullptr;
    if (!station::make_goto(q, duration_s, g, why)) throw py::value_error(why);
    return session_->send(g);
  }
  // A streamed point (the reference's pose, rate and acceleration at t_ms since the stream's
  // first point),
  // then `ticks` milliseconds: the firmware's answer, "" for an ack, else its nack reason.
  // One call, so that an environment's step costs one crossing into C++.
  std::string stream_step(std::uint32_t t_ms,
                          const py::array_t<double, py::array::c_style | py::array::forcecast>& pose,
                          const py::array_t<double, py::array::c_style | py::array::forcecast>& rate,
                          const py::array_t<double, py::array::c_style | py::array::forcecast>& accel,
                          std::uint64_t ticks) {
    if (pose.size() != 6 || rate.size() != 6 || accel.size() != 6) {
      throw py::value_error("stream_step wants a pose, a rate and an acceleration of 6");
    }
    protocol::Command p = protocol::make_command(MsgType::stream_point);
    p.t_ms = t_ms;
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(pose.data()[i]) || !std::isfinite(rate.data()[i]) || !std::isfinite(accel.data()[i])) {
        throw py::value_error("stream_step: a point that is not finite");
      }
      p.pose[i] = static_cast<float>(pose.data()[i]);
      p.rate[i] = static_cast<float>(rate.data()[i]);
      p.accel[i] = static_cast<float>(accel.data()[i]);
    }
    const std::uint16_t seq = session_->send(p);
    advance(ticks == 0 ? 1 : ticks);
    const protocol::Reply* r = session_->reply_to(seq);
    if (r == nullptr) return "no reply";
    return r->type == MsgType::ack ? std::string() : std::string(protocol::to_string(r->reason));
  }
  // What the firmware has and what is true, in one array (stewart/sim.py names the slices):
  // estimate 12, legs measured 6, duties 6, true pose 6, true rates 6.
  py::array_t<double> state() const {
    py::array_t<double> a(kStateSize);
    double* o = a.mutable_data();
    const model::Vec12 e = session_->firmware().estimate();
    const model::Vec6 legs = session_->firmware().legs_measured_m();
    const sim::PlantState t = session_->truth();
    for (int i = 0; i < 12; ++i) o[i] = e(i);
    for (int i = 0; i < 6; ++i) {
      o[12 + i] = legs(i);
      o[18 + i] = session_->duty()(i);
      o[24 + i] = t.q(i);
      o[30 + i] = t.qdot(i);
    }
    return a;
  }
  static constexpr py::ssize_t kStateSize = 36;
  // Whether the platform can be held at `pose`: "" or the firmware's nack reason (its own
  // check, runtime/command_check.hpp, with the compiled-in soft-limit margin).
  std::string check_pose(const std::vector<double>& pose) const {
    if (pose.size() != 6) throw py::value_error("check_pose wants a pose of 6");
    model::Vec6 q;
    for (int i = 0; i < 6; ++i) q(i) = pose[static_cast<std::size_t>(i)];
    const protocol::NackReason r = runtime::check_pose(limits_, q);
    return r == protocol::NackReason::none ? std::string() : std::string(protocol::to_string(r));
  }
  // Whether the firmware would take a streamed point of this pose and rate: "" or its reason.
  std::string check_stream_point(const py::array_t<double, py::array::c_style | py::array::forcecast>& pose,
                                 const py::array_t<double, py::array::c_style | py::array::forcecast>& rate) const {
    if (pose.size() != 6 || rate.size() != 6) throw py::value_error("check_stream_point wants a pose and a rate of 6");
    model::Vec6 q, qdot;
    for (int i = 0; i < 6; ++i) {
      q(i) = pose.data()[i];
      qdot(i) = rate.data()[i];
    }
    const protocol::NackReason r = runtime::check_stream_point(limits_, q, qdot, model::Vec6::Zero());
    return r == protocol::NackReason::none ? std::string() : std::string(protocol::to_string(r));
  }
  py::array_t<double> home_pose() const {
    const model::Vec6 h = model::home_pose(profile_->geometry);
    return array(h.data(), 6);
  }
  double max_leg_speed_m_s() const { return limits_.max_leg_speed_m_s; }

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

  sim::SilSession& session() { return *session_; }
  const runtime::CommandLimits& limits() const { return limits_; }

 private:
  static const params::Profile* find_profile(const std::string& name) {
    const params::Profile* p = params::find_profile(name.c_str());
    if (p == nullptr) throw py::value_error("unknown profile '" + name + "' (paper or default)");
    return p;
  }
  const params::Profile* profile_;
  runtime::CommandLimits limits_;
  std::unique_ptr<sim::SilSession> session_;
};

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

const double* six(const Doubles& a, const char* what) {
  if (a.size() != 6) throw py::value_error(std::string(what) + " wants 6 values");
  return a.data();
}

// The environment's task (track_task.hpp) on a Sim, which it keeps alive.
class Track {
 public:
  // amp, omega_rad_s, phase_rad: (kTargetTones, 6); home, action_scale: 6; weights: error_m,
  // error_rad, effort, refused, fault.
  Track(Sim& sim, const Doubles& amp, const Doubles& omega, const Doubles& phase, const Doubles& home,
        const Doubles& action_scale, const std::vector<double>& weights, bool observe_truth)
      : sim_(sim), truth_(observe_truth) {
    const py::ssize_t n = kTargetTones * 6;
    if (amp.size() != n || omega.size() != n || phase.size() != n) {
      throw py::value_error("the target wants amplitudes, frequencies and phases of (2, 6)");
    }
    if (weights.size() != 5) throw py::value_error("the reward wants 5 weights");
    TrackTarget t;
    const double* h = six(home, "home");
    const double* sc = six(action_scale, "action_scale");
    model::Vec6 scale;
    for (int i = 0; i < 6; ++i) {
      t.home(i) = h[i];
      scale(i) = sc[i];
    }
    for (int k = 0; k < kTargetTones; ++k) {
      for (int i = 0; i < 6; ++i) {
        t.amp[k][i] = amp.data()[k * 6 + i];
        t.omega_rad_s[k][i] = omega.data()[k * 6 + i];
        t.phase_rad[k][i] = phase.data()[k * 6 + i];
      }
    }
    const TrackWeights w{weights[0], weights[1], weights[2], weights[3], weights[4]};
    task_ = std::make_unique<TrackTask>(sim.session(), sim.limits(), t, scale, w);
  }
  std::string begin() {
    protocol::NackReason r;
    const std::uint64_t before = sim_.session().ticks();
    {
      py::gil_scoped_release unlocked;
      r = task_->begin();
    }
    if (sim_.session().ticks() != before + TrackTask::kTicksPerStep)
      throw std::runtime_error("the firmware stopped: " + sim_.session().error());
    return r == protocol::NackReason::none ? std::string() : protocol::to_string(r);
  }
  py::array_t<float> observe() const {
    py::array_t<float> o(truth_ ? TrackTask::kObservationWithTruth : TrackTask::kObservation);
    task_->observe(o.mutable_data(), truth_);
    return o;
  }
  // (observation, reward, terminated, refused reason or "", error_m, error_rad)
  py::tuple step(const Doubles& action) {
    const double* a = six(action, "an action");
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite(a[i])) throw py::value_error("an action that is not finite");
    }
    TrackStep r{};
    bool ok = false;
    {
      py::gil_scoped_release unlocked;
      ok = task_->step(a, r);
    }
    if (!ok) throw std::runtime_error("the firmware stopped: " + sim_.session().error());
    const char* refused = r.refused == protocol::NackReason::none ? "" : protocol::to_string(r.refused);
    return py::make_tuple(observe(), r.reward, r.terminated, refused, r.error_m, r.error_rad);
  }
  py::array_t<double> setpoint() const { return array(task_->setpoint().data(), 6); }

 private:
  Sim& sim_;
  bool truth_;
  std::unique_ptr<TrackTask> task_;
};

}  // namespace
}  // namespace stewart::python

PYBIND11_MODULE(_sim, m) {
  using stewart::python::Sim;
  using stewart::python::Track;
  m.doc() = "the stepped simulation (sil/sil_session.hpp) for Python";
  py::class_<Sim>(m, "Sim")
      .def(py::init<std::uint64_t, const std::string&, const py::dict&>(), py::arg("seed"), py::arg("profile"),
           py::arg("platform"))
      .def("boot", &Sim::boot)
      .def("advance", &Sim::advance)
      .def("simple", &Sim::simple)
      .def("goto", &Sim::go_to)
      .def("reply", &Sim::reply)
      .def("stream_step", &Sim::stream_step)
      .def("state", &Sim::state)
      .def("check_pose", &Sim::check_pose)
      .def("check_stream_point", &Sim::check_stream_point)
      .def("home_pose", &Sim::home_pose)
      .def_property_readonly("max_leg_speed_m_s", &Sim::max_leg_speed_m_s)
      .def_property_readonly("time_s", &Sim::time_s)
      .def_property_readonly("mode", &Sim::mode)
      .def_property_readonly("faults", &Sim::faults)
      .def("estimate", &Sim::estimate)
      .def("legs_m", &Sim::legs_m)
      .def("duty", &Sim::duty)
      .def("true_pose", &Sim::true_pose)
      .def("true_rates", &Sim::true_rates);
  py::class_<Track>(m, "Track")
      .def(py::init<Sim&, const stewart::python::Doubles&, const stewart::python::Doubles&,
                    const stewart::python::Doubles&, const stewart::python::Doubles&, const stewart::python::Doubles&,
                    const std::vector<double>&, bool>(),
           py::keep_alive<1, 2>())
      .def("begin", &Track::begin)
      .def("observe", &Track::observe)
      .def("step", &Track::step)
      .def("setpoint", &Track::setpoint);
}
