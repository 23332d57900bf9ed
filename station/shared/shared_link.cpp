#include "shared/shared_link.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "link/link_transport.hpp"
#include "protocol/signed_command.hpp"
#include "runtime/firmware.hpp"

namespace stewart::station {

using protocol::MsgType;
using protocol::NackReason;

namespace {

std::uint64_t address_key(const sockaddr_in& a) {
  return (static_cast<std::uint64_t>(ntohl(a.sin_addr.s_addr)) << 16) | ntohs(a.sin_port);
}

std::string address_text(const sockaddr_in& a) {
  char ip[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
}

// Commands any party may send: they stop the machine or only read.
bool free_for_all(MsgType t) { return t == MsgType::disarm || t == MsgType::param_list || t == MsgType::param_get; }

// How many datagrams one step takes at most, so that a flood cannot hold the link's pump.
constexpr int kDatagramsPerStep = 256;

}  // namespace

SharedLink::~SharedLink() {
  if (fd_ >= 0) close(fd_);
}

bool SharedLink::open(const std::string& host_port, std::string& error) {
  std::string host;
  std::uint16_t port = 0;
  const std::size_t colon = host_port.rfind(':');
  // Port 0 is allowed here (any free one), which split_host_port refuses.
  if (colon == std::string::npos || !(host_port.substr(colon + 1) == "0" || split_host_port(host_port, host, port))) {
    error = "--share: '" + host_port + "' is not HOST:PORT";
    return false;
  }
  host = host_port.substr(0, colon);
  sockaddr_in at{};
  if (inet_pton(AF_INET, host.c_str(), &at.sin_addr) != 1) {
    error = "--share: '" + host + "' is not an IPv4 address";
    return false;
  }
  // Its commands are signed by serve: only this machine's programs may send them.
  if ((ntohl(at.sin_addr.s_addr) >> 24) != 127U) {
    error = "--share: " + host +
            " is not a loopback address (the shared session signs for its clients: it is for "
            "programs on this machine)";
    return false;
  }
  const int fd = open_bound_udp(host, port, error);
  if (fd < 0) {
    const bool in_use = errno == EADDRINUSE;
    error = "--share: " + error + (in_use ? " (another serve shares its platform there: --share 127.0.0.1:PORT)" : "");
    return false;
  }
  fd_ = fd;
  // Losses before the clients came are no client's.
  upstream_lost_seen_ = session_.health().telemetry_lost;
  host_ = host;
  port_ = bound_port(fd);
  return true;
}

std::string SharedLink::address() const { return host_ + ":" + std::to_string(port_); }

void SharedLink::event(const char* level, const std::string& text) {
  if (event_ != nullptr) event_(level, text, event_ctx_);
}

bool SharedLink::moving() const {
  const auto m = static_cast<runtime::Mode>(session_.telemetry().mode);
  return m == runtime::Mode::run || m == runtime::Mode::calibrate;
}

void SharedLink::step() {
  if (fd_ < 0) return;
  receive();
  hand_on_answers();
  // The timing message, once a second, as telemetry.
  if (session_.have_timing() && (!have_timing_ || session_.timing().time_ms != last_timing_ms_)) {
    have_timing_ = true;
    last_timing_ms_ = session_.timing().time_ms;
    protocol::Timing t = session_.timing();
    for (auto& [key, c] : clients_) {
      t.seq = c.next_seq;
      std::uint8_t payload[protocol::kLinkMaxPayload];
      const std::size_t n = protocol::encode_timing(t, payload, sizeof payload);
      send_payload(c, payload, n, true);
    }
  }
  drop_silent();
}

void SharedLink::receive() {
  for (int k = 0; k < kDatagramsPerStep; ++k) {
    std::uint8_t buf[2048];
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) return;  // EAGAIN: nothing more
    const std::uint64_t key = address_key(from);
    auto it = clients_.find(key);
    const std::int64_t now = host_now_ns();
    if (it == clients_.end()) {
      if (clients_.size() >= kMaxClients) continue;  // said once, when the first such came
      Client c;
      c.addr = from;
      c.stats.id = next_id_++;
      c.stats.peer = address_text(from);
      c.heard_ns = now;
      it = clients_.emplace(key, std::move(c)).first;
      arbiter_.opened(it->second.stats.id, it->second.stats.peer, now, "client",
                      it->second.stats.id - kFirstClientId + 1);
      event("info", arbiter_.who(it->second.stats.id) + " joined the shared session");
      if (clients_.size() == kMaxClients)
        event("warn", "the shared session has " + std::to_string(kMaxClients) + " clients: it takes no more");
    }
    Client& c = it->second;
    c.heard_ns = now;
    arbiter_.heard(c.stats.id, now);
    c.decoder.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* p, std::size_t m) { handle(c, p, m); });
  }
}

