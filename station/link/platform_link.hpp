// One program's link to a platform: the transport a LinkSpec names (UDP, serial, or the
// real-time twin started for it), the key its commands are signed with, and the session
// over them. stewartctl's verbs and the Python package (python/stewart) open a platform
// through it, so the two cannot differ in how they reach one.
#pragma once

#include <csignal>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "link/command_signer.hpp"
#include "link/link_session.hpp"
#include "link/link_transport.hpp"
#include "link/twin_process.hpp"
#include "protocol/signed_command.hpp"

namespace stewart::station {

struct LinkSpec {
  std::string udp;     // HOST:PORT
  std::string serial;  // DEVICE
  std::string shared;  // HOST:PORT of a platform a stewartctl serve shares: unsigned, serve signs
  unsigned baud = kZynqLinkBaud;
  bool twin = false;                   // start the real-time twin (stewart_sim --realtime)
  std::vector<std::string> twin_args;  // more options for it (--seed 3 ...)
  std::string twin_program;            // its stewart_sim; empty: next to this program, then PATH
  std::string key_file;                // empty: default_key_path()
  bool unsigned_commands = false;      // a platform started --insecure
  int key_id = 1;
  int sender = 1;
};

class PlatformLink {
 public:
  enum class Opened { ok, usage, failed };

  PlatformLink() = default;
  ~PlatformLink();
  PlatformLink(const PlatformLink&) = delete;
  PlatformLink& operator=(const PlatformLink&) = delete;

  // The key (unless !need_key or unsigned), the twin, the transport and the session. usage:
  // the spec does not name exactly one link; failed: the rest, said in `error`.
  Opened open(const LinkSpec& spec, bool need_key, std::string& error);
  // The first heartbeat makes this program the platform's peer (it sends telemetry to no one
  // else); then the heartbeat keeps going. A twin just started gets a few seconds to come up.
  // `error` may hold several lines (what the answer was, and what that usually means).
  // `interrupted`, when given, ends the twin's tries early (Ctrl-C).
  bool attach(bool want_telemetry, int timeout_ms, std::string& error,
              const volatile std::sig_atomic_t* interrupted = nullptr);

  LinkSession& session() { return *session_; }
  Transport& transport() { return *transport_; }
  std::string name() const { return transport_ ? transport_->name() : ""; }
  const std::uint8_t (&key() const)[protocol::kKeySize] { return key_; }
  // Said once, for an operator, when open() made the twin a key for this session only.
  const std::string& notice() const { return notice_; }
  bool twin_exited() { return spec_.twin && twin_.exited(); }

 private:
  bool make_session_key(const std::string& missing, std::string& error);

  LinkSpec spec_;
  std::uint8_t key_[protocol::kKeySize] = {};
  std::unique_ptr<CommandSigner> signer_;
  std::string session_key_path_;  // the twin's key for this session, when it has one
  std::string notice_;
  TwinProcess twin_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<LinkSession> session_;
};

}  // namespace stewart::station
