#include "link/telemetry_view.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "model/types.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "runtime/param_store.hpp"
#include "runtime/scenario_ids.hpp"
#include "runtime/timing_histogram.hpp"

namespace stewart::station {

namespace {

// A frame older than this is stale: ten telemetry periods.
constexpr double kStaleMs = 100.0;

template <std::size_t N, class T>
nlohmann::ordered_json array_of(const T (&v)[N]) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < N; ++i) a.push_back(v[i]);
  return a;
}

nlohmann::ordered_json floats(const float* v, int n) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i)
    a.push_back(std::isfinite(v[i]) ? nlohmann::ordered_json(static_cast<double>(v[i])) : nlohmann::ordered_json());
  return a;
}

void appendf(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  out += buf;
}

const runtime::FaultInfo* fault_info(std::uint32_t bit) {
  for (const runtime::FaultInfo& f : runtime::kFaultTable) {
    if (bit >= f.first_bit && bit < f.first_bit + f.bits) return &f;
  }
  return nullptr;
}

}  // namespace

const char* mode_name(std::uint8_t mode) {
  return mode <= static_cast<std::uint8_t>(runtime::Mode::calibrate)
             ? runtime::to_string(static_cast<runtime::Mode>(mode))
             : "unknown";
}

const char* scenario_name(std::uint8_t scenario) {
  if (scenario == static_cast<std::uint8_t>(protocol::ScenarioId::offboard)) return "offboard";
  control::Scenario s;
  return runtime::scenario_from_id(scenario, s) ? control::to_string(s) : "unknown";
}

nlohmann::ordered_json fault_names(std::uint32_t bits) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (std::uint32_t bit = 0; bit < 32; ++bit) {
    if ((bits & (1U << bit)) == 0U) continue;
    char name[32];
    a.push_back(runtime::fault_name(bit, name, sizeof name) ? std::string(name) : "bit_" + std::to_string(bit));
  }
  return a;
}

nlohmann::ordered_json telemetry_json(const protocol::Telemetry& t) {
  nlohmann::ordered_json j;
  j["seq"] = t.seq;
  j["time_ms"] = t.time_ms;
  j["mode"] = mode_name(t.mode);
  j["controller"] = controller_name(t.controller);
  j["estimator"] = estimator_name(t.estimator);
  j["scenario"] = scenario_name(t.scenario);
  j["faults"] = fault_names(t.faults);
  j["pose"] = floats(t.estimate, 6);           // x y z m, roll pitch yaw rad
  j["pose_rate"] = floats(t.estimate + 6, 6);  // m/s, Euler rates rad/s
  j["reference"] = floats(t.reference, 6);
  j["reference_rate"] = floats(t.reference + 6, 6);
  j["legs_m"] = floats(t.legs_m, 6);
  j["duty_q15"] = array_of(t.duty_q15);
  j["force_n"] = floats(t.force_n, 6);
  nlohmann::ordered_json counters;
  for (const runtime::CounterInfo& c : runtime::kCounterTable) counters[c.name] = t.counters[c.id];
  j["counters"] = counters;
  j["fast_ns"] = {{"last", t.fast_last_ns}, {"max", t.fast_max_ns}};
  j["slow_ns"] = {{"last", t.slow_last_ns}, {"max", t.slow_max_ns}};
  j["link"] = {{"key", (t.link_flags & protocol::kLinkFlagKey) != 0},
               {"insecure", (t.link_flags & protocol::kLinkFlagInsecure) != 0},
               {"stopping", (t.link_flags & protocol::kLinkFlagStopping) != 0},
               {"session", t.session},
               {"session_stored", (t.link_flags & protocol::kLinkFlagSessionStored) != 0},
               {"link_loss_ms", t.link_loss_ms},
               {"heartbeat_age_ms", t.heartbeat_age_ms == 0xFFFFFFFFU ? nlohmann::ordered_json()
                                                                      : nlohmann::ordered_json(t.heartbeat_age_ms)}};
  j["params"] = {{"load", runtime::to_string(static_cast<runtime::ImageLoad>(t.param_load))},
                 {"unsaved", t.params_unsaved != 0},
                 {"seq", t.param_seq}};
  nlohmann::ordered_json legs = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < 6; ++i)
    legs.push_back(runtime::to_string(static_cast<runtime::CalLegResult>(t.cal_result[i])));
  j["calibration"] = {{"phase", runtime::to_string(static_cast<runtime::CalPhase>(t.cal_phase))},
                      {"reason", runtime::to_string(static_cast<runtime::CalReason>(t.cal_reason))},
                      {"stopped", t.cal_stopped},
                      {"result", legs},
                      {"retracted", array_of(t.cal_retracted)},
                      {"extended", array_of(t.cal_extended)}};
  j["offboard"] = {
      {"frame_ms", t.offboard_frame_ms}, {"arrival_ms", t.offboard_arrival_ms}, {"latency_ms", t.offboard_latency_ms}};
  const model::Vec6 user = pose_user(t);
  j["pose_user"] = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) j["pose_user"].push_back(user(i));
  j["frames"] = {{"work", floats(t.frames, 6)},
                 {"tool", floats(t.frames + 6, 6)},
                 {"pivot", floats(t.frames + 12, 3)},
                 {"default", model::UserFrames(frames_of(t)).identity()}};
  return j;
}