void SharedLink::handle(Client& c, const std::uint8_t* p, std::size_t n) {
  protocol::Command cmd{};
  // A signed command is taken too, its trailer dropped: serve signs what it forwards.
  bool is_signed = false;
  const protocol::LinkDecode d = protocol::decode_link_command(p, n, cmd, is_signed);
  if (d != protocol::LinkDecode::ok) {
    ++c.stats.malformed;
    reply(c, cmd, protocol::nack_for(d));
    return;
  }
  const std::uint64_t id = c.stats.id;
  switch (cmd.type) {
    case MsgType::heartbeat: reply(c, cmd, NackReason::none); return;
    case MsgType::provision_key:
      ++c.stats.refused;
      reply(c, cmd, NackReason::not_local);
      return;
    case MsgType::take_control: {
      if (cmd.take_over > 1U) {
        reply(c, cmd, NackReason::bad_argument);
        return;
      }
      std::uint64_t previous = 0;
      const ControlArbiter::Take took = arbiter_.take(id, cmd.take_over != 0U, previous);
      if (took == ControlArbiter::Take::kRefused) {
        ++c.stats.refused;
        reply(c, cmd, NackReason::not_in_control);
        return;
      }
      if (took == ControlArbiter::Take::kTakenOver) {
        event("warn", arbiter_.who(id) + " took control from " + arbiter_.who(previous));
      } else if (previous != id) {
        event("info", arbiter_.who(id) + " is in control");
      }
      reply(c, cmd, NackReason::none);
      return;
    }
    case MsgType::release_control:
      if (!arbiter_.release(id)) {
        reply(c, cmd, NackReason::not_in_control);
        return;
      }
      event("info", arbiter_.who(id) + " released control");
      reply(c, cmd, NackReason::none);
      return;
    default: break;
  }
  if (!free_for_all(cmd.type) && !arbiter_.in_control(id)) {
    std::uint64_t previous = 0;
    if (arbiter_.controller() != 0 || arbiter_.take(id, false, previous) != ControlArbiter::Take::kTaken) {
      ++c.stats.refused;
      reply(c, cmd, NackReason::not_in_control);
      return;
    }
    event("info", arbiter_.who(id) + " is in control (its first " + protocol::to_string(cmd.type) + ")");
  }
  forward(c, cmd, false);
}

void SharedLink::forward(Client& c, const protocol::Command& cmd, bool resent) {
  Forward f;
  f.client = c.stats.id;
  f.command = cmd;
  f.sent_ns = host_now_ns();
  f.resent = resent;
  // Numbered and signed by serve's session; the answer goes back under the client's number.
  if (!session_.send(cmd, f.platform_seq)) return;  // the link failed: the client's wait says so
  ++c.stats.commands;
  forwards_.push_back(f);
}

void SharedLink::hand_on_answers() {
  const std::int64_t now = host_now_ns();
  for (std::size_t i = 0; i < forwards_.size();) {
    Forward f = forwards_[i];
    Outcome o;
    const LinkSession::Answer a = session_.take_answer(f.platform_seq, o);
    const bool expired = now - f.sent_ns > static_cast<std::int64_t>(kAnswerWaitMs) * 1000000;
    if (a == LinkSession::Answer::waiting && !expired) {
      ++i;
      continue;
    }
    forwards_.erase(forwards_.begin() + static_cast<std::ptrdiff_t>(i));
    if (a != LinkSession::Answer::answered) continue;
    Client* c = nullptr;
    for (auto& [key, cl] : clients_) {
      if (cl.stats.id == f.client) c = &cl;
    }
    if (c == nullptr) continue;  // it has gone
    // The platform restarted since serve's last command: signed again for the session its
    // nack taught serve's signer, once (as LinkSession::request does).
    if (o.kind == Outcome::Kind::nack && o.reason == NackReason::other_session && !f.resent) {
      forward(*c, f.command, true);
      continue;
    }
    for (protocol::ParamPage page : o.pages) {
      page.seq = c->next_seq;
      page.command_seq = f.command.seq;
      std::uint8_t payload[protocol::kLinkMaxPayload];
      send_payload(*c, payload, protocol::encode_param_page(page, payload, sizeof payload), false);
    }
    for (protocol::ParamValue v : o.values) {
      v.seq = c->next_seq;
      v.command_seq = f.command.seq;
      std::uint8_t payload[protocol::kLinkMaxPayload];
      send_payload(*c, payload, protocol::encode_param_value(v, payload, sizeof payload), false);
    }
    reply(*c, f.command, o.kind == Outcome::Kind::ack ? NackReason::none : o.reason);
  }
}

