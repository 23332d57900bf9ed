// stewart_sim: the firmware in closed loop with the ODE plant (software in the loop).
//
//   stewart_sim [--scenario step|sine|sine-paper|hold|random | --trajectory FILE.csv]
//               [--trajectory-out FILE.csv]
//               [--duration S] [--seed N] [--controller NAME] [--estimator NAME]
//               [--profile paper|default] [--payload-mass KG --payload-offset X,Y,Z]
//               [--faults SPEC] [--ideal LIST] [--pot-error off|on|CODES,FRACTION] [--calibrate]
//               [--noise-scale K] [--backlash M] [--friction N] [--plant fast|reference]
//               [--pil IMAGE.elf | --fastloop cpu|rtl] [--out DIR] [--quiet]
//   stewart_sim --realtime [--link udp:HOST:PORT] [--link-peer HOST:PORT] [--key FILE]
//               [--key-id N] [--params FILE] [--insecure] [--duration S] [--seed N]
//               [--profile ...] [--payload-mass ...] [--faults SPEC] [--ideal LIST]
//
// --realtime is the real-time twin (sil/realtime_twin.hpp): paced to the wall clock,
// commanded only over UDP (default udp:127.0.0.1:5005), until SIGINT or --duration; the
// fault times are then wall-clock seconds from its start. It prints its tick lateness and
// slips as JSON at the end.
//
// --pot-error gives each pot an offset and a span error the firmware does not know, drawn per
// leg from the seed (on: up to 150 codes and 4 % of the span; off in a batch run, on in the
// twin, which stands for a platform that has not been calibrated yet). --calibrate sends the
// calibrate command once the firmware is in IDLE, and runs the scenario with what it found;
// the summary then has the found and the true codes.
//
// --noise-scale multiplies every sensor's noise and bias bound of docs/hardware.md (2: twice the
// datasheet's figures); --backlash sets the gear train's free play (docs/hardware.md: 0.3 mm);
// --friction adds Coulomb friction in each actuator beyond the datasheet's line (plant/
// plant_params.hpp). Campaigns (tools/campaign) spread the platform with these.
// --scenario random streams a smooth trajectory in all six axes drawn from the seed
// (scenarios/streamed_scenarios.hpp), as a user's own trajectory file is streamed; 20 s unless
// --duration says otherwise. --trajectory-out writes it as a file (stewartctl stream takes it).
// --plant reference runs the reference plant (two bodies per leg, every step solved; the
// simulator's own is the same dynamics 3-4 times faster, plant/ode_plant.hpp).
//
// --pil runs the cross-compiled zynq-pil image in QEMU instead of the firmware object
// (processor in the loop, host_sim/pil/qemu_target.hpp); its summary adds the firmware's
// own instruction counts, fast_tick_insns_max and slow_step_insns_max.
//
// --fastloop rtl steps the fabric fast loop's RTL (bsp/zynq/pl/pl_fastloop.v, Verilated) in
// place of the C++ fast step, in the same tick: the same inputs give the same bits, so a run
// gives the C++ run's figures exactly (host.sil_fastloop_rtl checks e_t_final).
//
// Writes DIR/run.csv, DIR/run.mcap (the link, record/link_recorder.hpp) and DIR/summary.json
// when --out is given; the last line on stdout is
// the summary JSON. Exit 0 when the run completed, 1 when it did not (the summary says
// why), 2 for bad arguments. The fault spec is documented in host_sim/sil/fault_spec.hpp,
// the --ideal list (imperfections switched off, for error budgets) in sil/ideal_spec.hpp.
#include <sys/stat.h>
#include <csignal>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/cli_conventions.hpp"
#include "cli/param_assignment.hpp"
#include "cli/parse_number.hpp"
#include "link/telemetry_view.hpp"
#include "runtime/command_check.hpp"
#include "scenarios/streamed_scenarios.hpp"
#include "sil/fault_spec.hpp"
#include "sil/ideal_spec.hpp"
#include "sil/realtime_twin.hpp"
#include "sil/platform_options.hpp"
#include "sil/sil_run.hpp"
#include "udp.hpp"

