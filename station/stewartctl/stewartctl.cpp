// stewartctl: the operator's command line for the platform, over its link.
//
//   stewartctl [--udp HOST:PORT | --serial DEVICE [--baud N] | --twin [--twin-args "..."]]
//              [--key FILE] [--key-id N] [--sender N] [--unsigned] [--profile NAME]
//              [--json] [--yes] [--timeout S] [--plotjuggler HOST:PORT] VERB ...
//
// Every verb waits for the platform's answer and says it in words. Exit status: 0 when the
// platform acked (or the verb ran to its end), 1 on a nack, a timeout or a lost link, 2 on
// a usage error. --json prints one JSON object per result (watch and replay: one per
// screen refresh), and nothing else on stdout; messages for people go to stderr.
//
// Safety: the heartbeat runs while stewartctl runs (the platform's link-loss failsafe stops
// it within its timeout once stewartctl has gone). A verb that moves the platform asks first
// unless --yes, arms it from IDLE, and disarms it when the motion is over (--stay keeps it
// holding until Ctrl-C). Ctrl-C during a motion sends disarm.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_conventions.hpp"

#include "control/reference.hpp"
#include "hmi/hmi_bridge.hpp"
#include "hmi/hmi_server.hpp"
#include "key_file.hpp"
#include "random_salt.hpp"
#include "model/geometry.hpp"
#include "params/profile.hpp"
#include "record/link_recorder.hpp"
#include "record/replay_transport.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/firmware.hpp"
#include "runtime/scenario_ids.hpp"
#include "trajectory/trajectory.hpp"
#include "link/key_store.hpp"
#include "link/link_session.hpp"
#include "link/link_transport.hpp"
#include "link/param_client.hpp"
#include "link/stream_feeder.hpp"
#include "live/live_outputs.hpp"
#include "link/telemetry_view.hpp"
#include "link/twin_process.hpp"

namespace {

using namespace stewart;
using json = nlohmann::ordered_json;
using protocol::MsgType;
using station::Outcome;

constexpr int kExitOk = 0, kExitFailed = 1, kExitUsage = apps::kExitUsage;
// What a missing key file's message names as its mend: a verb that needs no link.
constexpr const char* kMakeAKey = " (stewartctl key generate makes one)";
// Arrival of a goto: standing still within these of the target. Still is every leg held
// (zero duty: the self-locking screws hold it), or the estimated pose staying for
// kStillFor_ms within what the campaign's hold limits let it move in that time (its mean
// rate, not the estimated rates, which carry the gyro's noise). Waited for up to the goto's
// time plus kSettle_s: on the twin a 50 mm goto in 4 s overshoots ~7 mm and is back and
// still ~5 s after its end (docs/campaigns.md, issue 30), so 10 s.
constexpr double kArrivedM = 0.002, kArrivedRad = 0.0035;
constexpr double kStillM_s = 0.001, kStillRad_s = 0.005;
constexpr std::uint32_t kStillFor_ms = 500;
constexpr double kSettle_s = 10.0;
constexpr int kWatchRefreshMs = 100;
// The estimator's initialisation after boot or a calibration, with room to spare.
constexpr int kInitWait_ms = 20000;

volatile sig_atomic_t g_interrupted = 0;

struct Options {
  std::string udp, serial, twin_args, key_file, profile = "default", plotjuggler, foxglove, record;
  unsigned baud = station::kZynqLinkBaud;
  bool twin = false, unsigned_commands = false, json = false, yes = false, stay = false;
  int key_id = 1, sender = 1;
  double timeout_s = 2.0;
};

// A usage error found after parsing (exit 2).
struct UsageError {
  std::string message;
};

void print_json(const json& j) { std::printf("%s\n", j.dump().c_str()); }

// --plotjuggler and --foxglove, fed from `s`. False (said on stderr) when one cannot open.
bool open_live_outputs(const Options& o, station::LiveOutputs& live, station::LinkSession& s) {
  std::string error;
  if (!o.plotjuggler.empty() && !live.open_plotjuggler(o.plotjuggler, error)) throw UsageError{error};
  if (!o.foxglove.empty()) {
    if (!live.open_foxglove(o.foxglove, error)) {
      std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
      return false;
    }
    std::fprintf(stderr, "stewartctl: Foxglove WebSocket on ws://%s:%u (%s)\n",
                 o.foxglove.find(':') == std::string::npos ? "127.0.0.1" : o.foxglove.substr(0, o.foxglove.rfind(':')).c_str(),
                 static_cast<unsigned>(live.foxglove()->port()), station::kFoxgloveSubprotocol);
  }
  if (live.active()) live.attach(s);
  return true;
}

// The link, the signer and whatever started the twin, for the length of one verb.
class Connection {
 public:
  explicit Connection(const Options& o) : o_(o), profile_(params::find_profile(o.profile.c_str())) {}

  // Opens the transport (and the twin), reads the key. Returns an exit status, or -1 on
  // success.
  int open(bool need_key = true) {
    if (profile_ == nullptr) throw UsageError{"unknown profile '" + o_.profile + "' (paper or default)"};
    const int sources = (o_.udp.empty() ? 0 : 1) + (o_.serial.empty() ? 0 : 1) + (o_.twin ? 1 : 0);
    if (sources != 1) throw UsageError{"name the platform's link: one of --udp HOST:PORT, --serial DEVICE, --twin"};
    std::string key_path = o_.key_file.empty() ? station::default_key_path() : o_.key_file;
    if (need_key && !o_.unsigned_commands) {
      // A twin that stewartctl starts is a first try, not a platform: without a key file of
      // the operator's it gets a fresh key that lives as long as this program.
      if (o_.twin && o_.key_file.empty() && access(key_path.c_str(), F_OK) != 0) {
        const int rc = make_session_key(key_path);
        if (rc >= 0) return rc;
        key_path = session_key_path_;
      }
      const char* error = "";
      if (!bsp::read_key_file(key_path.c_str(), key_, error)) {
        std::fprintf(stderr, "stewartctl: %s: %s%s\n", key_path.c_str(), error,
                     access(key_path.c_str(), F_OK) != 0 ? kMakeAKey : "");
        return kExitFailed;
      }
      signer_ = std::make_unique<station::CommandSigner>(key_, static_cast<std::uint8_t>(o_.key_id),
                                                        static_cast<std::uint8_t>(o_.sender));
    }
    if (o_.twin) {
      std::vector<std::string> extra;
      std::string word;
      for (char ch : o_.twin_args + " ") {
        if (ch == ' ') {
          if (!word.empty()) extra.push_back(word);
          word.clear();
        } else {
          word += ch;
        }
      }
      std::string error;
      if (!twin_.start(need_key ? key_path : "", extra, error)) {
        std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
        return kExitFailed;
      }
      auto udp = std::make_unique<station::UdpTransport>();
      if (!udp->open(twin_.host_port())) return transport_failed(*udp);
      transport_ = std::move(udp);
    } else if (!o_.udp.empty()) {
      auto udp = std::make_unique<station::UdpTransport>();
      if (!udp->open(o_.udp)) return transport_failed(*udp);
      transport_ = std::move(udp);
    } else {
      auto serial = std::make_unique<station::SerialTransport>();
      if (!serial->open(o_.serial, o_.baud)) return transport_failed(*serial);
      transport_ = std::move(serial);
    }
    session_ = std::make_unique<station::LinkSession>(*transport_, signer_.get());
    if (!o_.record.empty()) {
      recorder_ = std::make_unique<record::LinkRecorder>(*profile_);
      if (!recorder_->open(o_.record, "stewartctl")) {
        std::fprintf(stderr, "stewartctl: %s\n", recorder_->error().c_str());
        return kExitFailed;
      }
      session_->set_tap(recorder_.get());
    }
    live_ = std::make_unique<station::LiveOutputs>(*profile_);
    if (!open_live_outputs(o_, *live_, *session_)) return kExitFailed;
    return -1;
  }