void SharedLink::drop_silent() {
  const std::int64_t now = host_now_ns();
  std::uint64_t dropped = 0;
  std::int64_t silent_ms = 0;
  const std::uint64_t controller = arbiter_.controller();
  if (controller >= kFirstClientId && moving() && arbiter_.drop_silent(now, kControllerSilenceMs, dropped, silent_ms)) {
    std::uint16_t seq = 0;
    const bool sent = session_.send(protocol::make_command(MsgType::disarm), seq);
    event("error", arbiter_.who(dropped) + " was in control and silent for " + std::to_string(silent_ms) +
                       " ms while the platform moved: " + (sent ? "disarmed" : "the disarm could not be sent"));
  }
  for (auto it = clients_.begin(); it != clients_.end();) {
    if (now - it->second.heard_ns > static_cast<std::int64_t>(kClientSilenceMs) * 1000000) {
      const auto next = std::next(it);
      forget(it, "silent");
      it = next;
    } else {
      ++it;
    }
  }
}

void SharedLink::forget(std::map<std::uint64_t, Client>::iterator it, const char* why) {
  const SharedClientStats st = it->second.stats;
  const std::uint64_t id = st.id;
  const std::string name = arbiter_.who(id);
  const std::string counts = std::to_string(st.frames_sent) + " frames sent, " + std::to_string(st.send_failures) +
                             " refused by its socket, " + std::to_string(st.commands) + " commands forwarded, " +
                             std::to_string(st.refused) + " refused here, " + std::to_string(upstream_lost_) +
                             " messages of the platform's lost before serve since it started";
  const bool had_control = arbiter_.closed(id);
  clients_.erase(it);
  if (had_control && moving()) {
    std::uint16_t seq = 0;
    const bool sent = session_.send(protocol::make_command(MsgType::disarm), seq);
    event("error", name + " was in control and left (" + why + ") while the platform moved: " +
                       (sent ? "disarmed" : "the disarm could not be sent") + "; " + counts);
  } else {
    event("info", name + " left the shared session (" + why + ")" + (had_control ? ": no one is in control" : "") +
                      "; " + counts);
  }
}

void SharedLink::reply(Client& c, const protocol::Command& cmd, NackReason reason) {
  protocol::Reply r{};
  r.type = reason == NackReason::none ? MsgType::ack : MsgType::nack;
  r.seq = c.next_seq;
  r.command = cmd.type;
  r.command_seq = cmd.seq;
  r.reason = reason;
  r.session = session_.telemetry().session;
  std::uint8_t payload[protocol::kLinkMaxPayload];
  send_payload(c, payload, protocol::encode_reply(r, payload, sizeof payload), false);
}

void SharedLink::send_payload(Client& c, std::uint8_t* payload, std::size_t n, bool count_frame) {
  if (n == 0) return;
  ++c.next_seq;
  std::uint8_t frame[protocol::kLinkMaxFrame];
  const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
  // Never waits: a full socket is the client's loss, counted by the gap it will see.
  const ssize_t sent = sendto(fd_, frame, len, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&c.addr), sizeof c.addr);
  if (count_frame) {
    if (sent == static_cast<ssize_t>(len)) {
      ++c.stats.frames_sent;
    } else {
      ++c.stats.send_failures;
    }
  }
}

void SharedLink::on_telemetry(const protocol::Telemetry& t) {
  if (fd_ < 0) return;
  // What the platform sent that serve never got is lost for every client: their numbers
  // skip it too.
  const std::uint32_t lost = session_.health().telemetry_lost;
  const auto upstream = static_cast<std::uint16_t>(lost - upstream_lost_seen_);
  upstream_lost_seen_ = lost;
  upstream_lost_ += upstream;
  protocol::Telemetry out = t;
  for (auto& [key, c] : clients_) {
    c.next_seq = static_cast<std::uint16_t>(c.next_seq + upstream);
    out.seq = c.next_seq;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    send_payload(c, payload, protocol::encode_telemetry(out, payload, sizeof payload), true);
  }
}

std::vector<SharedClientStats> SharedLink::stats() const {
  std::vector<SharedClientStats> out;
  for (const auto& [key, c] : clients_) out.push_back(c.stats);
  return out;
}

}  // namespace stewart::station
