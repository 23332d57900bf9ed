// NI myRIO-1900 entry point (NI Linux Real-Time).
//   stewart_fw [--imu PATH] [--link-port N] [--link-peer HOST:PORT] [--fpga-lib PATH]
//              [--bitfile PATH] [--params PATH] [--lock PATH] [--insecure]
//                                     the firmware on the board (bsp/myrio/board_loop.hpp)
//   stewart_fw --provision-key FILE [--key-id N] [--params PATH]
//                                     the local provisioning step: the signing key into the
//                                     parameter file (param_file.hpp), then exit
//   stewart_fw --pil HOST:PORT        processor in the loop: the host plant over UDP in place
//                                     of the FPGA and the IMU (bsp/common/pil_shell.hpp); a
//                                     lab mode that accepts unsigned commands
//   stewart_fw --check [--imu PATH] [--fpga-lib PATH] [--bitfile PATH] [--lock PATH]
//              [--log PATH] [--lateness-s N]  the bench check before the first motion (bench_check.hpp)
//   stewart_fw --selftest             the boot self test; exit 0 on pass
// Exit status: 0 after a clean stop or a passed self test, 1 when it could not run, 2 for
// bad arguments.
#include <time.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bench_check.hpp"
#include "board_loop.hpp"
#include "key_file.hpp"
#include "param_file.hpp"
#include "random_salt.hpp"
#include "params/profile.hpp"
#include "pil_shell.hpp"
#include "runtime/firmware.hpp"
#include "runtime/selftest.hpp"
#include "udp.hpp"

namespace {

using namespace stewart;

constexpr const char* kUsage =
    "usage: stewart_fw [--imu PATH] [--link-port N] [--link-peer HOST:PORT] [--fpga-lib PATH] [--bitfile PATH]\n"
    "                  [--params PATH] [--lock PATH] [--insecure]\n"
    "       stewart_fw --provision-key FILE [--key-id N] [--params PATH]\n"
    "       stewart_fw --check [--imu PATH] [--fpga-lib PATH] [--bitfile PATH] [--lock PATH] [--log PATH]\n"
    "                  [--lateness-s N]\n"
    "       stewart_fw --pil HOST:PORT\n"
    "       stewart_fw --selftest\n";
// The PIL host answers within milliseconds; this long without a frame, it has gone.
constexpr int kPilSilence_ms = 30000;

std::uint32_t monotonic_ns(void*) {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ULL +
                                    static_cast<std::uint64_t>(t.tv_nsec));
}

runtime::Firmware g_firmware(params::kDefault, runtime::Clock{monotonic_ns, nullptr, 1000});
volatile std::sig_atomic_t g_pil_stop = 0;

void write_all(int fd, const char* s, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, s, n);
    if (k <= 0) return;
    s += k;
    n -= static_cast<std::size_t>(k);
  }
}

int usage(const char* why) {
  std::fprintf(stderr, "stewart_fw: %s\n%s", why, kUsage);
  return 2;
}

int selftest() {
  char report[256];
  const runtime::BootSelfTest t =
      runtime::run_boot_selftests(params::kDefault, STEWART_PI_TRACE_GOLDEN, report, sizeof report);
  write_all(1, report, t.length);
  return t.pass ? 0 : 1;
}

// The stored parameters into the firmware; false (with the reason printed) only for a file
// that exists but cannot be trusted or read. A missing or corrupt image is the defaults.
bool load_params(const char* path) {
  static std::uint8_t image[runtime::ParamStore::kImageMax];
  std::size_t n = 0;
  const char* error = "";
  const bsp::myrio::ParamFileRead r = bsp::myrio::read_param_file(path, image, sizeof image, n, error);
  if (r == bsp::myrio::ParamFileRead::error) {
    std::fprintf(stderr, "stewart_fw: %s: %s\n", path, error);
    return false;
  }
  const runtime::ImageLoad l = g_firmware.load_params(r == bsp::myrio::ParamFileRead::ok ? image : nullptr, n);
  if (l != runtime::ImageLoad::ok) {
    std::fprintf(stderr, "stewart_fw: %s: %s, running on the defaults\n", path, runtime::to_string(l));
  }
  return true;
}

int provision(const char* key_path, std::uint8_t key_id, const char* params_path) {
  std::uint8_t key[protocol::kKeySize];
  const char* error = "";
  if (!bsp::read_key_file(key_path, key, error)) {
    std::fprintf(stderr, "stewart_fw: --provision-key %s: %s\n", key_path, error);
    return 1;
  }
  std::uint64_t salt = 0;
  if (!bsp::random_salt(salt, error)) {
    std::fprintf(stderr, "stewart_fw: --provision-key: %s\n", error);
    return 1;
  }
  if (!load_params(params_path)) return 1;
  g_firmware.provision_key(key_id, key, salt);
  std::size_t n = 0;
  const std::uint8_t* image = g_firmware.save_request(n);
  if (image == nullptr || !bsp::myrio::write_param_file(params_path, image, n, error)) {
    std::fprintf(stderr, "stewart_fw: %s: %s\n", params_path, image == nullptr ? "no image to write" : error);
    return 1;
  }
  std::fprintf(stderr, "stewart_fw: key %u provisioned into %s\n", static_cast<unsigned>(key_id), params_path);
  return 0;
}