  // The first heartbeat makes us the platform's peer (it sends telemetry to no one else);
  // then the heartbeat keeps going. A twin just started gets a few seconds to come up.
  int attach(bool want_telemetry = true) {
    protocol::Command hb{};
    hb.type = MsgType::heartbeat;
    const int tries = o_.twin ? 25 : 1;
    Outcome o;
    for (int k = 0; k < tries && g_interrupted == 0; ++k) {
      o = session_->request(hb, o_.twin ? 200 : timeout_ms());
      if (o.kind != Outcome::Kind::timeout) break;
      if (o_.twin && twin_.exited()) break;
    }
    if (!o.acked()) {
      std::fprintf(stderr, "stewartctl: %s: the platform's answer to a heartbeat: %s\n", transport_->name().c_str(),
                   station::describe(o).c_str());
      if (o.kind == Outcome::Kind::timeout && !session_->health().transport_error.empty()) {
        std::fprintf(stderr, "stewartctl: %s\n", session_->health().transport_error.c_str());
      }
      if (o.kind == Outcome::Kind::timeout && o_.serial.empty()) {
        // Over the network the platform answers no one whose command it did not accept.
        std::fprintf(stderr, "stewartctl: over UDP the platform answers only commands it accepts: it is off, not at "
                             "this address, has another key, or has none yet (provision-key)\n");
      }
      if (o_.twin && twin_.exited()) std::fprintf(stderr, "stewartctl: the twin has exited (its messages are above)\n");
      return kExitFailed;
    }
    session_->set_heartbeat(true);
    if (!o_.json) std::fprintf(stderr, "stewartctl: %s, heartbeat on every %d ms while stewartctl runs\n",
                               transport_->name().c_str(), station::LinkSession::kHeartbeatPeriodMs);
    if (want_telemetry && !session_->wait_until([&] { return session_->have_telemetry(); }, timeout_ms())) {
      std::fprintf(stderr, "stewartctl: no telemetry within %.1f s\n", o_.timeout_s);
      return kExitFailed;
    }
    return -1;
  }

  // Closes the recording (--record); false with the reason on stderr if it could not be.
  bool close_recording() {
    if (!recorder_ || !recorder_->is_open()) return true;
    session_->set_tap(nullptr);
    const bool ok = recorder_->close();
    if (!o_.json) {
      std::fprintf(stderr, "stewartctl: %s: %llu messages%s\n", o_.record.c_str(),
                   static_cast<unsigned long long>(recorder_->messages()), ok ? "" : (", NOT closed: " + recorder_->error()).c_str());
    }
    return ok;
  }
  ~Connection() {
    close_recording();
    if (!session_key_path_.empty()) {
      unlink(session_key_path_.c_str());
      rmdir(session_key_path_.substr(0, session_key_path_.rfind('/')).c_str());
    }
  }
  std::uint64_t recorded() const { return recorder_ ? recorder_->messages() : 0; }

  station::LinkSession& session() { return *session_; }
  const params::Profile& profile() const { return *profile_; }
  int timeout_ms() const { return static_cast<int>(o_.timeout_s * 1000.0); }
  std::string name() const { return transport_ ? transport_->name() : ""; }
  const std::uint8_t (&key() const)[protocol::kKeySize] { return key_; }
  station::LiveOutputs* live() { return live_ && live_->active() ? live_.get() : nullptr; }