model::Vec6 pose_user(const protocol::Telemetry& t) {
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = t.estimate[i];
  return model::UserFrames(frames_of(t)).to_user(q);
}

model::FrameParams frames_of(const protocol::Telemetry& t) { return model::frame_params(t.frames); }

nlohmann::ordered_json command_json(const protocol::Command& c) {
  using protocol::MsgType;
  nlohmann::ordered_json j{{"type", protocol::to_string(c.type)}, {"seq", c.seq}};
  switch (c.type) {
    case MsgType::goto_pose:
      j["pose"] = floats(c.pose, 6);
      j["duration_ms"] = c.duration_ms;
      break;
    case MsgType::stream_point:
      j["t_ms"] = c.t_ms;
      j["pose"] = floats(c.pose, 6);
      j["rate"] = floats(c.rate, 6);
      j["accel"] = floats(c.accel, 6);
      break;
    case MsgType::offboard_legs:
      j["frame_ms"] = c.frame_ms;
      j["legs_m"] = floats(c.legs_m, 6);
      j["leg_rate"] = floats(c.leg_rate, 6);
      j["duty_ff"] = floats(c.duty_ff, 6);
      break;
    case MsgType::offboard_pose:
      j["frame_ms"] = c.frame_ms;
      j["pose"] = floats(c.pose, 6);
      j["rate"] = floats(c.rate, 6);
      j["force_n"] = floats(c.force_n, 6);
      break;
    case MsgType::run_scenario: j["scenario"] = scenario_name(c.scenario); break;
    case MsgType::select_controller: j["controller"] = controller_name(c.controller); break;
    case MsgType::select_estimator: j["estimator"] = estimator_name(c.estimator); break;
    case MsgType::param_list:
      j["first"] = c.param_first;
      j["count"] = c.param_count;
      break;
    case MsgType::param_get:
    case MsgType::param_reset: j["id"] = c.param_id; break;
    case MsgType::param_set:
      j["id"] = c.param_id;
      j["value"] = std::isfinite(c.param_value) ? nlohmann::ordered_json(c.param_value) : nlohmann::ordered_json();
      break;
    case MsgType::calibrate: j["save"] = (c.calibrate_flags & protocol::kCalibrateSave) != 0; break;
    case MsgType::provision_key: j["key_id"] = c.key_id; break;  // never the key itself
    case MsgType::take_control: j["take_over"] = c.take_over != 0; break;
    default: break;
  }
  return j;
}

nlohmann::ordered_json reply_json(const protocol::Reply& r) {
  nlohmann::ordered_json j{{"type", protocol::to_string(r.type)},
                           {"seq", r.seq},
                           {"command", protocol::to_string(r.command)},
                           {"command_seq", r.command_seq}};
  if (r.type == protocol::MsgType::nack) {
    j["reason"] = protocol::to_string(r.reason);
    j["meaning"] = meaning(r.reason);
  }
  return j;
}

