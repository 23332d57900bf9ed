// The Python package's native part (`stewart._stewart`): the station's own link code
// (station/link: PlatformLink, LinkSession, the signer, the parameter client, the goto's
// arrival; station/record: recordings) behind a small surface that stewart/__init__.py turns
// into Python's idiom (exceptions, `with`, numpy arrays). Nothing of the link, the signing
// or the recordings is written twice.
//
// A LinkSession is single-threaded and must be pumped (the heartbeat, telemetry): a thread
// of the Platform's own pumps it every couple of milliseconds, and every call takes the
// same lock, with Python's lock released, so that a script that sleeps or computes keeps its
// platform's heartbeat going.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "control/controller_table.hpp"
#include "control/reference.hpp"
#include "estimation/estimator_table.hpp"
#include "link/arrival.hpp"
#include "link/goto_command.hpp"
#include "link/param_client.hpp"
#include "link/platform_link.hpp"
#include "link/stream_feeder.hpp"
#include "link/telemetry_view.hpp"
#include "model/geometry.hpp"
#include "model/frames.hpp"
#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "runtime/command_check.hpp"
#include "workspace/workspace_view.hpp"
#include "params/profile.hpp"
#include "protocol/link_messages.hpp"
#include "record/link_recorder.hpp"
#include "record/recorded_telemetry.hpp"
#include "runtime/scenario_ids.hpp"
#include "trajectory/trajectory.hpp"
#include "cli/param_assignment.hpp"
#include "motion_bindings.hpp"
#include "py_common.hpp"

namespace py = pybind11;

namespace stewart::python {
namespace {

using protocol::MsgType;
using station::Outcome;

// An outcome as Python sees it: {"result": "ack" | "nack" | "timeout" | "send_failed",
// "reason", "meaning", "rtt_ms"}; stewart/__init__.py raises on anything but an ack.
py::dict outcome_dict(const char* command, const Outcome& o) {
  static const char* const kKinds[] = {"ack", "nack", "timeout", "send_failed"};
  py::dict d;
  d["command"] = command;
  d["result"] = kKinds[static_cast<int>(o.kind)];
  d["reason"] = protocol::to_string(o.reason);
  d["meaning"] = o.kind == Outcome::Kind::nack ? protocol::meaning(o.reason) : "";
  d["rtt_ms"] = o.rtt_ms;
  return d;
}

// Telemetry frames as columns: times, modes, estimate and reference [n x 12], legs, duties,
// forces [n x 6], faults, the platform's numbering.
py::dict columns(const std::vector<protocol::Telemetry>& frames) {
  const auto n = static_cast<py::ssize_t>(frames.size());
  py::array_t<double> t(n), est({n, py::ssize_t{12}}), ref({n, py::ssize_t{12}}), legs({n, py::ssize_t{6}}),
      duty({n, py::ssize_t{6}}), force({n, py::ssize_t{6}}), user({n, py::ssize_t{6}});
  py::array_t<std::uint8_t> mode(n), controller(n), estimator(n);
  py::array_t<std::uint32_t> faults(n);
  py::array_t<std::uint16_t> seq(n);
  auto T = t.mutable_unchecked<1>();
  auto E = est.mutable_unchecked<2>();
  auto R = ref.mutable_unchecked<2>();
  auto L = legs.mutable_unchecked<2>();
  auto D = duty.mutable_unchecked<2>();
  auto F = force.mutable_unchecked<2>();
  auto U = user.mutable_unchecked<2>();
  auto M = mode.mutable_unchecked<1>();
  auto C = controller.mutable_unchecked<1>();
  auto S = estimator.mutable_unchecked<1>();
  auto X = faults.mutable_unchecked<1>();
  auto Q = seq.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) {
    const protocol::Telemetry& f = frames[static_cast<std::size_t>(k)];
    T(k) = f.time_ms * 1e-3;
    for (py::ssize_t i = 0; i < 12; ++i) {
      E(k, i) = f.estimate[i];
      R(k, i) = f.reference[i];
    }
    const model::Vec6 u = station::pose_user(f);
    for (py::ssize_t i = 0; i < 6; ++i) {
      L(k, i) = f.legs_m[i];
      D(k, i) = f.duty_q15[i] / 32768.0;
      F(k, i) = f.force_n[i];
      U(k, i) = u(i);
    }
    M(k) = f.mode;
    C(k) = f.controller;
    S(k) = f.estimator;
    X(k) = f.faults;
    Q(k) = f.seq;
  }
  py::dict d;
  d["t"] = t;
  d["estimate"] = est;
  d["reference"] = ref;
  d["legs_m"] = legs;
  d["duty"] = duty;
  d["force_n"] = force;
  d["pose_user"] = user;
  d["mode"] = mode;
  d["controller"] = controller;
  d["estimator"] = estimator;
  d["faults"] = faults;
  d["seq"] = seq;
  return d;
}

// One frame for a loop that answers it (offboard control): its time and numbering, what the
// firmware estimates and commands, and the offboard round trip it reports.
py::dict frame_dict(const protocol::Telemetry& f, double host_s) {
  py::dict d;
  d["time_ms"] = f.time_ms;
  d["seq"] = f.seq;
  d["host_s"] = host_s;  // when this program had it (time.monotonic's clock)
  d["mode"] = station::mode_name(f.mode);
  d["scenario"] = station::scenario_name(f.scenario);
  d["faults"] = f.faults;
  d["estimate"] = doubles(f.estimate, 12);
  d["reference"] = doubles(f.reference, 12);
  d["legs_m"] = doubles(f.legs_m, 6);
  d["duty"] = doubles(f.duty_q15, 6, 1.0 / 32768.0);
  d["force_n"] = doubles(f.force_n, 6);
  d["offboard_frame_ms"] = f.offboard_frame_ms;
  d["offboard_arrival_ms"] = f.offboard_arrival_ms;
  d["offboard_latency_ms"] = f.offboard_latency_ms;
  // The user's frames (docs/frames.md) and the estimate's pose in them.
  const model::Vec6 u = station::pose_user(f);
  d["pose_user"] = doubles(u.data(), 6);
  py::dict user_frames;
  user_frames["work"] = doubles(f.frames, 6);
  user_frames["tool"] = doubles(f.frames + 6, 6);
  user_frames["pivot"] = doubles(f.frames + 12, 3);
  d["user_frames"] = user_frames;
  return d;
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

void six_floats(const Doubles& a, const char* what, float (&out)[6]) {
  if (a.size() != 6) throw py::value_error(std::string(what) + " wants 6 values");
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(a.data()[i])) throw py::value_error(std::string(what) + ": a value that is not finite");
    out[i] = static_cast<float>(a.data()[i]);
  }
}