 private:
  // A key for this session only, in a folder of its own (mode 0700) under TMPDIR; the
  // destructor removes both.
  int make_session_key(const std::string& missing) {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/stewartctl-XXXXXX";
    if (mkdtemp(dir.data()) == nullptr) {
      std::fprintf(stderr, "stewartctl: cannot make a folder for the twin's session key in %s: %s\n",
                   dir.c_str(), std::strerror(errno));
      return kExitFailed;
    }
    std::string error;
    std::uint8_t key[protocol::kKeySize];
    if (!station::generate_key_file(dir + "/twin.key", key, error)) {
      rmdir(dir.c_str());
      std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
      return kExitFailed;
    }
    session_key_path_ = dir + "/twin.key";
    if (!o_.json) {
      std::fprintf(stderr, "stewartctl: no key file (%s): the twin gets a fresh key for this session only "
                           "(stewartctl key generate makes a lasting one)\n", missing.c_str());
    }
    return -1;
  }
  int transport_failed(const station::Transport& t) {
    std::fprintf(stderr, "stewartctl: %s\n", t.error().c_str());
    return kExitFailed;
  }
  const Options& o_;
  const params::Profile* profile_;
  std::uint8_t key_[protocol::kKeySize] = {};
  std::unique_ptr<station::CommandSigner> signer_;
  std::string session_key_path_;  // the twin's key for this session, when it has one
  station::TwinProcess twin_;
  std::unique_ptr<station::Transport> transport_;
  std::unique_ptr<station::LinkSession> session_;
  std::unique_ptr<record::LinkRecorder> recorder_;
  std::unique_ptr<station::LiveOutputs> live_;
};

runtime::Mode mode_of(const station::LinkSession& s) { return static_cast<runtime::Mode>(s.telemetry().mode); }

// Prints the outcome of one command; returns its exit status.
int report(const Options& o, const char* verb, const Outcome& r, json extra = json::object()) {
  if (o.json) {
    extra["verb"] = verb;
    extra["result"] = r.acked() ? "ack" : r.kind == Outcome::Kind::nack ? "nack" : "timeout";
    if (r.kind == Outcome::Kind::nack) {
      extra["reason"] = protocol::to_string(r.reason);
      extra["meaning"] = station::meaning(r.reason);
    }
    if (r.rtt_ms >= 0) extra["rtt_ms"] = r.rtt_ms;
    print_json(extra);
  } else {
    std::fprintf(r.acked() ? stdout : stderr, "%s: %s\n", verb, station::describe(r).c_str());
  }
  return r.acked() ? kExitOk : kExitFailed;
}

bool confirm(const Options& o, const std::string& what) {
  if (o.yes) return true;
  if (isatty(STDIN_FILENO) == 0) {
    throw UsageError{what + ": this moves the platform; give --yes to confirm when not at a terminal"};
  }
  std::fprintf(stderr, "%s\nThe platform will move. Is the area clear? [y/N] ", what.c_str());
  std::string answer;
  if (!std::getline(std::cin, answer)) return false;
  return answer == "y" || answer == "Y" || answer == "yes";
}

// Ctrl-C during a motion: disarm, and say so.
int interrupted(const Options& o, Connection& c) {
  const Outcome r = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  std::fprintf(stderr, "stewartctl: interrupted: disarm %s\n", station::describe(r).c_str());
  if (o.json) print_json({{"result", "interrupted"}, {"disarm", r.acked() ? "ack" : station::describe(r)}});
  return kExitFailed;
}

// Arms from IDLE for a motion; leaves RUN as it is. -1 when armed, else an exit status.
int ensure_armed(const Options& o, Connection& c) {
  runtime::Mode m = mode_of(c.session());
  if (m == runtime::Mode::boot || m == runtime::Mode::init) {
    // After boot or a calibration the estimator learns the gyro's bias first (the platform
    // must be still); IDLE follows by itself.
    if (!o.json) std::fprintf(stderr, "stewartctl: waiting for the estimator to initialise (%s)\n", runtime::to_string(m));
    c.session().wait_until([&] {
      const runtime::Mode now = mode_of(c.session());
      return g_interrupted != 0 || (now != runtime::Mode::boot && now != runtime::Mode::init);
    }, kInitWait_ms);
    m = mode_of(c.session());
  }
  if (m == runtime::Mode::run) return -1;
  if (m != runtime::Mode::idle) {
    std::fprintf(stderr, "stewartctl: the platform is in %s: it must be IDLE to arm%s\n", runtime::to_string(m),
                 m == runtime::Mode::fault ? " (stewartctl status shows the faults; clear them first)" : "");
    return kExitFailed;
  }
  const Outcome r = c.session().request(protocol::make_command(MsgType::arm), c.timeout_ms());
  if (!r.acked()) return report(o, "arm", r);
  if (!c.session().wait_until([&] { return mode_of(c.session()) == runtime::Mode::run; }, c.timeout_ms())) {
    std::fprintf(stderr, "stewartctl: armed, but telemetry does not show RUN\n");
    return kExitFailed;
  }
  return -1;
}

// The end of a motion: disarm, or (--stay) hold and keep the heartbeat until Ctrl-C.
int end_motion(const Options& o, Connection& c, int status) {
  if (o.stay && status == kExitOk) {
    std::fprintf(stderr, "stewartctl: holding; Ctrl-C disarms\n");
    c.session().wait_until([] { return g_interrupted != 0; }, 1 << 30);
  }
  const Outcome r = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  if (!o.json) std::fprintf(stderr, "stewartctl: disarm: %s\n", station::describe(r).c_str());
  return r.acked() ? status : kExitFailed;
}

void watch_loop(const Options& o, Connection& c, bool (*done)(void*), void* ctx) {
  station::StatusView view{c.name(), true, isatty(STDOUT_FILENO) != 0};
  while (g_interrupted == 0 && (done == nullptr || !done(ctx))) {
    c.session().wait_until([] { return g_interrupted != 0; }, kWatchRefreshMs);
    if (o.json) {
      json j{{"verb", "watch"}, {"link", station::health_json(c.session())}};
      if (c.session().have_telemetry()) j["telemetry"] = station::telemetry_json(c.session().telemetry());
      if (c.session().have_timing()) j["timing"] = station::timing_json(c.session().timing());
      print_json(j);
    } else {
      std::printf("\033[H\033[2J%s(Ctrl-C to stop)\n", station::status_text(c.session(), view).c_str());
    }
    std::fflush(stdout);
  }
}

// ---- verbs ------------------------------------------------------------------------------

int verb_status(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  c.session().poll(20);
  if (o.json) {
    print_json({{"verb", "status"},
                {"link", station::health_json(c.session())},
                {"telemetry", station::telemetry_json(c.session().telemetry())}});
  } else {
    std::fputs(station::status_text(c.session(), {c.name(), true, isatty(STDOUT_FILENO) != 0}).c_str(), stdout);
  }
  return rc >= 0 ? rc : kExitOk;
}

// The board's timing message comes once a second: wait for the next one (up to --timeout,
// at least the message's period and a half).
int verb_timing(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  const int wait_ms = std::max(c.timeout_ms(), 1500);
  if (!c.session().wait_until([&] { return g_interrupted != 0 || c.session().have_timing(); }, wait_ms) ||
      !c.session().have_timing()) {
    std::fprintf(stderr, "stewartctl: no timing message within %.1f s (firmware older than this stewartctl?)\n",
                 wait_ms * 1e-3);
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "timing"}, {"timing", station::timing_json(c.session().timing())}});
  } else {
    std::fputs(station::timing_table(c.session().timing()).c_str(), stdout);
  }
  return kExitOk;
}

int verb_watch(const Options& o) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  watch_loop(o, c, nullptr, nullptr);
  return kExitOk;
}

int verb_simple(const Options& o, MsgType t, const char* verb) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  return report(o, verb, c.session().request(protocol::make_command(t), c.timeout_ms()));
}

int verb_arm(const Options& o, bool detach) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!confirm(o, "arm: the legs are driven to hold the platform where it is")) return kExitFailed;
  const Outcome r = c.session().request(protocol::make_command(MsgType::arm), c.timeout_ms());
  rc = report(o, "arm", r);
  if (rc != kExitOk) return rc;
  if (detach) {
    std::fprintf(stderr, "stewartctl: detached: without a heartbeat the platform stops within its link-loss timeout\n");
    return kExitOk;
  }
  std::fprintf(stderr, "stewartctl: armed and holding; Ctrl-C disarms\n");
  watch_loop(o, c, nullptr, nullptr);
  const Outcome d = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  std::fprintf(stderr, "stewartctl: disarm: %s\n", station::describe(d).c_str());
  return d.acked() ? kExitOk : kExitFailed;
}

