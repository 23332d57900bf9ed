// `stewartctl --twin`: the real-time twin (stewart_sim --realtime) started as a child
// process on a free loopback port, provisioned from the operator's key file, stopped
// (SIGINT, then SIGKILL) when this goes. Its stdout (the JSON it prints at the end) goes to
// /dev/null; its stderr, with its warnings, is ours.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "process/child_process.hpp"

namespace stewart::station {

class TwinProcess {
 public:
  // `stewart_sim` is `program` if given, else looked for next to this program first, then on
  // PATH. `extra` are more options for it (--seed 3, --pot-error off, --params FILE ...).
  bool start(const std::string& key_file, const std::vector<std::string>& extra, std::string& error,
             const std::string& program = "");
  std::uint16_t port() const { return port_; }
  std::string host_port() const { return "127.0.0.1:" + std::to_string(port_); }
  bool exited() { return child_.exited(); }
  ~TwinProcess();

 private:
  sim::ChildProcess child_;
  std::uint16_t port_ = 0;
  bool started_ = false;
};

// The folder this program was started from (/proc/self/exe), with a trailing '/'.
std::string own_folder();

}  // namespace stewart::station