namespace {

runtime::TimingSnapshot snapshot_of(const protocol::TimingField& f) {
  runtime::TimingSnapshot s;
  s.count = f.count;
  s.max_ns = f.max_ns;
  for (int k = 0; k < runtime::kTimingBuckets; ++k) s.bucket[k] = f.bucket[k];
  return s;
}

nlohmann::ordered_json bound_json(std::uint32_t us) {
  return us == 0xFFFFFFFFU ? nlohmann::ordered_json() : nlohmann::ordered_json(us);
}

nlohmann::ordered_json histogram_json(const protocol::TimingField& f) {
  const runtime::TimingSnapshot s = snapshot_of(f);
  nlohmann::ordered_json j;
  j["count"] = f.count;
  j["p50_le_us"] = bound_json(runtime::timing_quantile_bound_us(s, 0.50));
  j["p99_le_us"] = bound_json(runtime::timing_quantile_bound_us(s, 0.99));
  j["max_us"] = f.max_ns * 1e-3;
  nlohmann::ordered_json buckets = nlohmann::ordered_json::array();
  for (int k = 0; k < runtime::kTimingBuckets; ++k) {
    buckets.push_back({{"below_us", k < runtime::kTimingBuckets - 1 ? nlohmann::ordered_json(runtime::kTimingBoundUs[k])
                                                                    : nlohmann::ordered_json()},
                       {"count", f.bucket[k]}});
  }
  j["buckets"] = buckets;
  return j;
}

void summary_line(std::string& o, const char* what, const char* unit, const protocol::TimingField& f) {
  const runtime::TimingSnapshot s = snapshot_of(f);
  const auto bound = [](std::uint32_t us) {
    char b[24];
    if (us == 0xFFFFFFFFU) {
      std::snprintf(b, sizeof b, "> %u us", runtime::kTimingBoundUs[runtime::kTimingBuckets - 2]);
    } else {
      std::snprintf(b, sizeof b, "<= %u us", us);
    }
    return std::string(b);
  };
  appendf(o, "%-10s p50 %s  p99 %s  max %.1f us  (%u %s)\n", what,
          bound(runtime::timing_quantile_bound_us(s, 0.5)).c_str(),
          bound(runtime::timing_quantile_bound_us(s, 0.99)).c_str(), f.max_ns * 1e-3, f.count, unit);
}

}  // namespace

nlohmann::ordered_json timing_json(const protocol::Timing& t) {
  nlohmann::ordered_json j;
  j["time_ms"] = t.time_ms;
  j["tick_late"] = t.tick_measured != 0 ? histogram_json(t.tick_late) : nlohmann::ordered_json();
  j["slow_run"] = histogram_json(t.slow_run);
  return j;
}

std::string timing_summary(const protocol::Timing& t) {
  std::string o;
  if (t.tick_measured != 0) {
    summary_line(o, "tick late", "ticks", t.tick_late);
  } else {
    o += "tick late  not measured by this board\n";
  }
  summary_line(o, "slow step", "steps", t.slow_run);
  return o;
}

std::string timing_table(const protocol::Timing& t) {
  std::string o = timing_summary(t);
  appendf(o, "%-14s %12s %12s\n", "bucket", "tick late", "slow step");
  for (int k = 0; k < runtime::kTimingBuckets; ++k) {
    char name[24];
    if (k < runtime::kTimingBuckets - 1) {
      std::snprintf(name, sizeof name, "< %u us", runtime::kTimingBoundUs[k]);
    } else {
      std::snprintf(name, sizeof name, ">= %u us", runtime::kTimingBoundUs[k - 1]);
    }
    if (t.tick_measured != 0) {
      appendf(o, "%-14s %12u %12u\n", name, t.tick_late.bucket[k], t.slow_run.bucket[k]);
    } else {
      appendf(o, "%-14s %12s %12u\n", name, "-", t.slow_run.bucket[k]);
    }
  }
  return o;
}