int verb_goto(const Options& o, const std::vector<double>& pose_in, double time_s, bool radians) {
  if (pose_in.size() != 6) throw UsageError{"goto wants X Y Z ROLL PITCH YAW"};
  if (!(time_s > 0.0) || time_s > 600.0) throw UsageError{"--time wants 0 < S <= 600 seconds"};
  protocol::Command g = protocol::make_command(MsgType::goto_pose);
  for (int i = 0; i < 6; ++i) {
    const double v = i < 3 ? pose_in[i] : (radians ? pose_in[i] : pose_in[i] * model::kDegToRad);
    if (!std::isfinite(v)) throw UsageError{"goto: not a finite number"};
    g.pose[i] = static_cast<float>(v);
  }
  g.duration_ms = static_cast<std::uint32_t>(std::llround(time_s * 1000.0));
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  char what[200];
  std::snprintf(what, sizeof what, "goto x %.1f y %.1f z %.1f mm, roll %.2f pitch %.2f yaw %.2f deg in %.1f s",
                g.pose[0] * 1e3, g.pose[1] * 1e3, g.pose[2] * 1e3, g.pose[3] / model::kDegToRad,
                g.pose[4] / model::kDegToRad, g.pose[5] / model::kDegToRad, time_s);
  if (!confirm(o, what)) return kExitFailed;
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  const Outcome r = c.session().request(g, c.timeout_ms());
  if (!r.acked()) return end_motion(o, c, report(o, "goto", r));
  // The largest error along the position and the rotation axes, of the latest estimate.
  const auto error_of = [&](const protocol::Telemetry& t, double& m, double& rad) {
    m = 0.0;
    rad = 0.0;
    for (int i = 0; i < 6; ++i) {
      double& worst = i < 3 ? m : rad;
      worst = std::fmax(worst, std::fabs(static_cast<double>(t.estimate[i]) - g.pose[i]));
    }
  };
  const auto held = [](const protocol::Telemetry& t) {
    for (std::int16_t d : t.duty_q15) {
      if (d != 0) return false;
    }
    return true;
  };
  float still_from[6] = {};  // the pose at the start of the still window
  std::uint32_t still_since_ms = 0;
  bool window_open = false;
  bool still_now = false;
  const auto settled = [&] {
    const protocol::Telemetry& t = c.session().telemetry();
    bool within = window_open;
    for (int i = 0; i < 6 && within; ++i) {
      const double band = (i < 3 ? kStillM_s : kStillRad_s) * kStillFor_ms * 1e-3;
      within = std::fabs(static_cast<double>(t.estimate[i]) - still_from[i]) <= band;
    }
    if (!within) {
      std::copy(std::begin(t.estimate), std::begin(t.estimate) + 6, still_from);
      still_since_ms = t.time_ms;
      window_open = true;
    }
    still_now = held(t) || (within && t.time_ms - still_since_ms >= kStillFor_ms);
    double m = 0.0, rad = 0.0;
    error_of(t, m, rad);
    // Still but far off is a platform on its way (a goto starts from rest) or stuck: only
    // standing within the tolerance ends the wait early.
    return still_now && m <= kArrivedM && rad <= kArrivedRad;
  };
  const bool there = c.session().wait_until([&] { return g_interrupted != 0 || settled(); },
                                            static_cast<int>((time_s + kSettle_s) * 1000.0));
  if (g_interrupted != 0) return interrupted(o, c);
  const protocol::Telemetry& t = c.session().telemetry();
  double err_m = 0.0, err_rad = 0.0;
  error_of(t, err_m, err_rad);
  json j{{"verb", "goto"}, {"result", "ack"}, {"arrived", there}, {"standing_still", still_now},
         {"error_m", err_m}, {"error_rad", err_rad}, {"pose", station::telemetry_json(t)["pose"]}};
  if (o.json) {
    print_json(j);
  } else if (there) {
    std::printf("goto: ack; arrived and standing still, %.2f mm / %.3f deg off (x %.1f y %.1f z %.1f mm)\n",
                err_m * 1e3, err_rad / model::kDegToRad, t.estimate[0] * 1e3, t.estimate[1] * 1e3, t.estimate[2] * 1e3);
  } else {
    std::printf("goto: ack; NOT standing still within 2 mm / 0.2 deg in time: %.2f mm / %.3f deg off, %s (x %.1f y %.1f "
                "z %.1f mm)\n",
                err_m * 1e3, err_rad / model::kDegToRad, still_now ? "still" : "moving", t.estimate[0] * 1e3,
                t.estimate[1] * 1e3, t.estimate[2] * 1e3);
  }
  return end_motion(o, c, there ? kExitOk : kExitFailed);
}

int verb_run(const Options& o, const std::string& name, double for_s) {
  control::Scenario s;
  if (!control::parse_scenario(name.c_str(), s) || s == control::Scenario::stream) {
    throw UsageError{"unknown scenario '" + name + "' (hold, step, sine, sine-paper)"};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  control::ReferenceGenerator gen;
  gen.start(s, model::home_pose(c.profile().geometry));
  const double duration_s = gen.duration_s();
  if (!confirm(o, "run " + name + (std::isfinite(duration_s) ? " (" + std::to_string(duration_s).substr(0, 5) + " s)" : ""))) {
    return kExitFailed;
  }
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  protocol::Command r = protocol::make_command(MsgType::run_scenario);
  r.scenario = static_cast<std::uint8_t>(runtime::scenario_id(s));
  const Outcome a = c.session().request(r, c.timeout_ms());
  if (!a.acked()) return end_motion(o, c, report(o, "run", a));
  const std::uint32_t t0 = c.session().telemetry().time_ms;
  if (!o.json) std::fprintf(stderr, "run %s: ack; Ctrl-C disarms\n", name.c_str());
  double run_s = std::isfinite(duration_s) ? duration_s : 0.0;
  if (for_s > 0.0) run_s = std::isfinite(duration_s) ? std::fmin(for_s, duration_s) : for_s;
  c.session().wait_until([&] {
    return g_interrupted != 0 || (c.session().telemetry().time_ms - t0) * 1e-3 >= run_s ||
           mode_of(c.session()) != runtime::Mode::run;
  }, static_cast<int>((run_s + 5.0) * 1000.0));
  if (g_interrupted != 0) return interrupted(o, c);
  const protocol::Telemetry& t = c.session().telemetry();
  const bool ran = t.mode == static_cast<std::uint8_t>(runtime::Mode::run);
  if (o.json) {
    print_json({{"verb", "run"}, {"result", ran ? "ack" : "stopped"}, {"scenario", name},
                {"mode", station::mode_name(t.mode)}, {"faults", station::fault_names(t.faults)}});
  } else {
    std::printf("run %s: %s after %.1f s\n", name.c_str(), ran ? "done" : "STOPPED", (t.time_ms - t0) * 1e-3);
  }
  return end_motion(o, c, ran ? kExitOk : kExitFailed);
}

int verb_stream(const Options& o, const std::string& file, double smoothing) {
  scenarios::Trajectory traj;
  scenarios::TrajectoryError err;
  if (!traj.load(file, smoothing, err)) {
    throw UsageError{file + (err.line > 0 ? ":" + std::to_string(err.line) : "") + ": " + err.message};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  const double length_s = traj.end_s() - traj.start_s();
  if (!confirm(o, "stream " + file + " (" + std::to_string(traj.rows()) + " rows, " +
                      std::to_string(length_s).substr(0, 5) + " s)")) {
    return kExitFailed;
  }
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  station::StreamFeeder feeder(traj);
  station::StreamFeeder::State state = station::StreamFeeder::State::feeding;
  // Bounded: the feeder is done once the firmware's time has passed the end of the file
  // by its settle time.
  while (g_interrupted == 0 && state == station::StreamFeeder::State::feeding) {
    state = feeder.step(c.session(), c.timeout_ms());
    c.session().poll(feeder.sent() == 0 ? 0 : 10);
  }
  if (g_interrupted != 0) return interrupted(o, c);
  if (state == station::StreamFeeder::State::failed) {
    std::fprintf(stderr, "stream: %s\n", feeder.failure().c_str());
    return end_motion(o, c, kExitFailed);
  }
  const bool ran = state == station::StreamFeeder::State::done;
  if (o.json) {
    print_json({{"verb", "stream"}, {"result", ran ? "ack" : "stopped"}, {"points", feeder.sent()},
                {"queue_full_retries", feeder.retries()}});
  } else {
    std::printf("stream: %s; %u points sent (%u retried on a full queue)\n", ran ? "done" : "STOPPED", feeder.sent(),
                feeder.retries());
  }
  return end_motion(o, c, ran ? kExitOk : kExitFailed);
}

int verb_calibrate(const Options& o, bool save) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!confirm(o, "calibrate: every leg is driven to both ends of its stroke, slowly, then home (about 40 s)")) return kExitFailed;
  protocol::Command cal = protocol::make_command(MsgType::calibrate);
  cal.calibrate_flags = save ? protocol::kCalibrateSave : 0;
  const Outcome a = c.session().request(cal, c.timeout_ms());
  if (!a.acked()) return report(o, "calibrate", a);
  using runtime::CalPhase;
  std::uint8_t last_phase = 0xFF;
  // The telemetry of the last run (passed, IDLE) may still be the latest when the ack comes:
  // the end counts only once this run has been seen (or, if never, after a second).
  bool seen_running = false;
  int polls = 0;
  const auto finished = [&] {
    const std::uint8_t p = c.session().telemetry().cal_phase;
    const bool calibrating = mode_of(c.session()) == runtime::Mode::calibrate;
    seen_running = seen_running || calibrating;
    return (p == static_cast<std::uint8_t>(CalPhase::passed) || p == static_cast<std::uint8_t>(CalPhase::failed) ||
            p == static_cast<std::uint8_t>(CalPhase::aborted)) &&
           !calibrating && (seen_running || polls >= 10);
  };
  // Bounded by the routine's own time-outs: three minutes is more than its three phases at
  // their time-outs (2 min 15 s).
  for (; polls < 1800 && g_interrupted == 0 && !finished(); ++polls) {
    c.session().wait_until([] { return g_interrupted != 0; }, 100);
    const std::uint8_t p = c.session().telemetry().cal_phase;
    if (p != last_phase) {
      last_phase = p;
      if (o.json) {
        print_json({{"verb", "calibrate"}, {"phase", runtime::to_string(static_cast<CalPhase>(p))}});
      } else {
        std::printf("calibrate: %s\n", runtime::to_string(static_cast<CalPhase>(p)));
      }
      std::fflush(stdout);
    }
  }
  if (g_interrupted != 0) return interrupted(o, c);
  c.session().poll(50);
  // A pass is saved by the platform's shell a moment later (a file, a flash slot).
  if (save && c.session().telemetry().cal_phase == static_cast<std::uint8_t>(CalPhase::passed)) {
    c.session().wait_until([&] { return c.session().telemetry().params_unsaved == 0 || g_interrupted != 0; },
                           c.timeout_ms() * 3);
  }
  const protocol::Telemetry& t = c.session().telemetry();
  const bool passed = t.cal_phase == static_cast<std::uint8_t>(CalPhase::passed) &&
                      t.cal_reason != static_cast<std::uint8_t>(runtime::CalReason::storage_failed);
  const json tj = station::telemetry_json(t)["calibration"];
  if (o.json) {
    json j = tj;
    j["verb"] = "calibrate";
    j["result"] = passed ? "passed" : "failed";
    j["saved"] = save && passed && t.params_unsaved == 0;
    print_json(j);
  } else {
    std::printf("calibrate: %s%s\n", runtime::to_string(static_cast<CalPhase>(t.cal_phase)),
                t.cal_reason != 0 ? (std::string(" (") + runtime::to_string(static_cast<runtime::CalReason>(t.cal_reason)) + ")").c_str() : "");
    std::printf("  leg  retracted  extended  span   result\n");
    for (int i = 0; i < 6; ++i) {
      std::printf("  %d    %5u      %5u    %5d  %s\n", i + 1, t.cal_retracted[i], t.cal_extended[i],
                  static_cast<int>(t.cal_extended[i]) - static_cast<int>(t.cal_retracted[i]),
                  runtime::to_string(static_cast<runtime::CalLegResult>(t.cal_result[i])));
    }
    if (passed) std::printf("  %s\n", save ? (t.params_unsaved == 0 ? "saved" : "applied, the save is pending") : "applied, not saved (param save keeps it)");
  }
  return passed ? kExitOk : kExitFailed;
}

