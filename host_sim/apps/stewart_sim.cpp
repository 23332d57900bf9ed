// stewart_sim: the firmware in closed loop with the ODE plant (software in the loop).
//
//   stewart_sim [--scenario step|sine|sine-paper|hold | --trajectory FILE.csv]
//               [--duration S] [--seed N] [--controller fl-lqr|kinematic]
//               [--profile paper|default] [--payload-mass KG --payload-offset X,Y,Z]
//               [--faults SPEC] [--ideal LIST] [--pot-error off|on|CODES,FRACTION] [--calibrate]
//               [--pil IMAGE.elf] [--out DIR] [--quiet]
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
// --pil runs the cross-compiled zynq-pil image in QEMU instead of the firmware object
// (processor in the loop, host_sim/pil/qemu_target.hpp); its summary adds the firmware's
// own instruction counts, fast_tick_insns_max and slow_step_insns_max.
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
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/cli.hpp"
#include "sil/fault_spec.hpp"
#include "sil/ideal_spec.hpp"
#include "sil/realtime_twin.hpp"
#include "sil/sil_run.hpp"
#include "udp.hpp"

namespace {

using namespace stewart;

// --pot-error on: the realistic spread of an uncalibrated pot (hardware.md's 5 V
// divider with end resistances that vary from part to part).
constexpr double kPotErrorOnCodes = 150.0;
constexpr double kPotErrorOnSpan = 0.04;

constexpr const char* kUsage =
    "usage: stewart_sim [--scenario step|sine|sine-paper|hold | --trajectory FILE.csv]\n"
    "                   [--duration S] [--seed N] [--controller fl-lqr|kinematic]\n"
    "                   [--profile paper|default] [--payload-mass KG --payload-offset X,Y,Z]\n"
    "                   [--faults SPEC] [--ideal LIST] [--pot-error off|on|CODES,FRACTION]\n"
    "                   [--calibrate] [--pil IMAGE.elf] [--out DIR] [--quiet]\n"
    "       stewart_sim --realtime [--link udp:HOST:PORT] [--link-peer HOST:PORT] [--key FILE]\n"
    "                   [--key-id N] [--params FILE] [--insecure] [--duration S] [--seed N]\n"
    "                   [--profile P] [--payload-mass KG --payload-offset X,Y,Z] [--faults SPEC]\n"
    "                   [--ideal LIST] [--pot-error off|on|CODES,FRACTION]\n"
    "  --ideal LIST  switch off simulated imperfections (comma-separated): adc_noise,\n"
    "                gyro_noise, gyro_bias, euler_noise, euler_bias, backlash\n";

int fail(const std::string& msg) {
  std::fprintf(stderr, "stewart_sim: %s\n%s", msg.c_str(), kUsage);
  return 2;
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
  const sim::TwinStats s = sim::run_twin(c, t, g_stop, [](std::uint16_t port, void* ctx) {
    const auto* tc = static_cast<const sim::TwinConfig*>(ctx);
    std::fprintf(stderr, "stewart_sim: real-time twin on udp:%s:%u%s; SIGINT stops\n", tc->bind_host.c_str(),
                 static_cast<unsigned>(port), tc->insecure ? " (insecure: unsigned commands accepted)" : "");
  }, const_cast<sim::TwinConfig*>(&t));
  if (!s.ok) std::fprintf(stderr, "stewart_sim: %s\n", s.error.c_str());
  std::printf("%s\n", sim::twin_json(t, s).c_str());
  return s.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  sim::SilConfig c;
  sim::TwinConfig twin;
  bool realtime = false;
  std::string twin_only;   // the first twin option given (an error without --realtime)
  std::string sil_only;    // the first option the twin does not take
  bool quiet = false;
  bool have_mass = false, have_offset = false;
  bool pot_error_given = false;
  std::vector<std::string> a(argv + 1, argv + argc);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& opt = a[i];
    const bool has_value = i + 1 < a.size();
    const std::string value = has_value ? a[i + 1] : "";
    double v = 0;
    if (opt == "--quiet") {
      quiet = true;
      continue;
    }
    if (opt == "--realtime") {
      realtime = true;
      continue;
    }
    if (opt == "--calibrate") {
      c.calibrate = true;
      if (sil_only.empty()) sil_only = opt;
      continue;
    }
    if (opt == "--insecure") {
      twin.insecure = true;
      if (twin_only.empty()) twin_only = opt;
      continue;
    }
    if (opt == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!has_value) return fail(opt + " needs a value");
    ++i;
    if (opt == "--link" || opt == "--link-peer" || opt == "--key" || opt == "--key-id" || opt == "--params") {
      if (twin_only.empty()) twin_only = opt;
    }
    if ((opt == "--scenario" || opt == "--trajectory" || opt == "--controller" || opt == "--pil" || opt == "--out") &&
        sil_only.empty()) {
      sil_only = opt;
    }
    if (opt == "--link") {
      // udp:HOST:PORT; port 0 takes any free one (the JSON at the end names it).
      char host[256];
      const bool any_port = value.size() > 6 && value.compare(value.size() - 2, 2, ":0") == 0;
      const std::string spec = any_port ? value.substr(4, value.size() - 6) + ":1" : value.substr(4);
      if (value.rfind("udp:", 0) != 0 || !bsp::myrio::parse_host_port(spec.c_str(), host, sizeof host, twin.port)) {
        return fail("--link wants udp:HOST:PORT, got '" + value + "'");
      }
      if (any_port) twin.port = 0;
      twin.bind_host = host;
    } else if (opt == "--link-peer") {
      char host[256];
      if (!bsp::myrio::parse_host_port(value.c_str(), host, sizeof host, twin.peer_port)) {
        return fail("--link-peer wants HOST:PORT, got '" + value + "'");
      }
      twin.peer_host = host;
    } else if (opt == "--key") {
      twin.key_file = value;
    } else if (opt == "--key-id") {
      if (!apps::parse_number(value, v) || v < 0 || v > 255 || v != std::floor(v)) return fail("--key-id wants 0-255");
      twin.key_id = static_cast<std::uint8_t>(v);
    } else if (opt == "--params") {
      twin.params_file = value;
    } else if (opt == "--scenario") {
      if (!control::parse_scenario(value.c_str(), c.scenario) || c.scenario == control::Scenario::stream) {
        return fail("unknown scenario '" + value + "' (step, sine, sine-paper, hold)");
      }
    } else if (opt == "--trajectory") {
      c.trajectory_file = value;
    } else if (opt == "--duration") {
      if (!apps::parse_number(value, v) || v <= 0) return fail("--duration wants positive seconds, got '" + value + "'");
      c.duration_s = v;
    } else if (opt == "--seed") {
      if (!apps::parse_number(value, v) || v < 0 || v != std::floor(v)) return fail("--seed wants a non-negative integer");
      c.seed = static_cast<std::uint64_t>(v);
    } else if (opt == "--controller") {
      if (value != "fl-lqr" && value != "kinematic") return fail("--controller is fl-lqr or kinematic");
      c.kinematic = value == "kinematic";
    } else if (opt == "--profile") {
      c.profile = params::find_profile(value.c_str());
      if (c.profile == nullptr) return fail("unknown profile '" + value + "' (paper or default)");
    } else if (opt == "--payload-mass") {
      if (!apps::parse_number(value, v) || v < 0 || v > 5) return fail("--payload-mass wants 0..5 kg");
      c.payload.mass_kg = v;
      have_mass = true;
    } else if (opt == "--payload-offset") {
      double xyz[3];
      std::size_t start = 0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t comma = value.find(',', start);
        if ((k < 2) != (comma != std::string::npos) ||
            !apps::parse_number(value.substr(start, comma == std::string::npos ? std::string::npos : comma - start), xyz[k]) ||
            std::fabs(xyz[k]) > 0.5) {
          return fail("--payload-offset wants X,Y,Z in metres (|each| <= 0.5), got '" + value + "'");
        }
        start = comma + 1;
      }
      c.payload.offset_m = model::Vec3(xyz[0], xyz[1], xyz[2]);
      have_offset = true;
    } else if (opt == "--faults") {
      std::string err;
      if (!sim::parse_fault_spec(value, c.faults, err)) return fail(err);
    } else if (opt == "--pot-error") {
      // CODES,FRACTION: the largest offset of a pot's retracted code and the largest error of
      // its span, each drawn per leg from the seed; off is 0,0, on is kPotErrorOn.
      pot_error_given = true;
      const std::size_t comma = value.find(',');
      double codes = 0, fraction = 0;
      if (value == "off" || value == "on") {
        c.sensors.pot_offset_max_codes = value == "on" ? kPotErrorOnCodes : 0.0;
        c.sensors.pot_span_error_max = value == "on" ? kPotErrorOnSpan : 0.0;
        continue;
      }
      if (comma == std::string::npos || !apps::parse_number(value.substr(0, comma), codes) ||
          !apps::parse_number(value.substr(comma + 1), fraction) || codes < 0 || codes > 150 || fraction < 0 ||
          fraction > 0.2) {
        return fail("--pot-error wants off, on or CODES,FRACTION (0-150 codes, 0-0.2 of the span), got '" + value + "'");
      }
      c.sensors.pot_offset_max_codes = codes;
      c.sensors.pot_span_error_max = fraction;
    } else if (opt == "--ideal") {
      std::string err;
      if (!c.ideal.empty()) return fail("--ideal given twice");
      if (!sim::apply_ideal_spec(value, c.sensors, c.plant, err)) return fail(err);
      c.ideal = value;
    } else if (opt == "--pil") {
      c.pil_image = value;
    } else if (opt == "--out") {
      c.out_dir = value;
    } else {
      return fail("unknown option '" + opt + "'");
    }
  }
  if (have_offset && !have_mass) return fail("--payload-offset needs --payload-mass");
  if (!realtime && !twin_only.empty()) return fail(twin_only + " is an option of --realtime");
  if (realtime) {
    if (!sil_only.empty()) return fail("--realtime is commanded over its link: " + sil_only + " does not apply");
    twin.duration_s = c.duration_s;
    if (!pot_error_given) {
      c.sensors.pot_offset_max_codes = kPotErrorOnCodes;
      c.sensors.pot_span_error_max = kPotErrorOnSpan;
    }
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
