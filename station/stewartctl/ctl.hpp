// What stewartctl's parts share: its options, the connection a verb opens, the helpers
// that answer in words or JSON, and the verbs, one family per file (verbs_*.cpp).
#pragma once

#include <signal.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_conventions.hpp"
#include "link/link_session.hpp"
#include "link/platform_link.hpp"
#include "live/live_outputs.hpp"
#include "motion/washout.hpp"
#include "params/profile.hpp"
#include "protocol/link_messages.hpp"
#include "record/link_recorder.hpp"
#include "runtime/firmware.hpp"

namespace stewart::ctl {

using json = nlohmann::ordered_json;
using protocol::MsgType;
using station::Outcome;

inline constexpr int kExitOk = 0, kExitFailed = 1, kExitUsage = apps::kExitUsage;
// What a missing key file's message names as its mend: a verb that needs no link.
inline constexpr const char* kMakeAKey = " (stewartctl key generate makes one)";
inline constexpr int kWatchRefreshMs = 100;
// The estimator's initialisation after boot or a calibration, with room to spare.
inline constexpr int kInitWait_ms = 20000;

// Set by SIGINT and SIGTERM: every waiting loop ends on it.
extern volatile sig_atomic_t g_interrupted;

struct Options {
  std::string udp, serial, shared, twin_args, key_file, profile = "default", plotjuggler, foxglove, record;
  unsigned baud = station::kZynqLinkBaud;
  bool twin = false, unsigned_commands = false, json = false, yes = false, stay = false;
  int key_id = 1, sender = 1;
  double timeout_s = 2.0;
};

// A usage error found after parsing (exit 2).
struct UsageError {
  std::string message;
};

void print_json(const json& j);

// --plotjuggler and --foxglove, fed from `s`. False (said on stderr) when one cannot open.
bool open_live_outputs(const Options& o, station::LiveOutputs& live, station::LinkSession& s);

// The link, the signer and whatever started the twin, for the length of one verb.
class Connection {
 public:
  explicit Connection(const Options& o) : o_(o), profile_(params::find_profile(o.profile.c_str())) {}
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Opens the transport (and the twin), reads the key. Returns an exit status, or -1 on
  // success.
  int open(bool need_key = true);
  // The first heartbeat makes us the platform's peer (it sends telemetry to no one else);
  // then the heartbeat keeps going. A twin just started gets a few seconds to come up.
  int attach(bool want_telemetry = true);
  // Closes the recording (--record); false with the reason on stderr if it could not be.
  bool close_recording();
  std::uint64_t recorded() const { return recorder_ ? recorder_->messages() : 0; }

  station::LinkSession& session() { return link_.session(); }
  const params::Profile& profile() const { return *profile_; }
  int timeout_ms() const { return static_cast<int>(o_.timeout_s * 1000.0); }
  std::string name() const { return link_.name(); }
  const std::uint8_t (&key() const)[protocol::kKeySize] { return link_.key(); }
  station::LiveOutputs* live() { return live_ && live_->active() ? live_.get() : nullptr; }