// Heartbeats one after another, each waiting for its ack: the command round trip.
int verb_ping(const Options& o, int count) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  c.session().set_heartbeat(false);  // only the measured ones
  std::vector<double> rtt;
  int lost = 0;
  for (int k = 0; k < count && g_interrupted == 0; ++k) {
    const Outcome r = c.session().request(protocol::make_command(MsgType::heartbeat), c.timeout_ms());
    if (r.acked()) {
      rtt.push_back(r.rtt_ms);
    } else {
      ++lost;
    }
    c.session().poll(5);  // and whatever telemetry came meanwhile
  }
  std::sort(rtt.begin(), rtt.end());
  const auto at = [&rtt](double q) { return rtt.empty() ? -1.0 : rtt[static_cast<std::size_t>(q * static_cast<double>(rtt.size() - 1))]; };
  if (o.json) {
    print_json({{"verb", "ping"}, {"result", lost == 0 ? "ack" : "lost"}, {"count", count}, {"lost", lost},
                {"rtt_ms", {{"p50", at(0.5)}, {"p99", at(0.99)}, {"max", at(1.0)}}}});
  } else {
    std::printf("ping: %d of %d answered; round trip p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", count - lost, count,
                at(0.5), at(0.99), at(1.0));
  }
  return lost == 0 ? kExitOk : kExitFailed;
}

// ---- param --------------------------------------------------------------------------------

int with_table(const Options& o, Connection& c, std::vector<station::ParamRow>& rows) {
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  std::string error;
  if (!station::read_param_table(c.session(), c.timeout_ms(), rows, error)) {
    std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
    return kExitFailed;
  }
  (void)o;
  return -1;
}

const station::ParamRow& need_row(const std::vector<station::ParamRow>& rows, const std::string& name) {
  const station::ParamRow* r = station::find_row(rows, name);
  if (r == nullptr) throw UsageError{"the platform has no parameter '" + name + "' (stewartctl param list)"};
  return *r;
}

void print_row(const station::ParamRow& r) {
  std::printf("%4u  %-32s %14.6g %-8s [%g .. %g] default %g%s  (%s)\n", r.id, r.name.c_str(), r.value, r.unit.c_str(),
              r.min, r.max, r.default_value, r.modified ? "  MODIFIED" : "", station::modes_text(r.modes).c_str());
}

int verb_param_list(const Options& o, bool modified_only) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  json a = json::array();
  for (const station::ParamRow& r : rows) {
    if (modified_only && !r.modified) continue;
    if (o.json) {
      a.push_back(station::row_json(r));
    } else {
      print_row(r);
    }
  }
  if (o.json) print_json({{"verb", "param list"}, {"result", "ack"}, {"params", a}});
  return kExitOk;
}

int verb_param_get(const Options& o, const std::string& name) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const station::ParamRow& r = need_row(rows, name);
  if (o.json) {
    json j = station::row_json(r);
    j["verb"] = "param get";
    j["result"] = "ack";
    print_json(j);
  } else {
    print_row(r);
  }
  return kExitOk;
}

