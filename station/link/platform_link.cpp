#include "link/platform_link.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "key_file.hpp"
#include "link/key_store.hpp"

namespace stewart::station {

PlatformLink::Opened PlatformLink::open(const LinkSpec& spec, bool need_key, std::string& error) {
  spec_ = spec;
  const int sources =
      (spec.udp.empty() ? 0 : 1) + (spec.serial.empty() ? 0 : 1) + (spec.twin ? 1 : 0) + (spec.shared.empty() ? 0 : 1);
  if (sources != 1) {
    error = "name the platform's link: one of --udp HOST:PORT, --serial DEVICE, --twin, --shared HOST:PORT";
    return Opened::usage;
  }
  // A shared session's commands go unsigned: serve signs them with its own key.
  if (!spec.shared.empty()) need_key = false;
  std::string key_path = spec.key_file.empty() ? default_key_path() : spec.key_file;
  if (need_key && !spec.unsigned_commands) {
    // A twin started here is a first try, not a platform: without a key file of the
    // operator's it gets a fresh key that lives as long as this link.
    if (spec.twin && spec.key_file.empty() && access(key_path.c_str(), F_OK) != 0) {
      if (!make_session_key(key_path, error)) return Opened::failed;
      key_path = session_key_path_;
    }
    const char* why = "";
    if (!bsp::read_key_file(key_path.c_str(), key_, why)) {
      error =
          key_path + ": " + why + (access(key_path.c_str(), F_OK) != 0 ? " (stewartctl key generate makes one)" : "");
      return Opened::failed;
    }
    signer_ = std::make_unique<CommandSigner>(key_, static_cast<std::uint8_t>(spec.key_id),
                                              static_cast<std::uint8_t>(spec.sender));
  }
  if (spec.twin) {
    if (!twin_.start(need_key ? key_path : "", spec.twin_args, error, spec.twin_program)) return Opened::failed;
    auto udp = std::make_unique<UdpTransport>();
    if (!udp->open(twin_.host_port())) {
      error = udp->error();
      return Opened::failed;
    }
    transport_ = std::move(udp);
  } else if (!spec.udp.empty() || !spec.shared.empty()) {
    auto udp = std::make_unique<UdpTransport>();
    if (!udp->open(spec.udp.empty() ? spec.shared : spec.udp)) {
      error = udp->error();
      return Opened::failed;
    }
    transport_ = std::move(udp);
  } else {
    auto serial = std::make_unique<SerialTransport>();
    if (!serial->open(spec.serial, spec.baud)) {
      error = serial->error();
      return Opened::failed;
    }
    transport_ = std::move(serial);
  }
  session_ = std::make_unique<LinkSession>(*transport_, signer_.get());
  return Opened::ok;
}

bool PlatformLink::attach(bool want_telemetry, int timeout_ms, std::string& error,
                          const volatile std::sig_atomic_t* interrupted) {
  protocol::Command hb{};
  hb.type = protocol::MsgType::heartbeat;
  const int tries = spec_.twin ? 25 : 1;
  Outcome o;
  for (int k = 0; k < tries && (interrupted == nullptr || *interrupted == 0); ++k) {
    o = session_->request(hb, spec_.twin ? 200 : timeout_ms);
    if (o.kind != Outcome::Kind::timeout) break;
    if (twin_exited()) break;
  }
  if (!o.acked()) {
    error = transport_->name() + ": the platform's answer to a heartbeat: " + describe(o);
    if (o.kind == Outcome::Kind::timeout && !session_->health().transport_error.empty()) {
      error += "\n" + session_->health().transport_error;
    }
    if (o.kind == Outcome::Kind::timeout && !spec_.shared.empty()) {
      error += "\nno stewartctl serve shares a platform there (serve --share names its address)";
    } else if (o.kind == Outcome::Kind::timeout && spec_.serial.empty()) {
      // Over the network the platform answers no one whose command it did not accept.
      error +=
          "\nover UDP the platform answers only commands it accepts: it is off, not at this address, has another "
          "key, or has none yet (provision-key)";
    }
    if (twin_exited()) error += "\nthe twin has exited (its messages are above)";
    return false;
  }
  session_->set_heartbeat(true);
  if (want_telemetry && !session_->wait_until([&] { return session_->have_telemetry(); }, timeout_ms)) {
    char what[64];
    std::snprintf(what, sizeof what, "no telemetry within %.1f s", timeout_ms / 1000.0);
    error = what;
    return false;
  }
  return true;
}

PlatformLink::~PlatformLink() {
  // The session goes before its transport, the twin after both (members in reverse).
  session_.reset();
  transport_.reset();
  if (!session_key_path_.empty()) {
    unlink(session_key_path_.c_str());
    rmdir(session_key_path_.substr(0, session_key_path_.rfind('/')).c_str());
  }
}

// A key for this session only, in a folder of its own (mode 0700) under TMPDIR; the
// destructor removes both.
bool PlatformLink::make_session_key(const std::string& missing, std::string& error) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/stewartctl-XXXXXX";
  if (mkdtemp(dir.data()) == nullptr) {
    error = "cannot make a folder for the twin's session key in " + dir + ": " + std::strerror(errno);
    return false;
  }
  std::uint8_t key[protocol::kKeySize];
  if (!generate_key_file(dir + "/twin.key", key, error)) {
    rmdir(dir.c_str());
    return false;
  }
  session_key_path_ = dir + "/twin.key";
  notice_ = "no key file (" + missing +
            "): the twin gets a fresh key for this session only (stewartctl key generate makes a lasting one)";
  return true;
}

}  // namespace stewart::station