class Platform {
 public:
  Platform(const std::string& udp, const std::string& serial, const std::string& shared, unsigned baud, bool twin,
           const std::vector<std::string>& twin_args, const std::string& twin_program, const std::string& key_file,
           bool insecure, double timeout_s, std::size_t buffer)
      : timeout_ms_(static_cast<int>(timeout_s * 1000.0)), ring_(buffer > 0 ? buffer : 1) {
    if (!(timeout_s > 0.0) || timeout_s > 600.0) throw py::value_error("timeout_s wants 0 < s <= 600");
    station::LinkSpec spec;
    spec.udp = udp;
    spec.serial = serial;
    spec.shared = shared;
    spec.baud = baud;
    spec.twin = twin;
    spec.twin_args = twin_args;
    spec.twin_program = twin_program;
    spec.key_file = key_file;
    spec.unsigned_commands = insecure;
    std::string error;
    const station::PlatformLink::Opened opened = link_.open(spec, true, error);
    if (opened == station::PlatformLink::Opened::usage) throw py::value_error(error);
    if (opened == station::PlatformLink::Opened::failed) throw py::value_error(error);
    notice_ = link_.notice();
    bool attached = false;
    {
      py::gil_scoped_release unlocked;
      link_.session().set_telemetry_sink(&Platform::on_telemetry, this);
      attached = link_.attach(true, timeout_ms_, error);
    }
    if (!attached) throw py::value_error(error);
    pump_ = std::thread([this] { pump(); });
  }
  ~Platform() { close(); }
  Platform(const Platform&) = delete;
  Platform& operator=(const Platform&) = delete;

  void close() {
    if (!pump_.joinable()) return;
    stop_ = true;
    pump_.join();
    std::lock_guard<std::mutex> lock(m_);
    if (recorder_) {
      link_.session().set_tap(nullptr);
      recorder_->close();
      recorder_.reset();
    }
    link_.session().set_heartbeat(false);
  }
  bool closed() const { return !pump_.joinable(); }