int verb_param_set(const Options& o, const std::string& name, const std::string& value_text) {
  double value = 0;
  try {
    std::size_t used = 0;
    value = std::stod(value_text, &used);
    if (used != value_text.size() || !std::isfinite(value)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError{"param set: '" + value_text + "' is not a number"};
  }
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const station::ParamRow& r = need_row(rows, name);
  protocol::Command s = protocol::make_command(MsgType::param_set);
  s.param_id = r.id;
  s.param_value = value;
  const Outcome a = c.session().request(s, c.timeout_ms());
  json extra{{"name", r.name}, {"id", r.id}};
  if (!a.values.empty()) extra["value"] = a.values.back().value;
  if (a.kind == Outcome::Kind::nack && a.reason == protocol::NackReason::out_of_range && !o.json) {
    std::fprintf(stderr, "%s takes %g .. %g %s\n", r.name.c_str(), r.min, r.max, r.unit.c_str());
  }
  const int status = report(o, "param set", a, extra);
  if (a.acked() && !o.json) std::printf("%s = %g %s (not saved: stewartctl param save)\n", r.name.c_str(), a.values.empty() ? value : a.values.back().value, r.unit.c_str());
  return status;
}

int verb_param_reset(const Options& o, const std::string& name, bool all) {
  if (all == !name.empty()) throw UsageError{"param reset wants one NAME, or --all"};
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  protocol::Command s = protocol::make_command(MsgType::param_reset);
  s.param_id = all ? 0xFFFF : need_row(rows, name).id;
  return report(o, "param reset", c.session().request(s, c.timeout_ms()));
}

int verb_param_backup(const Options& o, const std::string& file) {
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  const json b = station::backup_json(rows);
  std::ofstream out(file);
  out << b.dump(2) << "\n";
  out.close();
  if (!out) {
    std::fprintf(stderr, "stewartctl: cannot write %s\n", file.c_str());
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "param backup"}, {"result", "ack"}, {"file", file}, {"params", b["params"].size()}});
  } else {
    std::printf("param backup: %zu parameters in %s\n", b["params"].size(), file.c_str());
  }
  return kExitOk;
}

int verb_param_restore(const Options& o, const std::string& file, bool save) {
  json backup;
  {
    std::ifstream in(file);
    if (!in) throw UsageError{"cannot read " + file};
    try {
      backup = json::parse(in);
    } catch (const json::parse_error& e) {
      throw UsageError{file + " is not JSON: " + e.what()};
    }
  }
  Connection c(o);
  std::vector<station::ParamRow> rows;
  const int rc = with_table(o, c, rows);
  if (rc >= 0) return rc;
  std::vector<station::RestoreStep> steps;
  std::vector<std::string> problems;
  if (!station::plan_restore(backup, rows, steps, problems)) {
    for (const std::string& p : problems) std::fprintf(stderr, "param restore: %s: %s\n", file.c_str(), p.c_str());
    std::fprintf(stderr, "param restore: nothing was sent\n");
    if (o.json) print_json({{"verb", "param restore"}, {"result", "refused"}, {"problems", problems}});
    return kExitFailed;
  }
  int failed = 0;
  for (const station::RestoreResult& r : station::send_restore(c.session(), steps, c.timeout_ms())) {
    if (!r.outcome.acked()) {
      ++failed;
      std::fprintf(stderr, "param restore: %s = %g: %s\n", r.row->name.c_str(), r.value,
                   station::describe(r.outcome).c_str());
    } else if (!o.json) {
      std::printf("%s = %g %s\n", r.row->name.c_str(), r.value, r.row->unit.c_str());
    }
  }
  Outcome saved;
  saved.kind = Outcome::Kind::ack;
  if (failed == 0 && save && !steps.empty()) {
    saved = c.session().request(protocol::make_command(MsgType::param_save), c.timeout_ms() * 3);
  }
  if (o.json) {
    print_json({{"verb", "param restore"}, {"result", failed == 0 && saved.acked() ? "ack" : "nack"},
                {"changed", steps.size() - static_cast<std::size_t>(failed)}, {"failed", failed},
                {"saved", save && saved.acked() && failed == 0}});
  } else {
    std::printf("param restore: %zu changed, %d refused%s\n", steps.size() - static_cast<std::size_t>(failed), failed,
                failed == 0 && save ? (saved.acked() ? ", saved" : (", save: " + station::describe(saved)).c_str()) : "");
  }
  return failed == 0 && saved.acked() ? kExitOk : kExitFailed;
}

// ---- provision-key, record, replay ------------------------------------------------------

int verb_provision(const Options& o, bool generate) {
  if (o.twin) {
    throw UsageError{"provision-key: a twin started by stewartctl gets its key at start (the key file, or a fresh one "
                     "for the session); stewartctl key generate makes a key file"};
  }
  if (o.udp.empty() == o.serial.empty()) throw UsageError{"provision-key wants --serial DEVICE (or --udp to a twin on loopback)"};
  const std::string path = o.key_file.empty() ? station::default_key_path() : o.key_file;
  std::uint8_t key[protocol::kKeySize];
  const char* error = "";
  if (!bsp::read_key_file(path.c_str(), key, error)) {
    if (!generate || access(path.c_str(), F_OK) == 0) {
      std::fprintf(stderr, "stewartctl: %s: %s%s\n", path.c_str(), error, generate ? "" : kMakeAKey);
      return kExitFailed;
    }
    std::string gen_error;
    if (!station::generate_key_file(path, key, gen_error)) {
      std::fprintf(stderr, "stewartctl: %s\n", gen_error.c_str());
      return kExitFailed;
    }
    std::fprintf(stderr, "stewartctl: a new key in %s (mode 600): keep it, it is the platform's\n", path.c_str());
  }
  Connection c(o);
  const int rc = c.open(false);
  if (rc >= 0) return rc;
  protocol::Command p = protocol::make_command(MsgType::provision_key);
  p.key_id = static_cast<std::uint8_t>(o.key_id);
  for (std::size_t i = 0; i < protocol::kKeySize; ++i) p.key[i] = key[i];
  // Fresh at every provisioning: the platform's boot sessions derive from it, so the same
  // key provisioned again never opens a session it had before.
  if (!bsp::random_salt(p.salt, error)) {
    std::fprintf(stderr, "stewartctl: provision-key: %s\n", error);
    return kExitFailed;
  }
  const Outcome a = c.session().request(p, c.timeout_ms() * 3);
  return report(o, "provision-key", a, {{"key_id", o.key_id}, {"key_file", path}});
}

// A key file for a board, made here and nothing sent: `provision-key` gives it to the board.
int verb_key_generate(const Options& o) {
  const std::string path = o.key_file.empty() ? station::default_key_path() : o.key_file;
  std::uint8_t key[protocol::kKeySize];
  std::string error;
  if (!station::generate_key_file(path, key, error)) {
    // A key file is never replaced: the platform it was given to would stop obeying.
    std::fprintf(stderr, "stewartctl: key generate: %s%s\n", error.c_str(),
                 access(path.c_str(), F_OK) == 0 ? " (--key PATH makes one elsewhere)" : "");
    return kExitFailed;
  }
  if (o.json) {
    print_json({{"verb", "key generate"}, {"key_file", path}});
  } else {
    std::printf("a new key in %s (mode 600): keep it, it will be the platform's.\n"
                "Give it to a Zynq over its serial line: stewartctl --serial DEVICE provision-key\n"
                "(a myRIO: docs/operating.md, Provisioning a key)\n", path.c_str());
  }
  return kExitOk;
}

struct RecordStop {
  std::int64_t end_ns;
};

