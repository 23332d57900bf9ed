// The real-time twin (`stewart_sim --realtime`): the firmware object on the ODE plant,
// paced to the wall clock at 1 kHz, with its link on a UDP port served as the myRIO's shell
// serves it (bsp/posix/udp.hpp: the same framing, signing, heartbeat and telemetry; replies
// and telemetry only to the peer whose datagram last carried an accepted command, or to a
// fixed peer). It is commanded only over the link, so any host tool can be tested against
// it exactly as against the board. Parameters persist in a file as on the myRIO
// (bsp/posix/param_file.hpp); the key is provisioned locally at start (--key), or, on
// loopback, by provision_key over the link, as over the Zynq's serial cable.
//
// Pacing: absolute deadlines on the monotonic clock, one per millisecond. A wake-up more
// than a period late is a slip: counted, and the deadlines restart from now (no burst of
// catch-up ticks, as on the board). The lateness of every tick is kept in a 1 us histogram.
#pragma once

#include <csignal>
#include <cstdint>
#include <string>

#include "sil/sil_run.hpp"

namespace stewart::sim {

struct TwinConfig {
  std::string bind_host = "127.0.0.1";  // loopback unless another address is named
  std::uint16_t port = 5005;            // 0: any free port (tests)
  std::string peer_host;                // a fixed telemetry peer, like the board's --link-peer
  std::uint16_t peer_port = 0;
  std::string key_file;  // provisions this key at start (bsp/posix/key_file.hpp)
  std::uint8_t key_id = 1;
  std::string params_file;  // the parameter store; empty: kept in memory
  bool insecure = false;
  double duration_s = 0.0;  // 0: until stop
};

struct TwinStats {
  bool ok = false;
  std::string error;
  std::uint16_t port = 0;  // the port it listened on
  std::uint64_t ticks = 0;
  std::uint64_t slips = 0;  // wake-ups more than one period late
  double late_p50_us = 0.0, late_p99_us = 0.0, late_max_us = 0.0;
  std::uint32_t faults = 0;
  std::string final_mode;
  std::uint64_t fw_heap_allocs = 0;
};

// Runs until `stop` is set (SIGINT in stewart_sim) or the duration has passed. `ready` is
// called once, when the port is open, with the port and `ctx`.
TwinStats run_twin(const SilConfig& sim, const TwinConfig& twin, const volatile std::sig_atomic_t& stop,
                   void (*ready)(std::uint16_t port, void* ctx) = nullptr, void* ctx = nullptr);

std::string twin_json(const TwinConfig& c, const TwinStats& s);

}  // namespace stewart::sim