 private:
  const Options& o_;
  const params::Profile* profile_;
  // Declared before what uses its session, so that they go first.
  station::PlatformLink link_;
  std::unique_ptr<record::LinkRecorder> recorder_;
  std::unique_ptr<station::LiveOutputs> live_;
};

runtime::Mode mode_of(const station::LinkSession& s);
// Prints the outcome of one command; returns its exit status.
int report(const Options& o, const char* verb, const Outcome& r, json extra = json::object());
// Asks before a motion (unless --yes); throws UsageError off a terminal without --yes.
bool confirm(const Options& o, const std::string& what);
// Ctrl-C during a motion: disarm, and say so.
int interrupted(const Options& o, Connection& c);
// Arms from IDLE for a motion; leaves RUN as it is. -1 when armed, else an exit status.
int ensure_armed(const Options& o, Connection& c);
// The end of a motion: disarm, or (--stay) hold and keep the heartbeat until Ctrl-C.
int end_motion(const Options& o, Connection& c, int status);
// The status screen (or one JSON object per refresh) until Ctrl-C or done(ctx).
void watch_loop(const Options& o, Connection& c, bool (*done)(void*), void* ctx);

// The verbs (exit status 0, 1 or 2: cli_conventions.hpp), by family.
// verbs_world.cpp: no link needed
struct EarthquakeArgs {
  std::string file, out, series, axis = "x", units = "g", column;
};
struct SeaArgs {
  std::string out, series, spectrum = "jonswap";
  double hs_m = 2.0, tp_s = 8.0, heading_deg = 45.0, duration_s = 60.0;
  std::uint64_t seed = 1;
};
// check and reach: `frame_sets` (NAME=VALUE of the frames' parameters) put the poses in
// those frames.
int verb_check(const Options& o, const std::vector<double>& pose, bool radians, const std::vector<double>& from,
               double time_s, const std::vector<std::string>& frame_sets);
int verb_reach(const Options& o, const std::vector<double>& pose, bool radians, const std::string& along,
               const std::vector<std::string>& frame_sets);
int verb_motion_earthquake(const Options& o, const EarthquakeArgs& a);
int verb_motion_sea(const Options& o, const SeaArgs& a);
struct WashoutArgs {
  std::string file, out, series;
  motion::WashoutParams params;
};
int verb_motion_washout(const Options& o, const WashoutArgs& a);
// verbs_live.cpp: vehicle cues live over UDP, as offboard setpoints.
struct LiveArgs {
  std::string listen, fields = "fx,fy,fz,wx,wy,wz", accel_units = "m/s2", rate_units = "rad/s", series;
  double scale = 0.5, seconds = 0.0, input_timeout_s = 0.5;
  motion::WashoutParams params;
};
int verb_motion_live(const Options& o, const LiveArgs& a);
// verbs_status.cpp
int verb_status(const Options& o);
int verb_timing(const Options& o);
int verb_watch(const Options& o);
int verb_ping(const Options& o, int count);
// verbs_motion.cpp
int verb_simple(const Options& o, MsgType t, const char* verb);
int verb_arm(const Options& o, bool detach);
int verb_goto(const Options& o, const std::vector<double>& pose_in, double time_s, bool radians);
// A relative move (model::relative_move) from the reference, in the work or the tool frame.
int verb_move(const Options& o, const std::vector<double>& delta_in, bool tool, double time_s, bool radians);
int verb_run(const Options& o, const std::string& name, double for_s);
int verb_stream(const Options& o, const std::string& file, double smoothing);
int verb_calibrate(const Options& o, bool save);
// Without a name: the controllers this stewartctl knows; with one: select it (IDLE only).
int verb_controller(const Options& o, const std::string& name);
// Likewise the estimators (IDLE only; the platform starts INIT again with the new one).
int verb_estimator(const Options& o, const std::string& name);
// verbs_param.cpp
int verb_param_list(const Options& o, bool modified_only);
int verb_param_get(const Options& o, const std::string& name);
int verb_param_set(const Options& o, const std::string& name, const std::string& value_text);
int verb_param_reset(const Options& o, const std::string& name, bool all);
int verb_param_backup(const Options& o, const std::string& file);
int verb_param_restore(const Options& o, const std::string& file, bool save);
// verbs_keys.cpp
int verb_provision(const Options& o, bool generate);
int verb_key_generate(const Options& o);
// verbs_recording.cpp
int verb_record(Options o, const std::string& file, double duration_s);
int verb_replay(const Options& o, const std::string& file, double speed);
// Every telemetry frame of a recording as a CSV row (the columns of stewart_sim's run.csv
// where they mean the same), for analysis off line; "-" writes to stdout.
int verb_export(const Options& o, const std::string& file, const std::string& csv_path);
// verbs_serve.cpp
struct ServeOptions {
  std::string listen = "127.0.0.1:8080", recordings = "recordings", web_root = STEWART_HMI_WEB_ROOT;
  std::string share = "127.0.0.1:14660";  // the shared session's endpoint (shared/shared_link.hpp), or "off"
  bool share_named = false;               // --share given: an endpoint that cannot open is an error
  bool allow_remote = false;
};
int verb_serve(const Options& o, const ServeOptions& so);

}  // namespace stewart::ctl