  py::dict request(const char* name, const protocol::Command& c) {
    Outcome o;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      o = link_.session().request(c, timeout_ms_);
    }
    return outcome_dict(name, o);
  }
  py::dict simple(const std::string& verb) {
    static const std::pair<const char*, MsgType> kVerbs[] = {{"arm", MsgType::arm},
                                                             {"disarm", MsgType::disarm},
                                                             {"hold", MsgType::hold},
                                                             {"clear_faults", MsgType::clear_fault},
                                                             {"release_control", MsgType::release_control},
                                                             {"heartbeat", MsgType::heartbeat}};
    for (const auto& v : kVerbs) {
      if (verb == v.first) return request(v.first, protocol::make_command(v.second));
    }
    throw py::value_error("no command '" + verb + "'");
  }
  py::dict take_control(bool take_over) {
    protocol::Command c = protocol::make_command(MsgType::take_control);
    c.take_over = take_over ? 1U : 0U;
    return request("take_control", c);
  }
  py::dict go_to(const std::vector<double>& pose, double duration_s) {
    if (pose.size() != 6) throw py::value_error("goto wants a pose of 6: x y z (m), roll pitch yaw (rad)");
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = pose[static_cast<std::size_t>(i)];
    protocol::Command g{};
    const char* why = nullptr;
    if (!station::make_goto(q, duration_s, g, why)) throw py::value_error(why);
    return request("goto", g);
  }
  // A relative move (PI's MRW / MRT) from where the reference is, in the user's frames:
  // along and about the work frame's axes, or the tool's as they are now. The goto it sends,
  // with its target.
  py::dict move(const std::vector<double>& delta, const std::string& frame, double duration_s) {
    if (delta.size() != 6) throw py::value_error("move wants a delta of 6: dx dy dz (m), droll dpitch dyaw (rad)");
    if (frame != "work" && frame != "tool") throw py::value_error("move: frame is 'work' or 'tool'");
    model::Vec6 step, reference;
    for (int i = 0; i < 6; ++i) {
      step(i) = delta[static_cast<std::size_t>(i)];
      if (!std::isfinite(step(i))) throw py::value_error("move: a value that is not finite");
    }
    model::FrameParams fp;
    bool known = false;
    {
      // The frames come in their own report, ten a second (protocol::Frames): wait for it
      // rather than take the defaults. The session is polled by the pump, under m_.
      py::gil_scoped_release unlocked;
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(2500);
      while (!known && std::chrono::steady_clock::now() < end) {
        {
          std::lock_guard<std::mutex> lock(m_);
          known = frames_ != 0 && link_.session().have_frames();
          if (known) {
            for (int i = 0; i < 6; ++i) reference(i) = latest_.reference[i];
            fp = station::frames_of(latest_);
          }
        }
        if (!known) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    if (!known) throw py::value_error("move: no frames report from the platform in 2.5 s: nothing sent");
    const model::UserFrames frames(fp);
    const model::Vec6 target = model::relative_move(frames.to_user(reference), step,
                                                    frame == "tool" ? model::MoveFrame::tool : model::MoveFrame::work);
    std::vector<double> pose(target.data(), target.data() + 6);
    py::dict d = go_to(pose, duration_s);
    d["target"] = doubles(target.data(), 6);
    return d;
  }
  // Waits (Python's lock released) until the goto to `pose` stands still within its
  // tolerance (station::Arrival), or `timeout_s`: {"arrived", "standing_still", "error_m",
  // "error_rad"}.
  py::dict wait_arrived(const std::vector<double>& pose, double timeout_s) {
    if (pose.size() != 6) throw py::value_error("wait_arrived wants a pose of 6");
    float target[6];
    for (int i = 0; i < 6; ++i) target[i] = static_cast<float>(pose[static_cast<std::size_t>(i)]);
    station::Arrival arrival(target);
    bool there = false;
    double m = 0.0, rad = 0.0;
    {
      py::gil_scoped_release unlocked;
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      std::uint64_t seen = 0;
      while (!there && std::chrono::steady_clock::now() < end) {
        {
          std::lock_guard<std::mutex> lock(m_);
          if (frames_ != seen) {
            seen = frames_;
            there = arrival.update(latest_);
          }
          arrival.error_of(latest_, m, rad);
        }
        if (!there) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
    py::dict d;
    d["arrived"] = there;
    d["standing_still"] = arrival.still();
    d["error_m"] = m;
    d["error_rad"] = rad;
    return d;
  }
  py::dict run(const std::string& name) {
    control::Scenario s;
    if (!control::parse_scenario(name.c_str(), s) || s == control::Scenario::stream) {
      throw py::value_error("unknown scenario '" + name + "' (hold, step, sine, sine-paper)");
    }
    protocol::Command r = protocol::make_command(MsgType::run_scenario);
    r.scenario = static_cast<std::uint8_t>(runtime::scenario_id(s));
    return request("run", r);
  }
  // IDLE -> CALIBRATE: find every pot's ends; `save` keeps what a passed calibration finds.
  py::dict calibrate(bool save) {
    protocol::Command c = protocol::make_command(MsgType::calibrate);
    c.calibrate_flags = save ? protocol::kCalibrateSave : 0U;
    return request("calibrate", c);
  }
  py::dict select_controller(const std::string& name) {
    control::ControllerId id;
    if (!control::parse_controller(name.c_str(), id)) throw py::value_error("unknown controller '" + name + "'");
    protocol::Command c = protocol::make_command(MsgType::select_controller);
    c.controller = static_cast<std::uint8_t>(id);
    return request("select_controller", c);
  }
  py::dict select_estimator(const std::string& name) {
    estimation::EstimatorId id;
    if (!estimation::parse_estimator(name.c_str(), id)) throw py::value_error("unknown estimator '" + name + "'");
    protocol::Command c = protocol::make_command(MsgType::select_estimator);
    c.estimator = static_cast<std::uint8_t>(id);
    return request("select_estimator", c);
  }
  // Streams a trajectory given as rows (t, x, y, z, roll, pitch, yaw: s, m, rad) as
  // stewartctl stream streams a file: the same smoothing spline (trajectory.hpp) for its
  // rates and accelerations, the same feeder (stream_feeder.hpp), waiting with Python's lock
  // released until the firmware's time has passed its end. {"result": "done" | "stopped" |
  // "failed", "points", "queue_full_retries", "failure"}.
  py::dict stream(const py::array_t<double, py::array::c_style | py::array::forcecast>& rows, double smoothing) {
    if (rows.ndim() != 2 || rows.shape(1) != 7) throw py::value_error("stream wants rows of 7: t x y z roll pitch yaw");
    std::string csv = "t,x,y,z,roll,pitch,yaw\n";
    char cell[40];
    for (py::ssize_t k = 0; k < rows.shape(0); ++k) {
      for (py::ssize_t i = 0; i < 7; ++i) {
        const double v = rows.at(k, i);
        if (!std::isfinite(v))
          throw py::value_error("stream: a value that is not finite (row " + std::to_string(k) + ")");
        std::snprintf(cell, sizeof cell, "%.17g%c", v, i == 6 ? '\n' : ',');
        csv += cell;
      }
    }
    scenarios::Trajectory traj;
    scenarios::TrajectoryError err;
    if (!traj.parse(csv, smoothing, err)) {
      throw py::value_error("stream: " + (err.line > 1 ? "row " + std::to_string(err.line - 2) + ": " : "") +
                            err.message);
    }
    station::StreamFeeder feeder(traj);
    station::StreamFeeder::State state = station::StreamFeeder::State::feeding;
    {
      py::gil_scoped_release unlocked;
      // An arm just sent shows in telemetry a slow step later: RUN is waited for first.
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms_);
      while (std::chrono::steady_clock::now() < end) {
        {
          std::lock_guard<std::mutex> lock(m_);
          if (std::strcmp(station::mode_name(latest_.mode), "run") == 0) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      while (state == station::StreamFeeder::State::feeding) {
        {
          std::lock_guard<std::mutex> lock(m_);
          state = feeder.step(link_.session(), timeout_ms_);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(feeder.sent() == 0 ? 0 : 5));
      }
    }
    static const char* const kStates[] = {"feeding", "done", "stopped", "failed"};
    py::dict d;
    d["result"] = kStates[static_cast<int>(state)];
    d["points"] = feeder.sent();
    d["queue_full_retries"] = feeder.retries();
    d["failure"] = feeder.failure();
    return d;
  }

  // The platform's parameter table, read once and kept (names, ids, ranges, modes).
  py::list params() {
    load_params();
    py::list out;
    for (const station::ParamRow& r : rows_) out.append(json_to_python(station::row_json(r)));
    return out;
  }
  py::dict param_set(const std::string& name, double value) {
    const station::ParamRow& row = param_row(name);
    protocol::Command c = protocol::make_command(MsgType::param_set);
    c.param_id = row.id;
    c.param_value = value;
    return request("param_set", c);
  }
  // {"result", ..., "value"} with the value the platform holds now.
  py::dict param_get(const std::string& name) {
    const station::ParamRow& row = param_row(name);
    protocol::Command c = protocol::make_command(MsgType::param_get);
    c.param_id = row.id;
    Outcome o;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      o = link_.session().request(c, timeout_ms_);
    }
    py::dict d = outcome_dict("param_get", o);
    d["value"] = o.values.empty() ? py::none() : py::cast(o.values.front().value);
    return d;
  }

  // The latest frame as the status JSON stewartctl prints (stewartctl status --json).
  // Every reader takes the session's lock with Python's released: a command another thread
  // is waiting on holds it up to its timeout, and must not hold that thread's Python too.
  py::object status() {
    nlohmann::ordered_json j;
    bool have = false;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      have = frames_ > 0;
      if (have) j = station::telemetry_json(latest_);
    }
    if (!have) return py::none();
    return json_to_python(j);
  }
  // The last `n` frames kept (all with n = 0), oldest first, as columns; and how many frames
  // came and how many the platform's numbering says were lost on the way.
  py::dict frames(std::size_t n) {
    std::vector<protocol::Telemetry> copy;
    std::uint64_t total = 0;
    std::uint32_t lost = 0;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      const std::size_t have = count_;
      const std::size_t take = n == 0 || n > have ? have : n;
      copy.reserve(take);
      for (std::size_t k = have - take; k < have; ++k) copy.push_back(ring_[(head_ + k) % ring_.size()]);
      total = frames_;
      lost = link_.session().health().telemetry_lost;
    }
    py::dict d = columns(copy);
    d["received"] = total;
    d["lost"] = lost;
    return d;
  }
  std::uint64_t received() {
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> lock(m_);
    return frames_;
  }
  // The first frame after the one this last returned (the newest if several came), waiting
  // up to `timeout_s` with Python's lock released; None on timeout.
  py::object next_frame(double timeout_s) {
    if (!(timeout_s >= 0.0) || timeout_s > 600.0) throw py::value_error("next_frame wants 0 <= timeout_s <= 600");
    protocol::Telemetry f{};
    double host_s = 0.0;
    bool got = false;
    {
      py::gil_scoped_release unlocked;
      std::unique_lock<std::mutex> lock(m_);
      got = frame_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return frames_ > returned_; });
      if (got) {
        f = latest_;
        host_s = latest_host_s_;
        returned_ = frames_;
      }
    }
    if (!got) return py::none();
    return frame_dict(f, host_s);
  }
  // An offboard setpoint (offboard_legs or offboard_pose) for the frame `frame_ms`, sent
  // without waiting for its answer, so that a 100 Hz loop is not held by the link's round
  // trip. Answers come later: the first refusal of an earlier setpoint not yet reported is
  // returned instead (and this one is not sent), {"command", "reason", "meaning",
  // "frame_ms"}; None when this one went.
  py::object offboard(const std::string& kind, std::uint32_t frame_ms, const Doubles& a, const Doubles& b,
                      const Doubles& c) {
    protocol::Command cmd = protocol::make_command(MsgType::offboard_legs);
    if (kind == "legs") {
      six_floats(a, "legs_m", cmd.legs_m);
      six_floats(b, "leg_rate", cmd.leg_rate);
      six_floats(c, "duty_ff", cmd.duty_ff);
    } else if (kind == "pose") {
      cmd.type = MsgType::offboard_pose;
      six_floats(a, "pose", cmd.pose);
      six_floats(b, "rate", cmd.rate);
      six_floats(c, "force_n", cmd.force_n);
    } else {
      throw py::value_error("offboard: legs or pose, not '" + kind + "'");
    }
    cmd.frame_ms = frame_ms;
    protocol::Reply refused{};
    std::uint32_t refused_frame = 0;
    bool was_refused = false, sent = false;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      // The answers that came: an ack is forgotten, the first nack reported.
      for (auto it = offboard_sent_.begin(); it != offboard_sent_.end();) {
        const protocol::Reply* r = link_.session().answer(it->seq);
        if (r == nullptr) {
          ++it;
          continue;
        }
        if (r->type == MsgType::nack && !was_refused) {
          was_refused = true;
          refused = *r;
          refused_frame = it->frame_ms;
        }
        it = offboard_sent_.erase(it);
      }
      // Unanswered for longer than the session keeps commands: no longer to be had.
      while (offboard_sent_.size() > kOffboardTracked) offboard_sent_.pop_front();
      if (!was_refused) {
        std::uint16_t seq = 0;
        sent = link_.session().send(cmd, seq);
        if (sent) offboard_sent_.push_back(OffboardSent{seq, frame_ms});
      }
    }
    if (was_refused) {
      py::dict d;
      d["command"] = protocol::to_string(refused.command);
      d["reason"] = protocol::to_string(refused.reason);
      d["meaning"] = protocol::meaning(refused.reason);
      d["frame_ms"] = refused_frame;
      return std::move(d);
    }
    if (!sent)
      throw std::runtime_error("offboard: the transport refused the setpoint: " +
                               link_.session().health().transport_error);
    return py::none();
  }

  void record(const std::string& path) {
    std::lock_guard<std::mutex> lock(m_);
    if (recorder_) throw py::value_error("already recording");
    auto r = std::make_unique<record::LinkRecorder>(params::kDefault);
    if (!r->open(path, "stewart (python)")) throw py::value_error(r->error());
    recorder_ = std::move(r);
    link_.session().set_tap(recorder_.get());
  }
  std::uint64_t stop_recording() {
    std::lock_guard<std::mutex> lock(m_);
    if (!recorder_) return 0;
    link_.session().set_tap(nullptr);
    const std::uint64_t n = recorder_->messages();
    const bool ok = recorder_->close();
    const std::string error = recorder_->error();
    recorder_.reset();
    if (!ok) throw py::value_error(error);
    return n;
  }

  std::string name() const { return link_.name(); }
  const std::string& notice() const { return notice_; }

 private:
  static void on_telemetry(const protocol::Telemetry& t, void* ctx) {
    // Called from within the session's poll, so under m_.
    auto* self = static_cast<Platform*>(ctx);
    self->latest_ = t;
    self->latest_host_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    self->ring_[(self->head_ + self->count_) % self->ring_.size()] = t;
    if (self->count_ < self->ring_.size()) {
      ++self->count_;
    } else {
      self->head_ = (self->head_ + 1) % self->ring_.size();
    }
    ++self->frames_;
    self->frame_cv_.notify_all();
  }
  // Every half millisecond: a frame waits at most that long for next_frame (offboard
  // control's round trip), and a call for the lock at most one poll's read.
  void pump() {
    while (!stop_) {
      {
        std::lock_guard<std::mutex> lock(m_);
        link_.session().poll(0);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  void load_params() {
    if (!rows_.empty()) return;
    std::string error;
    bool ok = false;
    {
      py::gil_scoped_release unlocked;
      std::lock_guard<std::mutex> lock(m_);
      ok = station::read_param_table(link_.session(), timeout_ms_, rows_, error);
    }
    if (!ok) throw py::value_error("the parameter table: " + error);
  }
  const station::ParamRow& param_row(const std::string& name) {
    load_params();
    const station::ParamRow* row = station::find_row(rows_, name);
    if (row == nullptr) throw py::key_error("no parameter '" + name + "' in the platform's table");
    return *row;
  }

  int timeout_ms_;
  station::PlatformLink link_;
  std::string notice_;
  std::mutex m_;
  std::thread pump_;
  std::atomic<bool> stop_{false};
  protocol::Telemetry latest_{};
  double latest_host_s_ = 0.0;
  std::condition_variable frame_cv_;
  std::uint64_t returned_ = 0;  // frames_ when next_frame last returned one
  struct OffboardSent {
    std::uint16_t seq;
    std::uint32_t frame_ms;
  };
  static constexpr std::size_t kOffboardTracked = 32;
  std::deque<OffboardSent> offboard_sent_;
  std::vector<protocol::Telemetry> ring_;
  std::size_t head_ = 0, count_ = 0;
  std::uint64_t frames_ = 0;
  std::vector<station::ParamRow> rows_;
  std::unique_ptr<record::LinkRecorder> recorder_;
};

// The legs' lengths at `pose` on a profile's geometry (the firmware's own inverse
// kinematics), and the home pose: for a host controller in joint space.
py::array_t<double> inverse_kinematics(const std::vector<double>& pose, const std::string& profile) {
  const params::Profile* p = &profile_named(profile);
  if (pose.size() != 6) throw py::value_error("inverse_kinematics wants a pose of 6");
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) {
    q(i) = pose[static_cast<std::size_t>(i)];
    if (!std::isfinite(q(i))) throw py::value_error("inverse_kinematics: a pose that is not finite");
  }
  model::Legs legs;
  model::inverse_kinematics(model::make_geometry(p->geometry), q, legs);
  return doubles(legs.length_m.data(), 6);
}

model::Vec6 pose_of(const std::vector<double>& pose, const char* what) {
  if (pose.size() != 6) throw py::value_error(std::string(what) + " wants a pose of 6");
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = pose[static_cast<std::size_t>(i)];
  return q;  // not finite: the check itself says so
}

// The user's frames a query answers in: a frame's "user_frames" ({"work": [6], "tool": [6],
// "pivot": [3]}, as Platform.next_frame() gives them), or the frames' parameters by name
// ({"pivot_x_m": 0.1}, as stewartctl check --set takes them), each judged as the firmware
// judges it. None or empty: the base's.
model::UserFrames frames_named(const py::object& frames, const std::string& profile, const char* what) {
  if (frames.is_none()) return model::UserFrames();
  const py::dict d = frames.cast<py::dict>();
  const auto number = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::vector<std::string> sets;
  if (d.contains("work") || d.contains("tool") || d.contains("pivot")) {
    // The telemetry's form, named as the parameters are (work_x_m .. pivot_z_m).
    static const char* const kAxes[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
    for (const char* part : {"work", "tool", "pivot"}) {
      if (!d.contains(part)) continue;
      const std::vector<double> v = d[part].cast<std::vector<double>>();
      const std::size_t n = std::string(part) == "pivot" ? 3 : 6;
      if (v.size() != n) {
        throw py::value_error(std::string(what) + ": frames['" + part + "'] wants " + std::to_string(n) + " values");
      }
      for (std::size_t i = 0; i < n; ++i) sets.push_back(std::string(part) + "_" + kAxes[i] + "=" + number(v[i]));
    }
  } else {
    for (const auto& item : d) {
      sets.push_back(py::str(item.first).cast<std::string>() + "=" + number(item.second.cast<double>()));
    }
  }
  model::FrameParams f;
  std::string error;
  if (!apps::frames_from_sets(profile_named(profile), sets, f, error)) {
    throw py::value_error(std::string(what) + ": " + error);
  }
  return model::UserFrames(f);
}

// The firmware's check of a pose, or of a goto from `from` (its whole path), on a profile: the
// same finding and words as stewartctl check, and the joints' tilts.
py::object check(const std::vector<double>& pose, const std::string& profile, const std::vector<double>& from,
                 double duration_s, const py::object& frames) {
  const runtime::CommandLimits limits = runtime::make_command_limits(profile_named(profile));
  const model::UserFrames uf = frames_named(frames, profile, "check");
  const model::Vec6 start = from.empty() ? model::Vec6::Zero() : pose_of(from, "check from");
  return json_to_python(station::pose_check_json(limits, pose_of(pose, "check"), from.empty() ? nullptr : &start,
                                                 duration_s, uf.identity() ? nullptr : &uf));
}

// R = Rz(yaw) Ry(pitch) Rx(roll), the firmware's (model/rotation.hpp): a platform vector in the base.
py::array_t<double> rotation(double roll, double pitch, double yaw) {
  const model::Mat3 r = model::rotation(model::Vec3(roll, pitch, yaw));
  py::array_t<double> out({3, 3});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < 3; ++i) {
    for (py::ssize_t j = 0; j < 3; ++j) o(i, j) = r(static_cast<int>(i), static_cast<int>(j));
  }
  return out;
}

// How far from `pose` the platform reaches along an axis ("x" .. "yaw", "-" for the other way).
py::object reach(const std::vector<double>& pose, const std::string& along, const std::string& profile,
                 const py::object& frames) {
  const model::UserFrames uf = frames_named(frames, profile, "reach");
  nlohmann::ordered_json j;
  std::string error;
  if (!station::axis_reach_json(runtime::make_command_limits(profile_named(profile)), pose_of(pose, "reach"), along,
                                station::kDefaultSearch, station::kDefaultSearch, j, error,
                                uf.identity() ? nullptr : &uf)) {
    throw py::value_error("reach: " + error);
  }
  return json_to_python(j);
}

py::array_t<double> home_pose(const std::string& profile) {
  const model::Vec6 h = model::home_pose(profile_named(profile).geometry);
  return doubles(h.data(), 6);
}

py::dict read_recording(const std::string& path) {
  record::RecordedTelemetry rec;
  std::string error;
  if (!record::read_recorded_telemetry(path, rec, error)) throw py::value_error(error);
  py::dict d = columns(rec.frames);
  d["other_messages"] = rec.other_messages;
  d["crc_errors"] = rec.counters.crc_errors;
  return d;
}

}  // namespace
}  // namespace stewart::python

