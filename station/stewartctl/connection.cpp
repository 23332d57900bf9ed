// stewartctl's connection: the transport, the key (or the twin's session key), the
// heartbeat, the recording and the live outputs of one verb.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace stewart::ctl {

// --plotjuggler and --foxglove, fed from `s`. False (said on stderr) when one cannot open.
bool open_live_outputs(const Options& o, station::LiveOutputs& live, station::LinkSession& s) {
  std::string error;
  if (!o.plotjuggler.empty() && !live.open_plotjuggler(o.plotjuggler, error)) throw UsageError{error};
  if (!o.foxglove.empty()) {
    if (!live.open_foxglove(o.foxglove, error)) {
      std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
      return false;
    }
    std::fprintf(
        stderr, "stewartctl: Foxglove WebSocket on ws://%s:%u (%s)\n",
        o.foxglove.find(':') == std::string::npos ? "127.0.0.1" : o.foxglove.substr(0, o.foxglove.rfind(':')).c_str(),
        static_cast<unsigned>(live.foxglove()->port()), station::kFoxgloveSubprotocol);
  }
  if (live.active()) live.attach(s);
  return true;
}

// Opens the transport (and the twin), reads the key. Returns an exit status, or -1 on
// success.
int Connection::open(bool need_key) {
  if (profile_ == nullptr) throw UsageError{"unknown profile '" + o_.profile + "' (paper or default)"};
  station::LinkSpec spec;
  spec.udp = o_.udp;
  spec.serial = o_.serial;
  spec.shared = o_.shared;
  spec.baud = o_.baud;
  spec.twin = o_.twin;
  std::string word;
  for (char ch : o_.twin_args + " ") {
    if (ch == ' ') {
      if (!word.empty()) spec.twin_args.push_back(word);
      word.clear();
    } else {
      word += ch;
    }
  }
  spec.key_file = o_.key_file;
  spec.unsigned_commands = o_.unsigned_commands;
  spec.key_id = o_.key_id;
  spec.sender = o_.sender;
  std::string error;
  const station::PlatformLink::Opened opened = link_.open(spec, need_key, error);
  if (!link_.notice().empty() && !o_.json) std::fprintf(stderr, "stewartctl: %s\n", link_.notice().c_str());
  if (opened == station::PlatformLink::Opened::usage) throw UsageError{error};
  if (opened == station::PlatformLink::Opened::failed) {
    std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
    return kExitFailed;
  }
  if (!o_.record.empty()) {
    recorder_ = std::make_unique<record::LinkRecorder>(*profile_);
    if (!recorder_->open(o_.record, "stewartctl")) {
      std::fprintf(stderr, "stewartctl: %s\n", recorder_->error().c_str());
      return kExitFailed;
    }
    session().set_tap(recorder_.get());
  }
  live_ = std::make_unique<station::LiveOutputs>(*profile_);
  if (!open_live_outputs(o_, *live_, session())) return kExitFailed;
  return -1;
}

int Connection::attach(bool want_telemetry) {
  std::string error;
  if (!link_.attach(want_telemetry, timeout_ms(), error, &g_interrupted)) {
    // One line of stderr for each of the error's.
    std::size_t from = 0;
    while (from <= error.size()) {
      const std::size_t nl = error.find('\n', from);
      std::fprintf(stderr, "stewartctl: %s\n", error.substr(from, nl == std::string::npos ? nl : nl - from).c_str());
      if (nl == std::string::npos) break;
      from = nl + 1;
    }
    return kExitFailed;
  }
  if (!o_.json)
    std::fprintf(stderr, "stewartctl: %s, heartbeat on every %d ms while stewartctl runs\n", link_.name().c_str(),
                 station::LinkSession::kHeartbeatPeriodMs);
  return -1;
}

// Closes the recording (--record); false with the reason on stderr if it could not be.
bool Connection::close_recording() {
  if (!recorder_ || !recorder_->is_open()) return true;
  session().set_tap(nullptr);
  const bool ok = recorder_->close();
  if (!o_.json) {
    std::fprintf(stderr, "stewartctl: %s: %llu messages%s\n", o_.record.c_str(),
                 static_cast<unsigned long long>(recorder_->messages()),
                 ok ? "" : (", NOT closed: " + recorder_->error()).c_str());
  }
  return ok;
}

Connection::~Connection() { close_recording(); }

}  // namespace stewart::ctl