nlohmann::ordered_json health_json(const LinkSession& s) {
  const LinkHealth& h = s.health();
  nlohmann::ordered_json j;
  j["telemetry"] = h.telemetry;
  j["telemetry_age_ms"] = s.have_telemetry() ? nlohmann::ordered_json(s.telemetry_age_ms()) : nlohmann::ordered_json();
  j["telemetry_lost"] = h.telemetry_lost;
  j["frames"] = h.frames.frames;
  j["crc_errors"] = h.frames.crc_errors;
  j["malformed"] = h.frames.malformed + h.frames.oversized;
  j["heartbeats_sent"] = h.heartbeats_sent;
  j["heartbeat_acks"] = h.heartbeat_acks;
  if (h.heartbeat_nack != protocol::NackReason::none) j["heartbeat_nack"] = protocol::to_string(h.heartbeat_nack);
  j["rtt_ms"] = {{"last", h.rtt_last_ms >= 0 ? nlohmann::ordered_json(h.rtt_last_ms) : nlohmann::ordered_json()},
                 {"median", h.rtt_median_ms >= 0 ? nlohmann::ordered_json(h.rtt_median_ms) : nlohmann::ordered_json()}};
  if (!h.transport_error.empty()) j["transport_error"] = h.transport_error;
  return j;
}