namespace {

using namespace stewart;

// --pot-error on: the realistic spread of an uncalibrated pot (docs/hardware.md's 5 V
// divider with end resistances that vary from part to part).
constexpr double kPotErrorOnCodes = 150.0;
constexpr double kPotErrorOnSpan = 0.04;

int fail(const std::string& msg) {
  std::fprintf(stderr, "stewart_sim: %s\n(stewart_sim --help lists the options)\n", msg.c_str());
  return apps::kExitUsage;
}

// "A,B,..." with exactly n finite numbers.
bool parse_numbers(const std::string& text, int n, double* out) {
  std::size_t start = 0;
  for (int k = 0; k < n; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((k < n - 1) != (comma != std::string::npos) ||
        !apps::parse_number(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start),
                            out[k]) ||
        !std::isfinite(out[k])) {
      return false;
    }
    start = comma + 1;
  }
  return true;
}

bool make_dir(const std::string& dir) {
  std::string path;
  for (std::size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!path.empty() && mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) return false;
    }
    if (i < dir.size()) path += dir[i];
  }
  return true;
}

volatile std::sig_atomic_t g_stop = 0;

int run_realtime(const sim::SilConfig& c, const sim::TwinConfig& t) {
  if (c.sensors.pot_offset_max_codes > 0.0 || c.sensors.pot_span_error_max > 0.0) {
    std::fprintf(stderr,
                 "stewart_sim: the twin's pots are off the nominal calibration by up to %.0f codes and %.0f %% of "
                 "their span (--pot-error off removes it): calibrate first\n",
                 c.sensors.pot_offset_max_codes, 100.0 * c.sensors.pot_span_error_max);
  }
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  const sim::TwinStats s = sim::run_twin(
      c, t, g_stop,
      [](std::uint16_t port, void* ctx) {
        const auto* tc = static_cast<const sim::TwinConfig*>(ctx);
        std::fprintf(stderr, "stewart_sim: real-time twin on udp:%s:%u%s; SIGINT stops\n", tc->bind_host.c_str(),
                     static_cast<unsigned>(port), tc->insecure ? " (insecure: unsigned commands accepted)" : "");
      },
      const_cast<sim::TwinConfig*>(&t));
  if (!s.ok) std::fprintf(stderr, "stewart_sim: %s\n", s.error.c_str());
  std::printf("%s\n", sim::twin_json(t, s).c_str());
  return s.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  sim::SilConfig c;
  sim::TwinConfig twin;
  bool realtime = false, quiet = false, insecure = false, calibrate = false;
  std::string scenario, trajectory, trajectory_out, controller = "fl-lqr", estimator = "ekf", profile = "default",
                                                    payload_offset, start_pose, faults, pot_error, ideal, pil, out,
                                                    link, link_peer, key, params, fastloop = "cpu", plant = "fast";
  double duration = 0.0, payload_mass = -1.0, noise_scale = 1.0, backlash = -1.0, friction = 0.0;
  long long seed = 1, key_id = 1;
  CLI::App app{
      "stewart_sim: the firmware in closed loop with the ODE plant (software in the loop), or the "
      "real-time twin (--realtime) commanded over UDP"};
  app.add_option("--scenario", scenario,
                 "step, sine, sine-paper, hold, random (a smooth trajectory from the seed), or multisine (the "
                 "frequency response's excitation, tools/frf.py)");
  app.add_option("--trajectory", trajectory, "stream this trajectory file (t,x,y,z,roll,pitch,yaw)");
  app.add_option("--trajectory-out", trajectory_out,
                 "--scenario random or multisine: also write its trajectory to this file");
  app.add_option("--duration", duration, "seconds (default: the scenario's own length)");
  app.add_option("--seed", seed, "the run's seed")->capture_default_str();
  const std::string controllers = station::controller_names();
  app.add_option("--controller", controller, controllers)->capture_default_str();
  app.add_option("--estimator", estimator, station::estimator_names())->capture_default_str();
  app.add_option("--profile", profile, "paper or default")->capture_default_str();
  std::vector<std::string> sets;
  app.add_option("--set", sets,
                 "NAME=VALUE: set this parameter in IDLE before arming (repeatable; docs/parameters.md)");
  app.add_option("--payload-mass", payload_mass, "a payload, 0..5 kg");
  app.add_option("--payload-offset", payload_offset, "its centre of mass X,Y,Z in m (|each| <= 0.5)");
  app.add_option("--faults", faults, "injected faults (host_sim/sil/fault_spec.hpp)");
  app.add_option("--ideal", ideal,
                 "switch off simulated imperfections (comma-separated): adc_noise, gyro_noise, gyro_bias, "
                 "euler_noise, euler_bias, backlash");
  app.add_option("--pot-error", pot_error, "off, on, or CODES,FRACTION (0-150 codes, 0-0.2 of the span)");
  app.add_option("--noise-scale", noise_scale, "multiply the sensors' noise and bias bounds, 0..10")
      ->capture_default_str();
  app.add_option("--backlash", backlash, "the gear train's free play, 0..0.005 m (default 0.0003)");
  app.add_option("--friction", friction, "extra Coulomb friction per actuator, 0..100 N")->capture_default_str();
  app.add_option("--plant", plant, "fast, or reference: two bodies per leg, every step solved")->capture_default_str();
  app.add_flag("--calibrate", calibrate, "calibrate first, then run the scenario with what was found");
  app.add_option("--start-pose", start_pose, "start the plant at X,Y,Z,ROLL,PITCH,YAW (m, rad) instead of home");
  app.add_option("--pil", pil, "run this zynq-pil image in QEMU instead of the firmware object");
  app.add_option("--fastloop", fastloop, "cpu, or rtl: the fabric fast loop's Verilated RTL")->capture_default_str();
  app.add_option("--out", out, "write run.csv, run.mcap and summary.json here");
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_flag("--realtime", realtime, "the real-time twin: paced to the wall clock, commanded over UDP");
  app.add_option("--link", link, "--realtime: udp:HOST:PORT to listen on (port 0: any free one)");
  app.add_option("--link-peer", link_peer, "--realtime: send telemetry to this HOST:PORT only");
  app.add_option("--key", key, "--realtime: provision this key file at start");
  app.add_option("--key-id", key_id, "--realtime: its id, 0-255")->capture_default_str();
  app.add_option("--params", params, "--realtime: keep the parameters in this file");
  app.add_flag("--insecure", insecure, "--realtime: accept unsigned commands");
  const int rc = apps::parse_command_line(app, argc, argv, "stewart_sim");
  if (rc >= 0) return rc;

  // The first option given of each kind, for the errors below.
  std::string twin_only, sil_only;
  for (const char* o : {"--link", "--link-peer", "--key", "--key-id", "--params", "--insecure"}) {
    if (twin_only.empty() && app.count(o) > 0) twin_only = o;
  }
  for (const char* o : {"--scenario", "--trajectory", "--trajectory-out", "--controller", "--estimator", "--pil",
                        "--out", "--calibrate", "--start-pose", "--fastloop", "--set"}) {
    if (sil_only.empty() && app.count(o) > 0) sil_only = o;
  }
  twin.insecure = insecure;
  c.calibrate = calibrate;
  if (!link.empty()) {
    // udp:HOST:PORT; port 0 takes any free one (the JSON at the end names it).
    char host[256];
    const bool any_port = link.size() > 6 && link.compare(link.size() - 2, 2, ":0") == 0;
    const std::string spec = any_port ? link.substr(4, link.size() - 6) + ":1" : link.substr(4);
    if (link.rfind("udp:", 0) != 0 || !bsp::myrio::parse_host_port(spec.c_str(), host, sizeof host, twin.port)) {
      return fail("--link wants udp:HOST:PORT, got '" + link + "'");
    }
    if (any_port) twin.port = 0;
    twin.bind_host = host;
  }
  if (!link_peer.empty()) {
    char host[256];
    if (!bsp::myrio::parse_host_port(link_peer.c_str(), host, sizeof host, twin.peer_port)) {
      return fail("--link-peer wants HOST:PORT, got '" + link_peer + "'");
    }
    twin.peer_host = host;
  }
  twin.key_file = key;
  if (key_id < 0 || key_id > 255) return fail("--key-id wants 0-255");
  twin.key_id = static_cast<std::uint8_t>(key_id);
  twin.params_file = params;
  const bool multisine = scenario == "multisine";
  const bool random = scenario == "random" || multisine;
  if (!scenario.empty() && !random &&
      (!control::parse_scenario(scenario.c_str(), c.scenario) || c.scenario == control::Scenario::stream)) {
    return fail("unknown scenario '" + scenario + "' (step, sine, sine-paper, hold, random, multisine)");
  }
  if (random && !trajectory.empty()) return fail("--scenario " + scenario + " and --trajectory: one or the other");
  if (!trajectory_out.empty() && !random) return fail("--trajectory-out wants --scenario random or multisine");
  c.trajectory_file = trajectory;
  if (app.count("--duration") > 0) {
    if (!(duration > 0.0) || !std::isfinite(duration)) return fail("--duration wants positive seconds");
    c.duration_s = duration;
  }
  if (seed < 0) return fail("--seed wants a non-negative integer");
  c.seed = static_cast<std::uint64_t>(seed);
  if (!control::parse_controller(controller.c_str(), c.controller)) {
    return fail("unknown controller '" + controller + "' (" + station::controller_names() + ")");
  }
  if (!estimation::parse_estimator(estimator.c_str(), c.estimator)) {
    return fail("unknown estimator '" + estimator + "' (" + station::estimator_names() + ")");
  }
  c.profile = params::find_profile(profile.c_str());
  if (c.profile == nullptr) return fail("unknown profile '" + profile + "' (paper or default)");
  {
    // Judged as the firmware's store judges them in IDLE, together.
    runtime::ParamStore store(*c.profile);
    for (const std::string& set : sets) {
      apps::ParamAssignment a;
      std::string err;
      if (!apps::assign_param(store, set, a, err)) return fail(err);
      c.param_sets.push_back({a.id, a.name, a.value});
    }
  }
  if (random) {
    scenarios::RandomTrajectory rt;
    if (multisine) {
      // --duration in whole periods, at least two (the first fades in).
      scenarios::MultisineSpec spec;
      if (c.duration_s > 0.0) spec.periods = std::max(2, static_cast<int>(std::lround(c.duration_s / spec.period_s)));
      rt = scenarios::multisine_trajectory(*c.profile, spec);
      c.duration_s = spec.period_s * spec.periods;
    } else {
      scenarios::RandomTrajectorySpec spec;
      if (c.duration_s > 0.0) spec.duration_s = c.duration_s;
      rt = scenarios::random_trajectory(*c.profile, c.seed, spec);
    }
    if (rt.csv.empty()) return fail("--scenario " + scenario + ": no trajectory for this duration");
    c.trajectory_text = rt.csv;
    c.trajectory_name = scenario;
    if (!trajectory_out.empty()) {
      std::FILE* f = std::fopen(trajectory_out.c_str(), "w");
      if (f == nullptr || std::fputs(rt.csv.c_str(), f) < 0 || std::fclose(f) != 0) {
        return fail("--trajectory-out: cannot write " + trajectory_out);
      }
    }
  }
  // The platform's numbers, judged and applied by sil/platform_options.hpp below.
  sim::PlatformOptions platform;
  const bool have_mass = app.count("--payload-mass") > 0;
  const bool have_offset = app.count("--payload-offset") > 0;
  if (have_mass) platform.payload_mass_kg = payload_mass;
  if (have_offset) {
    double xyz[3];
    if (!parse_numbers(payload_offset, 3, xyz)) {
      return fail("--payload-offset wants X,Y,Z in metres (|each| <= 0.5), got '" + payload_offset + "'");
    }
    platform.payload_offset_m = model::Vec3(xyz[0], xyz[1], xyz[2]);
  }
  if (app.count("--start-pose") > 0) {
    double q[6];
    if (!parse_numbers(start_pose, 6, q)) {
      return fail("--start-pose wants X,Y,Z,ROLL,PITCH,YAW in metres and radians, got '" + start_pose + "'");
    }
    model::Vec6 pose;
    for (int i = 0; i < 6; ++i) pose(i) = q[i];
    if (runtime::check_pose(runtime::make_command_limits(*c.profile), pose) != protocol::NackReason::none) {
      return fail("--start-pose " + start_pose + " is outside the workspace (a leg beyond its soft limits)");
    }
    c.has_start_pose = true;
    c.start_pose = pose;
  }
  if (!faults.empty()) {
    std::string err;
    if (!sim::parse_fault_spec(faults, c.faults, err)) return fail(err);
  }
  const bool pot_error_given = app.count("--pot-error") > 0;
  if (pot_error_given) {
    // CODES,FRACTION: the largest offset of a pot's retracted code and the largest error of
    // its span, each drawn per leg from the seed; off is 0,0, on is kPotErrorOn.
    const std::size_t comma = pot_error.find(',');
    if (pot_error == "off" || pot_error == "on") {
      platform.pot_offset_codes = pot_error == "on" ? kPotErrorOnCodes : 0.0;
      platform.pot_span_error = pot_error == "on" ? kPotErrorOnSpan : 0.0;
    } else if (comma == std::string::npos ||
               !apps::parse_number(pot_error.substr(0, comma), platform.pot_offset_codes) ||
               !apps::parse_number(pot_error.substr(comma + 1), platform.pot_span_error)) {
      return fail("--pot-error wants off, on or CODES,FRACTION (0-150 codes, 0-0.2 of the span), got '" + pot_error +
                  "'");
    }
  } else if (realtime) {
    // The twin stands for a platform that has not been calibrated yet.
    platform.pot_offset_codes = kPotErrorOnCodes;
    platform.pot_span_error = kPotErrorOnSpan;
  }
  platform.noise_scale = noise_scale;
  if (app.count("--backlash") > 0) platform.backlash_m = backlash;
  platform.friction_n = friction;
  if (plant != "fast" && plant != "reference") return fail("--plant: fast or reference, not '" + plant + "'");
  if (plant == "reference") c.plant = sim::reference_plant(c.plant);
  {
    // Before --ideal, which switches imperfections off whatever these say.
    std::string err;
    if (!sim::apply_platform(platform, c, err)) return fail(err);
  }
  if (!ideal.empty()) {
    std::string err;
    if (!sim::apply_ideal_spec(ideal, c.sensors, c.plant, err)) return fail(err);
    c.ideal = ideal;
  }
  c.pil_image = pil;
  if (fastloop != "cpu" && fastloop != "rtl") return fail("--fastloop: cpu or rtl, not '" + fastloop + "'");
  c.rtl_fast_loop = fastloop == "rtl";
  if (c.rtl_fast_loop && !c.pil_image.empty()) {
    return fail("--fastloop rtl steps the RTL in the firmware object: it does not combine with --pil");
  }
  c.out_dir = out;
  if (!realtime && !twin_only.empty()) return fail(twin_only + " is an option of --realtime");
  if (realtime) {
    if (!sil_only.empty()) return fail("--realtime is commanded over its link: " + sil_only + " does not apply");
    twin.duration_s = c.duration_s;
    return run_realtime(c, twin);
  }
  if (!c.pil_image.empty()) {
    for (const sim::FaultEvent& e : c.faults) {
      if (e.kind == sim::FaultKind::slow_overrun) return fail("--pil: a PIL target cannot inject slow_overrun");
    }
  }
  if (!c.out_dir.empty() && !make_dir(c.out_dir)) return fail("cannot create '" + c.out_dir + "'");
  c.progress = !quiet && isatty(STDERR_FILENO) != 0;

  const sim::SilResult r = sim::run_sil(c);
  const std::string summary = sim::summary_json(c, r);
  if (!c.out_dir.empty()) {
    std::FILE* f = std::fopen((c.out_dir + "/summary.json").c_str(), "w");
    if (f == nullptr) return fail("cannot write " + c.out_dir + "/summary.json");
    std::fprintf(f, "%s\n", summary.c_str());
    std::fclose(f);
  }
  if (!r.ok) std::fprintf(stderr, "stewart_sim: %s\n", r.error.c_str());
  std::printf("%s\n", summary.c_str());
  return r.ok ? 0 : 1;
}
