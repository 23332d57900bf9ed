// stewartctl: the operator's command line for the platform, over its link.
//
//   stewartctl [--udp HOST:PORT | --serial DEVICE [--baud N] | --twin [--twin-args "..."] | --shared HOST:PORT]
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

#include <cstdio>
#include <string>
#include <vector>

#include "link/key_store.hpp"
#include "link/telemetry_view.hpp"
#include "stewartctl/ctl.hpp"

using namespace stewart;
using namespace stewart::ctl;

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "stewartctl: operate a Stewart platform over its link (the myRIO or the twin over UDP, the Zynq over serial)"};
  app.set_help_all_flag("--help-all", "every verb's help");
  app.require_subcommand(1);
  app.add_option("--udp", o.udp, "the myRIO or a twin: HOST:PORT");
  app.add_option("--serial", o.serial, "the Zynq's link: a serial device, e.g. /dev/ttyUSB1");
  app.add_option("--shared", o.shared,
                 "the platform a stewartctl serve on this machine shares: its HOST:PORT (serve --share, default "
                 "127.0.0.1:14660)");
  app.add_option("--baud", o.baud, "the serial link's baud rate")->capture_default_str();
  app.add_flag("--twin", o.twin, "start the real-time twin (stewart_sim --realtime) on loopback and talk to it");
  app.add_option("--twin-args", o.twin_args, "more options for the twin, e.g. \"--pot-error off --seed 3\"");
  app.add_option("--key", o.key_file, "the key file (default " + station::default_key_path() + ")");
  app.add_option("--key-id", o.key_id, "the key's id")->check(CLI::Range(0, 255))->capture_default_str();
  app.add_option("--sender", o.sender, "this program's sender id (0-15; one per program commanding at once)")
      ->check(CLI::Range(0, protocol::kSenders - 1))
      ->capture_default_str();
  app.add_flag("--unsigned", o.unsigned_commands, "send unsigned commands (a platform started --insecure)");
  app.add_option("--profile", o.profile, "the platform's profile (draws the legs in recordings)")
      ->capture_default_str();
  app.add_flag("--json", o.json, "machine-readable output: one JSON object per result on stdout");
  app.add_flag("-y,--yes", o.yes, "do not ask before moving the platform");
  app.add_option("--timeout", o.timeout_s, "seconds to wait for an answer")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  app.add_option("--plotjuggler", o.plotjuggler, "send telemetry to PlotJuggler's UDP server (JSON) at HOST:PORT");
  app.add_option("--record", o.record, "record whatever the verb does to FILE.mcap");
  app.add_option("--foxglove", o.foxglove,
                 "serve telemetry, pose and legs live to Foxglove on [HOST:]PORT (loopback by default)");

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
  std::vector<double> move_delta;
  double move_time = 2.0;
  bool move_tool = false;
  auto* move = app.add_subcommand(
      "move",
      "a relative move from the reference: DX DY DZ in metres, DROLL DPITCH DYAW in degrees, in the work frame "
      "(or --tool), turning about the pivot");
  move->add_option("delta", move_delta, "DX DY DZ DROLL DPITCH DYAW")->expected(6)->required()->allow_extra_args(false);
  move->add_option("--time", move_time, "seconds for the move")->capture_default_str();
  move->add_flag("--tool", move_tool, "along and about the tool frame's axes as they are now");
  move->add_flag("--rad", radians, "the angles are in radians");
  std::string controller_name;
  auto* controller = app.add_subcommand("controller", "the firmware's controllers, or select one by name (IDLE only)");
  controller->add_option("name", controller_name, station::controller_names());
  std::string estimator_name;
  auto* estimator = app.add_subcommand(
      "estimator", "the firmware's estimators, or select one by name (IDLE only: the platform starts INIT again)");
  estimator->add_option("name", estimator_name, station::estimator_names());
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
  for (CLI::App* m : {go, run, stream})
    m->add_flag("--stay", o.stay, "hold at the end until Ctrl-C instead of disarming");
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
  auto* key_generate =
      key->add_subcommand("generate", "make a new key file (--key PATH, or the default); nothing is sent");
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
  std::string export_file, export_csv;
  auto* export_ = app.add_subcommand("export", "every telemetry frame of a recording as CSV (the columns of run.csv)");
  export_->add_option("file", export_file, "FILE.mcap")->required()->check(CLI::ExistingFile);
  export_->add_option("--csv", export_csv, "OUT.csv, or - for stdout")->required();
  int ping_count = 100;
  auto* ping = app.add_subcommand("ping", "heartbeats one after another: the command round trip");
  ping->add_option("--count", ping_count, "how many")->check(CLI::Range(1, 100000))->capture_default_str();
  ServeOptions serve_options;
  auto* serve = app.add_subcommand("serve", "the browser HMI: the page on http://127.0.0.1:8080/, bridged to the link");
  serve
      ->add_option("--listen", serve_options.listen,
                   "[HOST:]PORT to serve the page on (loopback unless --allow-remote)")
      ->capture_default_str();
  serve->add_flag("--allow-remote", serve_options.allow_remote,
                  "serve to other hosts too (--listen 0.0.0.0:PORT), each request with this start's token");
  serve->add_option("--recordings", serve_options.recordings, "the folder the page's recordings go to and replay from")
      ->capture_default_str();
  serve->add_option("--web-root", serve_options.web_root, "the page's folder (index.html, js/, css/, node_modules/)")
      ->capture_default_str();
  serve
      ->add_option("--share", serve_options.share,
                   "share the platform with this machine's programs (stewartctl --shared, Python's "
                   "connect(shared=...)) on a loopback HOST:PORT (port 0: any free one), or off")
      ->capture_default_str();

  std::vector<double> check_from;
  double check_time = 2.0;
  auto* check = app.add_subcommand("check", "can the platform go there? The firmware's check of a pose, or of a goto");
  check->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->expected(6)->required();
  check->add_option("--from", check_from, "X Y Z ROLL PITCH YAW: check the goto from here, its whole path")
      ->expected(6);
  check->add_option("--time", check_time, "the goto's seconds")->capture_default_str();
  check->add_flag("--rad", radians, "the angles are in radians");
  std::vector<std::string> frame_sets;
  check->add_option("--set", frame_sets, "NAME=VALUE of a frame's parameter: the poses are in these frames");
  std::string along;
  auto* reach = app.add_subcommand("reach", "how far can it go? From a pose along an axis, to the first limit");
  reach->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->expected(6)->required();
  reach->add_option("--along", along, "[-]x, y, z, roll, pitch or yaw")->required();
  reach->add_flag("--rad", radians, "the angles are in radians");
  reach->add_option("--set", frame_sets,
                    "NAME=VALUE of a frame's parameter: the pose and the axis are in these frames");
  auto* motion = app.add_subcommand("motion", "motion from the world as a trajectory file to stream");
  motion->require_subcommand(1);
  EarthquakeArgs quake;
  auto* earthquake = motion->add_subcommand(
      "earthquake",
      "a ground acceleration record (CSV: t and acceleration columns) fitted to the stroke along an axis");
  earthquake->add_option("file", quake.file, "the record")->required()->check(CLI::ExistingFile);
  earthquake->add_option("--out", quake.out, "the trajectory file to write")->required();
  earthquake->add_option("--axis", quake.axis, "x, y or z")->capture_default_str();
  earthquake->add_option("--units", quake.units, "g or m/s2")->capture_default_str();
  earthquake->add_option("--column", quake.column, "the acceleration column's name (default: the first after t)");
  earthquake->add_option("--series", quake.series, "also write asked and done acceleration to this CSV, to plot");
  SeaArgs sea;
  auto* sea_cmd = motion->add_subcommand("sea", "a ship's heave, roll and pitch in a sea state, scaled to fit");
  sea_cmd->add_option("--out", sea.out, "the trajectory file to write")->required();
  sea_cmd->add_option("--hs", sea.hs_m, "significant wave height, m")->capture_default_str();
  sea_cmd->add_option("--tp", sea.tp_s, "peak period, s")->capture_default_str();
  sea_cmd->add_option("--spectrum", sea.spectrum, "jonswap or pm (Pierson-Moskowitz)")->capture_default_str();
  sea_cmd->add_option("--heading", sea.heading_deg, "the waves' heading, deg: 0 head seas, 90 beam seas")
      ->capture_default_str();
  sea_cmd->add_option("--duration", sea.duration_s, "seconds")->capture_default_str();
  sea_cmd->add_option("--seed", sea.seed, "the waves' phases")->capture_default_str();
  sea_cmd->add_option("--series", sea.series, "also write the ship's motion and the platform's to this CSV, to plot");

  WashoutArgs wash;
  auto* washout = motion->add_subcommand(
      "washout", "vehicle cues (CSV: t,fx,fy,fz m/s^2, wx,wy,wz rad/s) through the classical washout filter");
  washout->add_option("file", wash.file, "the vehicle's record")->required()->check(CLI::ExistingFile);
  washout->add_option("--out", wash.out, "the trajectory file to write")->required();
  washout->add_option("--series", wash.series, "also write the vehicle's cues and the platform's to this CSV, to plot");
  motion::WashoutParams& wp = wash.params;
  for (const motion::WashoutField& f : motion::kWashoutFields) {
    washout->add_option(f.option, wp.*f.value, f.meaning)->capture_default_str();
  }
  LiveArgs live;
  auto* live_cmd = motion->add_subcommand(
      "live", "vehicle cues live over UDP (a datagram a sample, as text) through the washout filter, to the platform");
  live_cmd->add_option("--listen", live.listen, "PORT (on 127.0.0.1) or ADDRESS:PORT to take the cues on")->required();
  live_cmd->add_option("--fields", live.fields, "the datagram's fields: fx fy fz wx wy wz, -NAME, _ to skip")
      ->capture_default_str();
  live_cmd->add_option("--accel-units", live.accel_units, "m/s2 or g")->capture_default_str();
  live_cmd->add_option("--rate-units", live.rate_units, "rad/s or deg/s")->capture_default_str();
  live_cmd->add_option("--scale", live.scale, "of the filter's output asked for (0..1)")->capture_default_str();
  live_cmd->add_option("--seconds", live.seconds, "of cues, then the fade and home (0: until Ctrl-C)")
      ->capture_default_str();
  live_cmd->add_option("--input-timeout", live.input_timeout_s, "s without a datagram: the vehicle taken at rest")
      ->capture_default_str();
  live_cmd->add_option("--series", live.series, "write the cues, the setpoints' and the platform's felt cues, to plot");
  for (const motion::WashoutField& f : motion::kWashoutFields) {
    live_cmd->add_option(f.option, live.params.*f.value, f.meaning)->capture_default_str();
  }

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
    if (*move) return verb_move(o, move_delta, move_tool, move_time, radians);
    if (*controller) return verb_controller(o, controller_name);
    if (*estimator) return verb_estimator(o, estimator_name);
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
    if (*export_) return verb_export(o, export_file, export_csv);
    if (*ping) return verb_ping(o, ping_count);
    if (*check) return verb_check(o, pose, radians, check_from, check_time, frame_sets);
    if (*reach) return verb_reach(o, pose, radians, along, frame_sets);
    if (*earthquake) return verb_motion_earthquake(o, quake);
    if (*sea_cmd) return verb_motion_sea(o, sea);
    if (*washout) return verb_motion_washout(o, wash);
    if (*live_cmd) return verb_motion_live(o, live);
    if (*serve) {
      serve_options.share_named = serve->count("--share") > 0;
      return verb_serve(o, serve_options);
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "stewartctl: %s\n", e.message.c_str());
    return kExitUsage;
  }
  return kExitUsage;
}