PYBIND11_MODULE(_stewart, m) {
  using stewart::python::Platform;
  m.doc() = "the station's link code for Python (stewart/__init__.py is the interface)";
  py::class_<Platform>(m, "Platform")
      .def(py::init<const std::string&, const std::string&, const std::string&, unsigned, bool,
                    const std::vector<std::string>&, const std::string&, const std::string&, bool, double,
                    std::size_t>(),
           py::arg("udp"), py::arg("serial"), py::arg("shared"), py::arg("baud"), py::arg("twin"), py::arg("twin_args"),
           py::arg("twin_program"), py::arg("key_file"), py::arg("insecure"), py::arg("timeout_s"), py::arg("buffer"))
      .def("close", &Platform::close)
      .def_property_readonly("closed", &Platform::closed)
      .def("simple", &Platform::simple)
      .def("goto", &Platform::go_to)
      .def("move", &Platform::move)
      .def("take_control", &Platform::take_control)
      .def("wait_arrived", &Platform::wait_arrived)
      .def("run", &Platform::run)
      .def("stream", &Platform::stream)
      .def("calibrate", &Platform::calibrate)
      .def("select_controller", &Platform::select_controller)
      .def("select_estimator", &Platform::select_estimator)
      .def("params", &Platform::params)
      .def("param_set", &Platform::param_set)
      .def("param_get", &Platform::param_get)
      .def("status", &Platform::status)
      .def("frames", &Platform::frames)
      .def_property_readonly("received", &Platform::received)
      .def("next_frame", &Platform::next_frame)
      .def("offboard", &Platform::offboard)
      .def("record", &Platform::record)
      .def("stop_recording", &Platform::stop_recording)
      .def_property_readonly("name", &Platform::name)
      .def_property_readonly("notice", &Platform::notice);
  m.def("read_recording", &stewart::python::read_recording);
  m.def("inverse_kinematics", &stewart::python::inverse_kinematics, py::arg("pose"), py::arg("profile"));
  m.def("home_pose", &stewart::python::home_pose, py::arg("profile"));
  m.def("check", &stewart::python::check, py::arg("pose"), py::arg("profile"), py::arg("from_pose"),
        py::arg("duration_s"), py::arg("frames"));
  m.def("reach", &stewart::python::reach, py::arg("pose"), py::arg("along"), py::arg("profile"), py::arg("frames"));
  m.def("rotation", &stewart::python::rotation, py::arg("roll"), py::arg("pitch"), py::arg("yaw"));
  stewart::python::add_motion(m);
  py::list controllers, estimators;
  for (const auto& c : stewart::control::kControllerTable) controllers.append(c.name);
  for (const auto& e : stewart::estimation::kEstimatorTable) estimators.append(e.name);
  m.attr("CONTROLLERS") = controllers;
  m.attr("ESTIMATORS") = estimators;
  // The link's version, for a test that speaks raw bytes.
  m.attr("LINK_VERSION") = static_cast<int>(stewart::protocol::kLinkVersion);
}