int run_pil(const char* host, std::uint16_t port) {
  bsp::myrio::UdpPort udp;
  const char* error = "";
  if (!udp.connect(host, port, error)) {
    std::fprintf(stderr, "stewart_fw: --pil: %s\n", error);
    return 1;
  }
  std::signal(SIGINT, [](int) { g_pil_stop = 1; });
  std::signal(SIGTERM, [](int) { g_pil_stop = 1; });
  g_firmware.set_insecure(true);
  bsp::PilShell<bsp::myrio::UdpPort> shell(g_firmware, udp);
  shell.announce();
  std::uint8_t buf[bsp::myrio::UdpPort::kMaxDatagram * 2];
  while (g_pil_stop == 0) {
    const long n = udp.receive(buf, sizeof buf, kPilSilence_ms);
    if (n < 0) {
      std::fprintf(stderr, "stewart_fw: --pil: the UDP socket failed\n");
      return 1;
    }
    if (n == 0) {
      std::fprintf(stderr, "stewart_fw: --pil: nothing from the host for %d s, stopping\n", kPilSilence_ms / 1000);
      return 1;
    }
    shell.take(buf, static_cast<std::size_t>(n));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bsp::myrio::BoardOptions o;
  static char peer_host[256];
  static char pil_host[256];
  bool pil = false;
  bool insecure = false;
  bool check = false;
  bool check_only_option = false;  // --log or --lateness-s, which mean nothing without --check
  bsp::myrio::CheckOptions check_options;
  std::uint16_t pil_port = 0;
  const char* key_path = nullptr;
  unsigned key_id = 1;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--selftest") == 0) {
      if (argc != 2) return usage("--selftest takes no other option");
      return selftest();
    }
    if (std::strcmp(a, "--help") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (std::strcmp(a, "--insecure") == 0) {
      insecure = true;
      continue;
    }
    if (std::strcmp(a, "--check") == 0) {
      check = true;
      continue;
    }
    if (i + 1 >= argc) return usage("an option needs a value");
    const char* v = argv[++i];
    if (std::strcmp(a, "--imu") == 0) {
      o.imu_path = v;
    } else if (std::strcmp(a, "--fpga-lib") == 0) {
      o.fpga_library = v;
    } else if (std::strcmp(a, "--bitfile") == 0) {
      o.bitfile = v;
    } else if (std::strcmp(a, "--link-port") == 0) {
      if (!bsp::myrio::parse_port(v, o.link_port)) return usage("--link-port wants 1-65535");
    } else if (std::strcmp(a, "--link-peer") == 0) {
      if (!bsp::myrio::parse_host_port(v, peer_host, sizeof peer_host, o.peer_port)) {
        return usage("--link-peer wants HOST:PORT");
      }
      o.peer_host = peer_host;
    } else if (std::strcmp(a, "--lock") == 0) {
      o.lock_path = v;
    } else if (std::strcmp(a, "--log") == 0) {
      check_options.log_path = v;
      check_only_option = true;
    } else if (std::strcmp(a, "--lateness-s") == 0) {
      char* end = nullptr;
      const long s = std::strtol(v, &end, 10);
      if (end == v || *end != '\0' || s < 1 || s > 60) return usage("--lateness-s wants 1-60");
      check_options.lateness_s = static_cast<int>(s);
      check_only_option = true;
    } else if (std::strcmp(a, "--params") == 0) {
      o.param_path = v;
    } else if (std::strcmp(a, "--provision-key") == 0) {
      key_path = v;
    } else if (std::strcmp(a, "--key-id") == 0) {
      char* end = nullptr;
      const unsigned long id = std::strtoul(v, &end, 10);
      if (end == v || *end != '\0' || id > 255) return usage("--key-id wants 0-255");
      key_id = static_cast<unsigned>(id);
    } else if (std::strcmp(a, "--pil") == 0) {
      if (!bsp::myrio::parse_host_port(v, pil_host, sizeof pil_host, pil_port)) return usage("--pil wants HOST:PORT");
      pil = true;
    } else {
      return usage("unknown option");
    }
  }
  if (check) {
    if (pil || key_path != nullptr || insecure)
      return usage("--check takes only --imu, --fpga-lib, --bitfile, --lock, --log, --lateness-s");
    check_options.fpga_library = o.fpga_library;
    check_options.bitfile = o.bitfile;
    check_options.imu_path = o.imu_path;
    check_options.lock_path = o.lock_path;
    return bsp::myrio::run_check(check_options, g_firmware);
  }
  if (check_only_option) {
    return usage("--log and --lateness-s belong to --check");
  }
  const char* params_path = o.param_path != nullptr ? o.param_path : bsp::myrio::kDefaultParamPath;
  if (key_path != nullptr) return provision(key_path, static_cast<std::uint8_t>(key_id), params_path);
  if (pil) return run_pil(pil_host, pil_port);
  if (!load_params(params_path)) return 1;
  g_firmware.set_insecure(insecure);
  // Over UDP the telemetry's peer is whoever last sent an accepted command; a refusal for
  // another boot's session goes back to its own sender (after a restart there is no peer).
  g_firmware.set_sender_answers(true);
  if (insecure) {
    std::fprintf(stderr, "stewart_fw: --insecure: unsigned commands are accepted (a lab setting; telemetry says so)\n");
  } else if (!g_firmware.has_key()) {
    std::fprintf(stderr,
                 "stewart_fw: no signing key in %s: every command is refused until one is provisioned "
                 "(stewart_fw --provision-key FILE)\n",
                 params_path);
  }
  return bsp::myrio::run_board(o, g_firmware);
}
