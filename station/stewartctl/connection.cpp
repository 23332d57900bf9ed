// stewartctl's connection: the transport, the key (or the twin's session key), the
// heartbeat, the recording and the live outputs of one verb.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "key_file.hpp"
#include "link/key_store.hpp"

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
  const int sources = (o_.udp.empty() ? 0 : 1) + (o_.serial.empty() ? 0 : 1) + (o_.twin ? 1 : 0);
  if (sources != 1) throw UsageError{"name the platform's link: one of --udp HOST:PORT, --serial DEVICE, --twin"};
  std::string key_path = o_.key_file.empty() ? station::default_key_path() : o_.key_file;
  if (need_key && !o_.unsigned_commands) {
    // A twin that stewartctl starts is a first try, not a platform: without a key file of
    // the operator's it gets a fresh key that lives as long as this program.
    if (o_.twin && o_.key_file.empty() && access(key_path.c_str(), F_OK) != 0) {
      const int rc = make_session_key(key_path);
      if (rc >= 0) return rc;
      key_path = session_key_path_;
    }
    const char* error = "";
    if (!bsp::read_key_file(key_path.c_str(), key_, error)) {
      std::fprintf(stderr, "stewartctl: %s: %s%s\n", key_path.c_str(), error,
                   access(key_path.c_str(), F_OK) != 0 ? kMakeAKey : "");
      return kExitFailed;
    }
    signer_ = std::make_unique<station::CommandSigner>(key_, static_cast<std::uint8_t>(o_.key_id),
                                                       static_cast<std::uint8_t>(o_.sender));
  }
  if (o_.twin) {
    std::vector<std::string> extra;
    std::string word;
    for (char ch : o_.twin_args + " ") {
      if (ch == ' ') {
        if (!word.empty()) extra.push_back(word);
        word.clear();
      } else {
        word += ch;
      }
    }
    std::string error;
    if (!twin_.start(need_key ? key_path : "", extra, error)) {
      std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
      return kExitFailed;
    }
    auto udp = std::make_unique<station::UdpTransport>();
    if (!udp->open(twin_.host_port())) return transport_failed(*udp);
    transport_ = std::move(udp);
  } else if (!o_.udp.empty()) {
    auto udp = std::make_unique<station::UdpTransport>();
    if (!udp->open(o_.udp)) return transport_failed(*udp);
    transport_ = std::move(udp);
  } else {
    auto serial = std::make_unique<station::SerialTransport>();
    if (!serial->open(o_.serial, o_.baud)) return transport_failed(*serial);
    transport_ = std::move(serial);
  }
  session_ = std::make_unique<station::LinkSession>(*transport_, signer_.get());
  if (!o_.record.empty()) {
    recorder_ = std::make_unique<record::LinkRecorder>(*profile_);
    if (!recorder_->open(o_.record, "stewartctl")) {
      std::fprintf(stderr, "stewartctl: %s\n", recorder_->error().c_str());
      return kExitFailed;
    }
    session_->set_tap(recorder_.get());
  }
  live_ = std::make_unique<station::LiveOutputs>(*profile_);
  if (!open_live_outputs(o_, *live_, *session_)) return kExitFailed;
  return -1;
}

// The first heartbeat makes us the platform's peer (it sends telemetry to no one else);
// then the heartbeat keeps going. A twin just started gets a few seconds to come up.
int Connection::attach(bool want_telemetry) {
  protocol::Command hb{};
  hb.type = MsgType::heartbeat;
  const int tries = o_.twin ? 25 : 1;
  Outcome o;
  for (int k = 0; k < tries && g_interrupted == 0; ++k) {
    o = session_->request(hb, o_.twin ? 200 : timeout_ms());
    if (o.kind != Outcome::Kind::timeout) break;
    if (o_.twin && twin_.exited()) break;
  }
  if (!o.acked()) {
    std::fprintf(stderr, "stewartctl: %s: the platform's answer to a heartbeat: %s\n", transport_->name().c_str(),
                 station::describe(o).c_str());
    if (o.kind == Outcome::Kind::timeout && !session_->health().transport_error.empty()) {
      std::fprintf(stderr, "stewartctl: %s\n", session_->health().transport_error.c_str());
    }
    if (o.kind == Outcome::Kind::timeout && o_.serial.empty()) {
      // Over the network the platform answers no one whose command it did not accept.
      std::fprintf(stderr,
                   "stewartctl: over UDP the platform answers only commands it accepts: it is off, not at "
                   "this address, has another key, or has none yet (provision-key)\n");
    }
    if (o_.twin && twin_.exited()) std::fprintf(stderr, "stewartctl: the twin has exited (its messages are above)\n");
    return kExitFailed;
  }
  session_->set_heartbeat(true);
  if (!o_.json)
    std::fprintf(stderr, "stewartctl: %s, heartbeat on every %d ms while stewartctl runs\n", transport_->name().c_str(),
                 station::LinkSession::kHeartbeatPeriodMs);
  if (want_telemetry && !session_->wait_until([&] { return session_->have_telemetry(); }, timeout_ms())) {
    std::fprintf(stderr, "stewartctl: no telemetry within %.1f s\n", o_.timeout_s);
    return kExitFailed;
  }
  return -1;
}

// Closes the recording (--record); false with the reason on stderr if it could not be.
bool Connection::close_recording() {
  if (!recorder_ || !recorder_->is_open()) return true;
  session_->set_tap(nullptr);
  const bool ok = recorder_->close();
  if (!o_.json) {
    std::fprintf(stderr, "stewartctl: %s: %llu messages%s\n", o_.record.c_str(),
                 static_cast<unsigned long long>(recorder_->messages()),
                 ok ? "" : (", NOT closed: " + recorder_->error()).c_str());
  }
  return ok;
}

Connection::~Connection() {
  close_recording();
  if (!session_key_path_.empty()) {
    unlink(session_key_path_.c_str());
    rmdir(session_key_path_.substr(0, session_key_path_.rfind('/')).c_str());
  }
}

// A key for this session only, in a folder of its own (mode 0700) under TMPDIR; the
// destructor removes both.
int Connection::make_session_key(const std::string& missing) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/stewartctl-XXXXXX";
  if (mkdtemp(dir.data()) == nullptr) {
    std::fprintf(stderr, "stewartctl: cannot make a folder for the twin's session key in %s: %s\n", dir.c_str(),
                 std::strerror(errno));
    return kExitFailed;
  }
  std::string error;
  std::uint8_t key[protocol::kKeySize];
  if (!station::generate_key_file(dir + "/twin.key", key, error)) {
    rmdir(dir.c_str());
    std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
    return kExitFailed;
  }
  session_key_path_ = dir + "/twin.key";
  if (!o_.json) {
    std::fprintf(stderr,
                 "stewartctl: no key file (%s): the twin gets a fresh key for this session only "
                 "(stewartctl key generate makes a lasting one)\n",
                 missing.c_str());
  }
  return -1;
}

int Connection::transport_failed(const station::Transport& t) {
  std::fprintf(stderr, "stewartctl: %s\n", t.error().c_str());
  return kExitFailed;
}

}  // namespace stewart::ctl
