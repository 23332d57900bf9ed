// The firmware on the myRIO in real time (NI Linux Real-Time):
//   tick thread   SCHED_FIFO, absolute clock_nanosleep deadlines at 1 kHz: pots in,
//                 on_tick, duties out. A wake-up a whole period late counts an overrun
//                 and restarts the deadlines from now (no burst of catch-up ticks).
//   background    SCHED_FIFO at a lower priority: IMU and link bytes in, the slow step
//                 when due, link bytes out, the LEDs.
//   writer        an ordinary thread that writes a param_save's image (param_file.hpp):
//                 an fsync on flash can take longer than a slow period, so the background
//                 only hands the image over and later answers with the result.
// Telemetry goes only to the peer whose datagram last carried an accepted command, or to
// --link-peer.
// mlockall first, so no page fault stalls either. SIGINT or SIGTERM stops both threads and
// takes the drives off before the FPGA session closes.
#pragma once

#include <cstdint>

#include "runtime/firmware.hpp"

namespace stewart::bsp::myrio {

struct BoardOptions {
  const char* imu_path = "/dev/ttyUSB0";
  const char* fpga_library = "libNiFpga.so";
  const char* bitfile = nullptr;    // the personality's name from params if unset
  std::uint16_t link_port = 0;      // params' port if 0
  const char* peer_host = nullptr;  // the last peer with an accepted command if unset
  std::uint16_t peer_port = 0;
  const char* param_path = nullptr;  // kDefaultParamPath if unset
  const char* lock_path = nullptr;   // params' if unset
};

// Runs until a signal; the exit status (0 after a clean stop, 1 if it could not start).
int run_board(const BoardOptions& o, runtime::Firmware& fw);

}  // namespace stewart::bsp::myrio
