#include "hmi/hmi_bridge.hpp"

#include <algorithm>
#include <cmath>

#include "hmi/hmi_motion.hpp"
#include "hmi/hmi_tables.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/firmware.hpp"
#include "runtime/scenario_ids.hpp"
#include "link/telemetry_view.hpp"
#include "motion/motion_report.hpp"
#include "shared/shared_link.hpp"

namespace stewart::hmi {

using json = nlohmann::ordered_json;
using protocol::MsgType;
using runtime::Mode;
using station::Outcome;

namespace {

model::Vec6 to_vec6(const float* v) {
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = static_cast<double>(v[i]);
  return q;
}

}  // namespace

HmiBridge::HmiBridge(station::LinkSession& session, HmiServer& server, const params::Profile& profile,
                     BridgeConfig config)
    : session_(session), server_(server), profile_(profile), config_(std::move(config)),
      limits_(runtime::make_command_limits(profile)), recordings_(profile, config_.recordings_dir) {
  session_.set_telemetry_sink(
      [](const protocol::Telemetry& t, void* ctx) { static_cast<HmiBridge*>(ctx)->on_telemetry(t); }, this);
}

HmiBridge::~HmiBridge() { session_.set_telemetry_sink(nullptr, nullptr); }

void HmiBridge::on_telemetry(const protocol::Telemetry& t) {
  const std::int64_t now = station::host_now_ns();
  if (config_.live != nullptr) config_.live->publish(t, now);
  if (shared_ != nullptr) shared_->on_telemetry(t);
  if (arbiter_.tabs() == 0) return;
  server_.broadcast(telemetry_message("telemetry", t, now).dump(), true);
}

std::string HmiBridge::who(std::uint64_t client) const { return arbiter_.who(client); }

void HmiBridge::set_shared(station::SharedLink* shared) {
  shared_ = shared;
  if (shared_ == nullptr) return;
  shared_->set_event_sink(
      [](const char* level, const std::string& text, void* ctx) {
        auto* self = static_cast<HmiBridge*>(ctx);
        self->event(level, text);
        self->next_status_ns_ = 0;
      },
      this);
}

void HmiBridge::event(const char* level, const std::string& text) {
  std::fprintf(stderr, "stewartctl serve: %s\n", text.c_str());
  server_.broadcast(
      json{{"type", "event"}, {"level", level}, {"host_ns", station::host_now_ns()}, {"text", text}}.dump());
}

void HmiBridge::answer(std::uint64_t client, const Request& r, bool ok, const std::string& text, json extra) {
  json j{{"type", "result"}, {"id", r.id}, {"op", to_string(r.op)}, {"ok", ok}, {"text", text}};
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  server_.send(client, j.dump());
}

bool HmiBridge::moving() const {
  const auto m = static_cast<Mode>(session_.telemetry().mode);
  return m == Mode::run || m == Mode::calibrate;
}

void HmiBridge::stop_motion(const std::string& why) {
  feeder_.reset();
  const Outcome d = session_.request(protocol::make_command(MsgType::disarm), config_.timeout_ms);
  event(d.acked() ? "warn" : "error", why + ": disarm " + station::describe(d));
}

void HmiBridge::send_hello(std::uint64_t client) {
  json hello{{"type", "hello"},
             {"you", client},
             {"server", "stewartctl serve"},
             {"link_name", config_.link_name},
             {"heartbeat_period_ms", station::LinkSession::kHeartbeatPeriodMs},
             {"controller_silence_ms", kControllerSilenceMs},
             {"profile", profile_.name},
             {"tables", protocol_tables_json()},
             {"geometry", geometry_json(profile_, limits_)},
             {"washout_parameters", motion::washout_parameters_json()}};
  server_.send(client, hello.dump());
}

void HmiBridge::send_status() {
  const HmiServerStats st = server_.stats();
  json s{{"type", "status"},
         {"host_ns", station::host_now_ns()},
         {"link_name", config_.link_name},
         {"link", station::health_json(session_)},
         {"heartbeat", session_.heartbeat()},
         {"controller", arbiter_.controller()},
         {"tabs", arbiter_.tabs()},
         {"frames_dropped_for_slow_tabs", st.dropped}};
  if (shared_ != nullptr) {
    json clients = json::array();
    for (const station::SharedClientStats& c : shared_->stats()) {
      clients.push_back({{"id", c.id},
                         {"peer", c.peer},
                         {"frames_sent", c.frames_sent},
                         {"send_failures", c.send_failures},
                         {"commands", c.commands},
                         {"refused", c.refused}});
    }
    s["shared"] = {{"address", shared_->address()}, {"clients", clients}};
  }
  if (arbiter_.controller() != 0) {
    s["controller_peer"] = arbiter_.peer(arbiter_.controller());
    s["controller_name"] = arbiter_.who(arbiter_.controller());  // "tab 2 (...)", "client 1 (...)"
  }
  s["recording"] = recordings_.status_json();
  if (feeder_) {
    s["stream"] = {{"name", stream_name_},
                   {"progress_s", feeder_->progress_s()},
                   {"length_s", feeder_->length_s()},
                   {"sent", feeder_->sent()}};
  } else {
    s["stream"] = nullptr;
  }
  s["calibration_pending"] = calibration_pending_;
  server_.broadcast(s.dump());
}

bool HmiBridge::refresh_table(std::string& error) {
  std::vector<station::ParamRow> rows;
  if (!station::read_param_table(session_, config_.timeout_ms, rows, error)) return false;
  rows_ = std::move(rows);
  // Goto and the sliders are judged with the platform's own soft-limit margin.
  if (const station::ParamRow* m = station::find_row(rows_, "soft_limit_margin_m")) {
    limits_ = runtime::make_command_limits(profile_, m->value);
  }
  return true;
}

void HmiBridge::send_params(std::uint64_t client, bool to_all) {
  json rows = json::array();
  const json meanings = protocol_tables_json()["param_meanings"];
  for (const station::ParamRow& r : rows_) {
    json row = station::row_json(r);
    row["modes_text"] = station::modes_text(r.modes);
    if (meanings.contains(r.name)) row["meaning"] = meanings[r.name];
    rows.push_back(row);
  }
  const std::string text =
      json{{"type", "params"}, {"rows", rows}, {"unsaved", session_.telemetry().params_unsaved != 0}}.dump();
  if (to_all) {
    server_.broadcast(text);
  } else {
    server_.send(client, text);
  }
}

bool HmiBridge::command(std::uint64_t client, const Request& r, protocol::Command c) {
  const Outcome o = session_.request(c, config_.timeout_ms);
  json extra = json::object();
  if (o.kind == Outcome::Kind::nack) {
    extra["reason"] = protocol::to_string(o.reason);
    extra["meaning"] = protocol::meaning(o.reason);
  }
  if (o.rtt_ms >= 0) extra["rtt_ms"] = o.rtt_ms;
  const std::string text = station::describe(o);
  answer(client, r, o.acked(), text, extra);
  event(o.acked() ? "info" : "warn", who(client) + ": " + to_string(r.op) + ": " + text);
  return o.acked();
}

void HmiBridge::on_event(const HmiEvent& e) {
  const std::int64_t now = station::host_now_ns();
  switch (e.kind) {
    case HmiEvent::Kind::opened:
      arbiter_.opened(e.client, e.text, now);
      send_hello(e.client);
      event("info", who(e.client) + " opened the page");
      next_status_ns_ = 0;
      return;
    case HmiEvent::Kind::closed: {
      const std::string name = who(e.client);
      recordings_.stop_replay(e.client);
      if (arbiter_.closed(e.client)) {
        if (moving()) {
          stop_motion(name + " was in control and closed");
        } else {
          event("info", name + " was in control and closed: no tab is in control");
        }
      }
      next_status_ns_ = 0;
      return;
    }
    case HmiEvent::Kind::text: {
      if (!arbiter_.heard(e.client, now)) return;
      Request r;
      std::string error;
      if (!parse_request(e.text, r, error)) {
        // The id, if there is one, so that the page can say which of its requests it was.
        const nlohmann::json j = nlohmann::json::parse(e.text, nullptr, false);
        r.id = j.is_object() && j.contains("id") && j["id"].is_number() ? j["id"].get<double>() : 0.0;
        server_.send(e.client,
                     json{{"type", "result"}, {"id", r.id}, {"ok", false}, {"text", "refused: " + error}}.dump());
        return;
      }
      on_request(e.client, r);
      return;
    }
  }
}

void HmiBridge::on_request(std::uint64_t client, const Request& r) {
  if (needs_control(r.op) && !arbiter_.in_control(client)) {
    answer(client, r, false,
           arbiter_.controller() == 0 ? "refused: take control first"
                                      : "refused: " + who(arbiter_.controller()) + " is in control");
    return;
  }
  switch (r.op) {
    case Op::alive: return;
    case Op::take_control: {
      std::uint64_t previous = 0;
      const station::ControlArbiter::Take took = arbiter_.take(client, r.force, previous);
      if (took == station::ControlArbiter::Take::kRefused) {
        answer(client, r, false, who(previous) + " is in control; take it over only if that operator agrees",
               {{"controller", previous}});
        return;
      }
      if (took == station::ControlArbiter::Take::kTakenOver)
        event("warn", who(client) + " took control from " + who(previous));
      else
        event("info", who(client) + " is in control");
      answer(client, r, true, "in control");
      next_status_ns_ = 0;
      return;
    }
    case Op::release_control:
      if (arbiter_.release(client)) event("info", who(client) + " released control");
      answer(client, r, true, "released");
      next_status_ns_ = 0;
      return;
    case Op::disarm:
      if (feeder_) feeder_.reset();
      command(client, r, protocol::make_command(MsgType::disarm));
      return;
    case Op::arm: command(client, r, protocol::make_command(MsgType::arm)); return;
    case Op::hold:
      feeder_.reset();
      command(client, r, protocol::make_command(MsgType::hold));
      return;
    case Op::clear: command(client, r, protocol::make_command(MsgType::clear_fault)); return;
    case Op::check_pose: {
      const model::UserFrames frames(station::frames_of(session_.telemetry()));
      answer(client, r, true, "checked", {{"check", pose_check_json(limits_, r.pose, frames)}});
      return;
    }
    case Op::workspace_slice: {
      station::SliceSpec spec;
      spec.centre = r.pose;
      spec.frames = model::UserFrames(station::frames_of(session_.telemetry()));
      spec.axis_a = r.axes[0];
      spec.axis_b = r.axes[1];
      spec.half_a = r.half[0];
      spec.half_b = r.half[1];
      spec.n = kHmiSliceCells;
      json slice = station::workspace_slice_json(limits_, spec);
      const bool ok = slice.find("error") == slice.end();
      answer(client, r, ok, ok ? "sliced" : slice["error"].get<std::string>(), {{"slice", slice}});
      return;
    }
    case Op::motion_plan: {
      json plan;
      std::string text;
      const bool ok = motion_plan_json(profile_, r, plan, text);
      answer(client, r, ok, ok ? text : "no motion: " + text, ok ? json{{"plan", plan}} : json::object());
      return;
    }
    case Op::user_pose: {
      // The pose in the user's frames, and the sliders' ends about it there: each axis'
      // reach, every pose judged where the platform would be.
      const model::UserFrames frames(station::frames_of(session_.telemetry()));
      const model::Vec6 u = frames.to_user(r.pose);
      json q = json::array();
      for (int i = 0; i < 6; ++i) q.push_back(u(i));
      answer(client, r, true, "converted",
             {{"pose", q}, {"axis_range", axis_ranges_json(limits_, u, frames.identity() ? nullptr : &frames)}});
      return;
    }
    case Op::go_to: {
      // The firmware checks again; this says why before anything is sent. The pose is in the
      // user's frames, as the firmware takes it, from where its reference is.
      const model::UserFrames frames(station::frames_of(session_.telemetry()));
      const protocol::NackReason pre = runtime::check_goto(
          limits_, frames.to_user(to_vec6(session_.telemetry().reference)), r.pose, r.duration_s, &frames);
      if (pre != protocol::NackReason::none) {
        answer(client, r, false,
               std::string("not sent: ") + protocol::to_string(pre) + " (" + protocol::meaning(pre) + ")",
               {{"reason", protocol::to_string(pre)}, {"check", pose_check_json(limits_, r.pose, frames)}});
        return;
      }
      protocol::Command g = protocol::make_command(MsgType::goto_pose);
      for (int i = 0; i < 6; ++i) g.pose[i] = static_cast<float>(r.pose(i));
      g.duration_ms = static_cast<std::uint32_t>(std::llround(r.duration_s * 1000.0));
      feeder_.reset();
      command(client, r, g);
      return;
    }
    case Op::run: {
      protocol::Command c = protocol::make_command(MsgType::run_scenario);
      c.scenario = static_cast<std::uint8_t>(runtime::scenario_id(r.scenario));
      feeder_.reset();
      command(client, r, c);
      return;
    }
    case Op::select_controller: {
      protocol::Command c = protocol::make_command(MsgType::select_controller);
      c.controller = static_cast<std::uint8_t>(r.controller);
      command(client, r, c);
      return;
    }
    case Op::select_estimator: {
      protocol::Command c = protocol::make_command(MsgType::select_estimator);
      c.estimator = static_cast<std::uint8_t>(r.estimator);
      command(client, r, c);
      return;
    }
    case Op::stream: {
      auto traj = std::make_unique<scenarios::Trajectory>();
      scenarios::TrajectoryError err;
      if (!traj->parse(r.csv, r.smoothing, err)) {
        answer(client, r, false,
               "not sent: " + r.name + (err.line > 0 ? ":" + std::to_string(err.line) : "") + ": " + err.message);
        return;
      }
      if (static_cast<Mode>(session_.telemetry().mode) != Mode::run) {
        answer(
            client, r, false,
            "not sent: arm first (the platform is " + std::string(station::mode_name(session_.telemetry().mode)) + ")");
        return;
      }
      feeder_.reset();
      trajectory_ = std::move(traj);
      feeder_ = std::make_unique<station::StreamFeeder>(*trajectory_);
      stream_name_ = r.name.empty() ? "trajectory" : r.name;
      stream_client_ = client;
      char what[160];
      std::snprintf(what, sizeof what, "streaming %s (%zu rows, %.1f s)", stream_name_.c_str(), trajectory_->rows(),
                    feeder_->length_s());
      answer(client, r, true, what, {{"rows", trajectory_->rows()}, {"length_s", feeder_->length_s()}});
      event("info", who(client) + ": " + what);
      return;
    }
    case Op::stop_stream:
      if (feeder_) {
        feeder_.reset();
        command(client, r, protocol::make_command(MsgType::hold));
      } else {
        answer(client, r, true, "no stream is running");
      }
      return;
    case Op::calibrate:
    case Op::calibrate_save:
    case Op::calibrate_discard: do_calibration(client, r); return;
    case Op::param_list:
    case Op::param_set:
    case Op::param_save:
    case Op::param_reset:
    case Op::param_backup:
    case Op::param_restore: do_params(client, r); return;
    case Op::record_start:
    case Op::record_stop:
    case Op::recordings:
    case Op::replay:
    case Op::replay_stop: do_recording(client, r); return;
  }
}

void HmiBridge::do_calibration(std::uint64_t client, const Request& r) {
  std::string error;
  if (r.op == Op::calibrate) {
    // What the calibration replaces, so that "discard" can put it back.
    if (!refresh_table(error)) {
      answer(client, r, false, "not started: the parameter table: " + error);
      return;
    }
    before_calibration_ = rows_;
    protocol::Command c = protocol::make_command(MsgType::calibrate);
    c.calibrate_flags = 0;  // applied, not saved, until the operator says
    calibration_pending_ = command(client, r, c);
    return;
  }
  if (!calibration_pending_) {
    answer(client, r, false, "no calibration is waiting to be saved or discarded");
    return;
  }
  if (r.op == Op::calibrate_save) {
    const Outcome o = session_.request(protocol::make_command(MsgType::param_save), config_.timeout_ms * 3);
    if (o.acked()) calibration_pending_ = false;
    answer(client, r, o.acked(), "save: " + station::describe(o));
    event(o.acked() ? "info" : "warn", who(client) + ": calibration saved: " + station::describe(o));
  } else {
    if (!refresh_table(error)) {
      answer(client, r, false, "the parameter table: " + error);
      return;
    }
    // What changed since the calibration began, put back as a restore puts a backup back.
    std::vector<station::RestoreStep> steps;
    for (const station::ParamRow& before : before_calibration_) {
      const station::ParamRow* now = station::find_row(rows_, before.name);
      if (now == nullptr || now->modes == 0 || now->value == before.value) continue;
      steps.push_back({now, before.value});
    }
    int restored = 0, failed = 0;
    for (const station::RestoreResult& sent : station::send_restore(session_, steps, config_.timeout_ms)) {
      (sent.outcome.acked() ? restored : failed) += 1;
    }
    calibration_pending_ = failed != 0;
    const std::string text = "discarded: " + std::to_string(restored) + " parameters put back" +
                             (failed != 0 ? ", " + std::to_string(failed) + " refused" : "");
    answer(client, r, failed == 0, text);
    event(failed == 0 ? "info" : "warn", who(client) + ": calibration " + text);
  }
  if (refresh_table(error)) send_params(client, true);
}

void HmiBridge::do_params(std::uint64_t client, const Request& r) {
  std::string error;
  if (rows_.empty() || r.op == Op::param_list || r.op == Op::param_backup) {
    if (!refresh_table(error)) {
      answer(client, r, false, "the parameter table: " + error);
      return;
    }
  }
  switch (r.op) {
    case Op::param_list:
      send_params(client, false);
      answer(client, r, true, std::to_string(rows_.size()) + " parameters");
      return;
    case Op::param_backup:
      answer(client, r, true, std::to_string(rows_.size()) + " parameters", {{"backup", station::backup_json(rows_)}});
      return;
    case Op::param_set: {
      const station::ParamRow* row = station::find_row(rows_, r.name);
      if (row == nullptr) {
        answer(client, r, false, "the platform has no parameter '" + r.name + "'");
        return;
      }
      protocol::Command s = protocol::make_command(MsgType::param_set);
      s.param_id = row->id;
      s.param_value = r.value;
      const Outcome o = session_.request(s, config_.timeout_ms);
      std::string text = row->name + " = " + json(r.value).dump() + " " + row->unit + ": " + station::describe(o);
      if (o.kind == Outcome::Kind::nack && o.reason == protocol::NackReason::out_of_range) {
        text += " (takes " + json(row->min).dump() + " .. " + json(row->max).dump() + ")";
      }
      answer(client, r, o.acked(), text);
      event(o.acked() ? "info" : "warn", who(client) + ": param set " + text);
      break;
    }
    case Op::param_save: command(client, r, protocol::make_command(MsgType::param_save)); break;
    case Op::param_reset: {
      protocol::Command s = protocol::make_command(MsgType::param_reset);
      if (r.all) {
        s.param_id = 0xFFFF;
      } else {
        const station::ParamRow* row = station::find_row(rows_, r.name);
        if (row == nullptr) {
          answer(client, r, false, "the platform has no parameter '" + r.name + "'");
          return;
        }
        s.param_id = row->id;
      }
      command(client, r, s);
      break;
    }
    case Op::param_restore: {
      if (!refresh_table(error)) {
        answer(client, r, false, "the parameter table: " + error);
        return;
      }
      std::vector<station::RestoreStep> steps;
      std::vector<std::string> problems;
      if (!station::plan_restore(r.backup, rows_, steps, problems)) {
        answer(client, r, false, "nothing was sent: " + std::to_string(problems.size()) + " problems in the backup",
               {{"problems", problems}});
        return;
      }
      int failed = 0;
      std::vector<std::string> refused;
      for (const station::RestoreResult& sent : station::send_restore(session_, steps, config_.timeout_ms)) {
        if (!sent.outcome.acked()) {
          ++failed;
          refused.push_back(sent.row->name + ": " + station::describe(sent.outcome));
        }
      }
      std::string text = std::to_string(steps.size() - static_cast<std::size_t>(failed)) + " changed, " +
                         std::to_string(failed) + " refused";
      if (failed == 0 && r.save && !steps.empty()) {
        const Outcome o = session_.request(protocol::make_command(MsgType::param_save), config_.timeout_ms * 3);
        text += ", save: " + station::describe(o);
        if (!o.acked()) failed = 1;
      }
      answer(client, r, failed == 0, text, {{"problems", refused}});
      event(failed == 0 ? "info" : "warn", who(client) + ": param restore: " + text);
      break;
    }
    default: return;
  }
  if (refresh_table(error)) send_params(client, true);
}

void HmiBridge::do_recording(std::uint64_t client, const Request& r) {
  switch (r.op) {
    case Op::record_start: {
      const Recordings::Result res = recordings_.start(session_, "stewartctl serve");
      answer(client, r, res.ok, res.text, res.extra);
      if (!res.ok) return;
      event("info", who(client) + ": " + res.text);
      next_status_ns_ = 0;
      return;
    }
    case Op::record_stop: {
      const bool was_recording = recordings_.recording();
      const Recordings::Result res = recordings_.stop(session_);
      answer(client, r, res.ok, res.text, res.extra);
      if (!was_recording) return;
      event(res.ok ? "info" : "error", who(client) + ": recording stopped: " + res.text);
      next_status_ns_ = 0;
      return;
    }
    case Op::recordings: {
      const Recordings::Result res = recordings_.list();
      answer(client, r, res.ok, res.text, res.extra);
      return;
    }
    case Op::replay: {
      const Recordings::Result res = recordings_.replay(client, r.file, r.speed);
      answer(client, r, res.ok, res.text, res.extra);
      return;
    }
    case Op::replay_stop:
      recordings_.stop_replay(client);
      answer(client, r, true, "replay stopped");
      server_.send(client, json{{"type", "replay_end"}, {"why", "stopped"}}.dump());
      return;
    default: return;
  }
}

void HmiBridge::watch_controller() {
  // A still platform waits for its operator: a tab in the background or busy keeps control
  // (a tab that has gone closes its WebSocket, or the WebSocket's keep-alive ends it).
  if (!moving()) return;
  std::uint64_t dropped = 0;
  std::int64_t silent_ms = 0;
  if (!arbiter_.drop_silent(station::host_now_ns(), kControllerSilenceMs, dropped, silent_ms)) return;
  next_status_ns_ = 0;
  stop_motion(who(dropped) + " was in control and has been silent for " + std::to_string(silent_ms) + " ms");
}

void HmiBridge::feed_stream() {
  if (!feeder_) return;
  // Control passed to another party (a program on the shared session took it over).
  if (!arbiter_.in_control(stream_client_)) {
    event("warn", "stream " + stream_name_ + ": stopped, " + who(stream_client_) + " is no longer in control");
    feeder_.reset();
    next_status_ns_ = 0;
    return;
  }
  const station::StreamFeeder::State s = feeder_->step(session_, config_.timeout_ms);
  if (s == station::StreamFeeder::State::feeding) return;
  const std::string text = s == station::StreamFeeder::State::done
                               ? "done, " + std::to_string(feeder_->sent()) + " points"
                           : s == station::StreamFeeder::State::stopped ? "stopped: the platform left RUN"
                                                                        : feeder_->failure();
  event(s == station::StreamFeeder::State::done ? "info" : "warn", "stream " + stream_name_ + ": " + text);
  feeder_.reset();
  next_status_ns_ = 0;
}

void HmiBridge::step(int poll_ms) {
  HmiEvent e;
  for (int k = 0; k < kEventsPerStep && server_.pop(e); ++k) on_event(e);
  watch_controller();
  feed_stream();
  recordings_.pump(server_);
  if (shared_ != nullptr) shared_->step();
  const std::int64_t now = station::host_now_ns();
  if (now >= next_status_ns_) {
    next_status_ns_ = now + static_cast<std::int64_t>(kStatusPeriodMs) * 1000000;
    send_status();
  }
  // A program on the shared session waits no longer than a millisecond for its answers.
  const bool busy = feeder_ || recordings_.replaying();
  const bool clients = shared_ != nullptr && shared_->clients() > 0;
  session_.poll(clients ? std::min(poll_ms, 1) : busy ? std::min(poll_ms, 2) : poll_ms);
}

void HmiBridge::finish(const char* why) {
  if (moving()) stop_motion(std::string("stewartctl serve is stopping (") + why + ")");
  const std::string closed = recordings_.close(session_);
  if (!closed.empty()) event("info", "recording " + closed + " closed");
  server_.broadcast(json{{"type", "bye"}, {"why", why}}.dump());
}

}  // namespace stewart::hmi