int verb_record(Options o, const std::string& file, double duration_s) {
  if (!o.record.empty() && o.record != file) throw UsageError{"record FILE and --record name two files"};
  o.record = file;
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!o.json) std::fprintf(stderr, "stewartctl: recording to %s; Ctrl-C stops\n", file.c_str());
  RecordStop stop{duration_s > 0 ? station::host_now_ns() + static_cast<std::int64_t>(duration_s * 1e9) : 0};
  watch_loop(o, c, [](void* ctx) {
    const auto* s = static_cast<RecordStop*>(ctx);
    return s->end_ns != 0 && station::host_now_ns() >= s->end_ns;
  }, &stop);
  const std::uint64_t messages = c.recorded();
  const bool ok = c.close_recording();
  const station::LinkHealth& h = c.session().health();
  if (o.json) {
    print_json({{"verb", "record"}, {"result", ok ? "ack" : "failed"}, {"file", file}, {"messages", messages},
                {"telemetry", h.telemetry}, {"telemetry_lost", h.telemetry_lost}});
  }
  return ok ? kExitOk : kExitFailed;
}

int verb_replay(const Options& o, const std::string& file, double speed) {
  record::ReplayTransport replay;
  if (!replay.open(file, speed)) {
    std::fprintf(stderr, "stewartctl: %s\n", replay.error().c_str());
    return kExitFailed;
  }
  station::LinkSession session(replay, nullptr);
  const params::Profile* profile = params::find_profile(o.profile.c_str());
  if (profile == nullptr) throw UsageError{"unknown profile '" + o.profile + "' (paper or default)"};
  station::LiveOutputs live(*profile);
  if (!open_live_outputs(o, live, session)) return kExitFailed;
  if (!o.json) std::fprintf(stderr, "stewartctl: replaying %s (%.1f s at %gx); Ctrl-C stops\n", file.c_str(),
                            replay.duration_s(), speed);
  station::StatusView view{replay.name(), false, isatty(STDOUT_FILENO) != 0};
  while (g_interrupted == 0 && !replay.finished()) {
    session.wait_until([] { return g_interrupted != 0; }, kWatchRefreshMs);
    if (o.json) {
      if (session.have_telemetry()) print_json({{"verb", "replay"}, {"telemetry", station::telemetry_json(session.telemetry())}});
    } else {
      std::printf("\033[H\033[2J%s(replay, Ctrl-C to stop)\n", station::status_text(session, view).c_str());
    }
    std::fflush(stdout);
  }
  const station::LinkHealth& h = session.health();
  if (o.json) {
    print_json({{"verb", "replay"}, {"result", "ack"}, {"telemetry", h.telemetry}, {"crc_errors", h.frames.crc_errors}});
  } else {
    std::fprintf(stderr, "stewartctl: replayed %u telemetry frames\n", h.telemetry);
  }
  return kExitOk;
}

// ---- serve ---------------------------------------------------------------------------------

struct ServeOptions {
  std::string listen = "127.0.0.1:8080", recordings = "recordings", web_root = STEWART_HMI_WEB_ROOT;
  bool allow_remote = false;
};