std::string status_text(const LinkSession& s, const StatusView& v) {
  const char* bold = v.color ? "\033[1m" : "";
  const char* red = v.color ? "\033[31m" : "";
  const char* green = v.color ? "\033[32m" : "";
  const char* yellow = v.color ? "\033[33m" : "";
  const char* off = v.color ? "\033[0m" : "";
  const LinkHealth& h = s.health();
  std::string o;
  const double age = s.telemetry_age_ms();
  const bool stale = !s.have_telemetry() || age > kStaleMs;
  appendf(o, "%slink%s      %s  ", bold, off, v.link_name.c_str());
  if (!s.have_telemetry()) {
    appendf(o, "%sno telemetry%s", red, off);
  } else {
    appendf(o, "%slast frame %.0f ms ago%s", stale ? red : green, age, off);
  }
  appendf(o, "  heartbeat %s\n", v.heartbeat ? "on (every 100 ms)" : "off");
  appendf(o, "          crc errors %u  malformed %u  telemetry lost %u of %u", h.frames.crc_errors,
          h.frames.malformed + h.frames.oversized, h.telemetry_lost, h.telemetry + h.telemetry_lost);
  if (h.rtt_median_ms >= 0) appendf(o, "  round trip %.1f ms (median %.1f)", h.rtt_last_ms, h.rtt_median_ms);
  o += '\n';
  if (h.heartbeat_nack != protocol::NackReason::none) {
    appendf(o, "          %sheartbeat refused: %s (%s)%s\n", red, protocol::to_string(h.heartbeat_nack),
            meaning(h.heartbeat_nack), off);
  }
  if (!h.transport_error.empty()) appendf(o, "          %s%s%s\n", red, h.transport_error.c_str(), off);
  if (!s.have_telemetry()) return o;
  if (stale) appendf(o, "%s          STALE: what follows is %.1f s old%s\n", red, age * 1e-3, off);

  const protocol::Telemetry& t = s.telemetry();
  const bool faulted = t.mode == static_cast<std::uint8_t>(runtime::Mode::fault);
  appendf(o, "%smode%s      %s%s%s  controller %s  estimator %s  scenario %s  time %.3f s  key %s%s\n", bold, off,
          faulted ? red : green, mode_name(t.mode), off, controller_name(t.controller), estimator_name(t.estimator),
          scenario_name(t.scenario), t.time_ms * 1e-3, (t.link_flags & protocol::kLinkFlagKey) != 0 ? "yes" : "NONE",
          (t.link_flags & protocol::kLinkFlagInsecure) != 0 ? "  INSECURE" : "");
  if ((t.link_flags & protocol::kLinkFlagStopping) != 0) {
    appendf(o, "          %slink-loss stop under way%s\n", yellow, off);
  }
  if (t.faults == 0U) {
    appendf(o, "%sfaults%s    none\n", bold, off);
  } else {
    appendf(o, "%sfaults%s\n", bold, off);
    for (std::uint32_t bit = 0; bit < 32; ++bit) {
      if ((t.faults & (1U << bit)) == 0U) continue;
      char name[32];
      const runtime::FaultInfo* f = fault_info(bit);
      if (!runtime::fault_name(bit, name, sizeof name) || f == nullptr) continue;
      appendf(o, "          %s%-16s%s %s; clear: %s\n", red, name, off, f->meaning, f->clear);
    }
  }
  appendf(o, "%spose%s         x mm    y mm    z mm  roll deg pitch deg  yaw deg\n", bold, off);
  using model::kRadToDeg;
  appendf(o, "  estimate %7.2f %7.2f %7.2f %9.3f %9.3f %8.3f\n", t.estimate[0] * 1e3, t.estimate[1] * 1e3,
          t.estimate[2] * 1e3, t.estimate[3] * kRadToDeg, t.estimate[4] * kRadToDeg, t.estimate[5] * kRadToDeg);
  appendf(o, "  reference%7.2f %7.2f %7.2f %9.3f %9.3f %8.3f\n", t.reference[0] * 1e3, t.reference[1] * 1e3,
          t.reference[2] * 1e3, t.reference[3] * kRadToDeg, t.reference[4] * kRadToDeg, t.reference[5] * kRadToDeg);
  if (!model::UserFrames(frames_of(t)).identity()) {
    const model::Vec6 u = pose_user(t);
    appendf(o, "  user     %7.2f %7.2f %7.2f %9.3f %9.3f %8.3f  (in the work frame, of the tool, about the pivot)\n",
            u(0) * 1e3, u(1) * 1e3, u(2) * 1e3, u(3) * kRadToDeg, u(4) * kRadToDeg, u(5) * kRadToDeg);
    appendf(o,
            "  frames   work %.1f %.1f %.1f mm %.2f %.2f %.2f deg; tool %.1f %.1f %.1f mm %.2f %.2f %.2f deg; "
            "pivot %.1f %.1f %.1f mm\n",
            t.frames[0] * 1e3, t.frames[1] * 1e3, t.frames[2] * 1e3, t.frames[3] * kRadToDeg, t.frames[4] * kRadToDeg,
            t.frames[5] * kRadToDeg, t.frames[6] * 1e3, t.frames[7] * 1e3, t.frames[8] * 1e3, t.frames[9] * kRadToDeg,
            t.frames[10] * kRadToDeg, t.frames[11] * kRadToDeg, t.frames[12] * 1e3, t.frames[13] * 1e3,
            t.frames[14] * 1e3);
  }
  appendf(o, "%slegs%s           1       2       3       4       5       6\n", bold, off);
  appendf(o, "  length mm");
  for (float l : t.legs_m) appendf(o, " %7.2f", l * 1e3);
  appendf(o, "\n  duty %%   ");
  for (std::int16_t d : t.duty_q15) appendf(o, " %7.1f", d * 100.0 / 32768.0);
  appendf(o, "\n  force N  ");
  for (float f : t.force_n) appendf(o, " %7.2f", f);
  o += '\n';
  appendf(o, "%sloops%s     fast %.1f us (max %.1f)  slow %.2f ms (max %.2f)\n", bold, off, t.fast_last_ns * 1e-3,
          t.fast_max_ns * 1e-3, t.slow_last_ns * 1e-6, t.slow_max_ns * 1e-6);
  if (s.have_timing()) {
    const std::string lines = timing_summary(s.timing());
    std::size_t start = 0;
    for (std::size_t end; (end = lines.find('\n', start)) != std::string::npos; start = end + 1) {
      appendf(o, "%s%-10s%s%s\n", bold, start == 0 ? "timing" : "", off, lines.substr(start, end - start).c_str());
    }
  }
  appendf(o, "%sparams%s    loaded %s, seq %u%s\n", bold, off,
          runtime::to_string(static_cast<runtime::ImageLoad>(t.param_load)), t.param_seq,
          t.params_unsaved != 0 ? ", UNSAVED changes" : "");
  if (t.cal_phase != static_cast<std::uint8_t>(runtime::CalPhase::none)) {
    appendf(o, "%scalibration%s %s", bold, off, runtime::to_string(static_cast<runtime::CalPhase>(t.cal_phase)));
    if (t.cal_reason != 0) appendf(o, " (%s)", runtime::to_string(static_cast<runtime::CalReason>(t.cal_reason)));
    o += '\n';
  }
  return o;
}

}  // namespace stewart::station
