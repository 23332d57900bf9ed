// stewart_fw --check: the bench check a user runs on a new myRIO before the first motion.
// With the motor supply off it opens the FPGA as the firmware does and reads every pot;
// with the supply on (at the user's word) it drives each leg out and back at low duty for a
// moment, one at a time, and asks the user what they saw; it reads the IMU for a second;
// and it runs the board's own tick (pots in, the firmware's on_tick, outputs forced off) in
// its real-time thread for ten seconds, measuring how late each tick wakes and how long it
// works. Every step, reading, output and answer goes to stdout and to the log file.
//
// SIGINT, SIGTERM or SIGHUP, an FPGA I/O error, or end of input at a question stops it with
// every output off (the PWM compare values 0 and every direction line low), and closes the
// FPGA session, which resets the personality. Exit status: 0 if every step passed and every
// answer was yes, 1 if something failed or was not confirmed, 130 when stopped by a signal.
#pragma once

#include "runtime/firmware.hpp"

namespace stewart::bsp::myrio {

struct CheckOptions {
  const char* fpga_library = "libNiFpga.so";
  const char* bitfile = nullptr;  // params' if unset
  const char* imu_path = "/dev/ttyUSB0";
  const char* log_path = "/var/log/stewart_check.log";
  int lateness_s = 0;               // params' if 0
  const char* lock_path = nullptr;  // params' if unset
};

int run_check(const CheckOptions& o, runtime::Firmware& fw);

}  // namespace stewart::bsp::myrio