int verb_serve(const Options& o, const ServeOptions& so) {
  hmi::HmiServerConfig sc;
  sc.listen = so.listen;
  sc.allow_remote = so.allow_remote;
  sc.web_root = so.web_root;
  sc.vendor_root = so.web_root + "/node_modules";
  if (access((sc.web_root + "/index.html").c_str(), R_OK) != 0) {
    throw UsageError{"serve: no page in " + sc.web_root + " (--web-root names the folder with index.html)"};
  }
  if (access((sc.vendor_root + "/three/build/three.module.js").c_str(), R_OK) != 0 ||
      access((sc.vendor_root + "/uplot/dist/uPlot.esm.js").c_str(), R_OK) != 0) {
    std::fprintf(stderr, "stewartctl: serve: the page's libraries are not in %s (toolchain/deps.sh installs them)\n",
                 sc.vendor_root.c_str());
    return kExitFailed;
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  // Served beyond loopback, every request needs this start's token (hmi_server.hpp).
  const bool remote = so.allow_remote;
  if (remote) sc.token = hmi::make_token();
  hmi::HmiServer server;
  std::string error;
  if (!server.start(sc, error)) throw UsageError{error};
  hmi::BridgeConfig bc;
  bc.link_name = c.name();
  bc.recordings_dir = so.recordings;
  bc.timeout_ms = c.timeout_ms();
  bc.live = c.live();
  hmi::HmiBridge bridge(c.session(), server, c.profile(), bc);
  std::fprintf(stderr, "stewartctl: the HMI is at %s%s\nstewartctl: Ctrl-C stops serving (a moving platform is disarmed)\n",
               server.url().c_str(), remote ? "  (the token is this start's; anyone with this address can move the platform)" : "");
  if (o.json) print_json({{"verb", "serve"}, {"url", server.url()}, {"port", server.port()}});
  std::fflush(stdout);
  while (g_interrupted == 0) bridge.step(5);
  bridge.finish("interrupted");
  // A moment for the last messages to reach the tabs.
  c.session().poll(50);
  server.stop();
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"stewartctl: operate a Stewart platform over its link (the myRIO or the twin over UDP, the Zynq over serial)"};
  app.set_help_all_flag("--help-all", "every verb's help");
  app.require_subcommand(1);
  app.add_option("--udp", o.udp, "the myRIO or a twin: HOST:PORT");
  app.add_option("--serial", o.serial, "the Zynq's link: a serial device, e.g. /dev/ttyUSB1");
  app.add_option("--baud", o.baud, "the serial link's baud rate")->capture_default_str();
  app.add_flag("--twin", o.twin, "start the real-time twin (stewart_sim --realtime) on loopback and talk to it");
  app.add_option("--twin-args", o.twin_args, "more options for the twin, e.g. \"--pot-error off --seed 3\"");
  app.add_option("--key", o.key_file, "the key file (default " + station::default_key_path() + ")");
  app.add_option("--key-id", o.key_id, "the key's id")->check(CLI::Range(0, 255))->capture_default_str();
  app.add_option("--sender", o.sender, "this program's sender id (0-15; one per program commanding at once)")
      ->check(CLI::Range(0, protocol::kSenders - 1))->capture_default_str();
  app.add_flag("--unsigned", o.unsigned_commands, "send unsigned commands (a platform started --insecure)");
  app.add_option("--profile", o.profile, "the platform's profile (draws the legs in recordings)")->capture_default_str();
  app.add_flag("--json", o.json, "machine-readable output: one JSON object per result on stdout");
  app.add_flag("-y,--yes", o.yes, "do not ask before moving the platform");
  app.add_option("--timeout", o.timeout_s, "seconds to wait for an answer")->check(CLI::Range(0.05, 60.0))->capture_default_str();
  app.add_option("--plotjuggler", o.plotjuggler, "send telemetry to PlotJuggler's UDP server (JSON) at HOST:PORT");
  app.add_option("--record", o.record, "record whatever the verb does to FILE.mcap");
  app.add_option("--foxglove", o.foxglove, "serve telemetry, pose and legs live to Foxglove on [HOST:]PORT (loopback by default)");

  auto* status = app.add_subcommand("status", "one screen: mode, faults, pose, legs, link health");
  auto* watch = app.add_subcommand("watch", "the status screen, live, until Ctrl-C");
  auto* timing = app.add_subcommand("timing", "the board's tick lateness and slow-step histograms since boot");
  bool detach = false;
  auto* arm = app.add_subcommand("arm", "arm and hold where the platform is, until Ctrl-C (disarms)");
  arm->add_flag("--detach", detach, "exit once armed (the link-loss failsafe then stops the platform)");
  auto* disarm = app.add_subcommand("disarm", "stop driving the legs");
  auto* hold = app.add_subcommand("hold", "hold the current reference pose");
  auto* clear = app.add_subcommand("clear", "clear the latched faults (if their causes have gone)");
  std::vector<double> pose;
  double goto_time = 2.0;
  bool radians = false;
  auto* go = app.add_subcommand("goto", "move to a pose: X Y Z in metres, ROLL PITCH YAW in degrees");
  go->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->expected(6)->required()->allow_extra_args(false);
  go->add_option("--time", goto_time, "seconds for the move")->capture_default_str();
  go->add_flag("--rad", radians, "the angles are in radians");
  std::string scenario;
  auto* run = app.add_subcommand("run", "run a built-in scenario: hold, step, sine, sine-paper");
  run->add_option("scenario", scenario, "the scenario")->required();
  double run_for = 0.0;
  run->add_option("--for", run_for, "follow it for at most this many seconds, then end the motion")
      ->check(CLI::PositiveNumber);
  std::string stream_file;
  double smoothing = 0.0;
  auto* stream = app.add_subcommand("stream", "stream a trajectory file (t,x,y,z,roll,pitch,yaw; s, m, rad)");
  stream->add_option("file", stream_file, "the CSV file")->required()->check(CLI::ExistingFile);
  stream->add_option("--smoothing", smoothing, "the spline's smoothing (0 interpolates)")->capture_default_str();
  for (CLI::App* m : {go, run, stream}) m->add_flag("--stay", o.stay, "hold at the end until Ctrl-C instead of disarming");
  bool no_save = false;
  auto* calibrate = app.add_subcommand("calibrate", "find every pot's end codes, and save them");
  calibrate->add_flag("--no-save", no_save, "apply what is found without saving it");
  auto* param = app.add_subcommand("param", "the platform's parameters");
  param->require_subcommand(1);
  bool modified_only = false, reset_all = false, restore_save = false;
  std::string pname, pvalue, pfile;
  auto* plist = param->add_subcommand("list", "every parameter, with its unit, range and default");
  plist->add_flag("--modified", modified_only, "only those that differ from their default");
  auto* pget = param->add_subcommand("get", "one parameter");
  pget->add_option("name", pname, "its name or id")->required();
  auto* pset = param->add_subcommand("set", "change one parameter (not saved until param save)");
  pset->add_option("name", pname, "its name or id")->required();
  pset->add_option("value", pvalue, "the new value")->required();
  auto* psave = param->add_subcommand("save", "store the current values on the platform");
  auto* preset = param->add_subcommand("reset", "one parameter, or all, back to the default");
  preset->add_option("name", pname, "its name or id");
  preset->add_flag("--all", reset_all, "every parameter");
  auto* pbackup = param->add_subcommand("backup", "write every settable value to a JSON file");
  pbackup->add_option("file", pfile, "FILE.json")->required();
  auto* prestore = param->add_subcommand("restore", "set the values of a backup (checked before anything is sent)");
  prestore->add_option("file", pfile, "FILE.json")->required();
  prestore->add_flag("--save", restore_save, "save once every value is set");
  bool generate = false;
  auto* provision = app.add_subcommand("provision-key", "give the platform its key, over a local line (Zynq serial)");
  provision->add_flag("--generate", generate, "make a new key file first if there is none");
  auto* key = app.add_subcommand("key", "the operator's key file");
  key->require_subcommand(1);
  auto* key_generate = key->add_subcommand("generate", "make a new key file (--key PATH, or the default); nothing is sent");
  std::string record_file;
  double record_s = 0.0;
  auto* rec = app.add_subcommand("record", "record the link to an MCAP file until Ctrl-C");
  rec->add_option("file", record_file, "FILE.mcap")->required();
  rec->add_option("--duration", record_s, "stop after this many seconds");
  std::string replay_file;
  double speed = 1.0;
  auto* replay = app.add_subcommand("replay", "play a recording back into the status screen and the live outputs");
  replay->add_option("file", replay_file, "FILE.mcap")->required()->check(CLI::ExistingFile);
  replay->add_option("--speed", speed, "1 is real time")->check(CLI::PositiveNumber)->capture_default_str();
  int ping_count = 100;
  auto* ping = app.add_subcommand("ping", "heartbeats one after another: the command round trip");
  ping->add_option("--count", ping_count, "how many")->check(CLI::Range(1, 100000))->capture_default_str();
  ServeOptions serve_options;
  auto* serve = app.add_subcommand("serve", "the browser HMI: the page on http://127.0.0.1:8080/, bridged to the link");
  serve->add_option("--listen", serve_options.listen, "[HOST:]PORT to serve the page on (loopback unless --allow-remote)")
      ->capture_default_str();
  serve->add_flag("--allow-remote", serve_options.allow_remote,
                  "serve to other hosts too (--listen 0.0.0.0:PORT), each request with this start's token");
  serve->add_option("--recordings", serve_options.recordings, "the folder the page's recordings go to and replay from")
      ->capture_default_str();
  serve->add_option("--web-root", serve_options.web_root, "the page's folder (index.html, js/, css/, node_modules/)")
      ->capture_default_str();

  const int parsed = apps::parse_command_line(app, argc, argv, "stewartctl");
  if (parsed >= 0) return parsed;
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_interrupted = 1; };
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  try {
    if (*status) return verb_status(o);
    if (*watch) return verb_watch(o);
    if (*timing) return verb_timing(o);
    if (*arm) return verb_arm(o, detach);
    if (*disarm) return verb_simple(o, MsgType::disarm, "disarm");
    if (*hold) return verb_simple(o, MsgType::hold, "hold");
    if (*clear) return verb_simple(o, MsgType::clear_fault, "clear");
    if (*go) return verb_goto(o, pose, goto_time, radians);
    if (*run) return verb_run(o, scenario, run_for);
    if (*stream) return verb_stream(o, stream_file, smoothing);
    if (*calibrate) return verb_calibrate(o, !no_save);
    if (*plist) return verb_param_list(o, modified_only);
    if (*pget) return verb_param_get(o, pname);
    if (*pset) return verb_param_set(o, pname, pvalue);
    if (*psave) return verb_simple(o, MsgType::param_save, "param save");
    if (*preset) return verb_param_reset(o, pname, reset_all);
    if (*pbackup) return verb_param_backup(o, pfile);
    if (*prestore) return verb_param_restore(o, pfile, restore_save);
    if (*provision) return verb_provision(o, generate);
    if (*key_generate) return verb_key_generate(o);
    if (*rec) return verb_record(o, record_file, record_s);
    if (*replay) return verb_replay(o, replay_file, speed);
    if (*ping) return verb_ping(o, ping_count);
    if (*serve) return verb_serve(o, serve_options);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "stewartctl: %s\n", e.message.c_str());
    return kExitUsage;
  }
  return kExitUsage;
}
