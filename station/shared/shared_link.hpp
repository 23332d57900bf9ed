// One platform, many programs: `stewartctl serve` owns the link to the platform (UDP, serial or
// the twin) and shares it with the programs on this machine on a loopback UDP endpoint that
// speaks the link's own protocol. A program joins it as it would a platform (stewartctl
// --shared, stewart.connect(shared=...)): its heartbeat makes it a client.
//
// What a client gets and may do:
// - every telemetry and timing frame, renumbered for it alone, so that a gap in its numbers is
//   a frame it lost (here or between the platform and serve): its LinkSession counts them.
//   Frames go out without waiting: a client that stops reading loses its own frames and
//   delays no one (the kernel drops what its full socket cannot hold);
// - heartbeats, answered here: serve's own heartbeat keeps the platform's link alive;
// - disarm and the parameter reads (param_list, param_get) from any client, always;
// - every other command only from the party in control (shared with the HMI's tabs:
//   control_arbiter.hpp). A client's first such command takes control when no one has it;
//   from another party it passes only on take_control with take_over. The rest are refused
//   with not_in_control and change nothing;
// - commands go unsigned: serve signs them for the platform with its own key (so this
//   endpoint is loopback only, as the HMI's page is). A signed one is taken too, its trailer
//   dropped: a program configured with the key still works.
// - the client in control that falls silent for kControllerSilenceMs while the platform moves
//   loses control and the platform is disarmed (the platform's own link-loss stop, which
//   serve's heartbeat masks); any client silent for kClientSilenceMs is forgotten.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "link/link_session.hpp"
#include "protocol/link_frame.hpp"
#include "shared/control_arbiter.hpp"

namespace stewart::station {

struct SharedClientStats {
  std::uint64_t id = 0;
  std::string peer;
  std::uint32_t frames_sent = 0;    // telemetry and timing frames sent to it
  std::uint32_t send_failures = 0;  // frames the kernel refused at once (its socket full)
  std::uint32_t commands = 0;       // forwarded to the platform
  std::uint32_t refused = 0;        // answered not_in_control (or not_local) here
  std::uint32_t malformed = 0;      // payloads that were no command
};

class SharedLink {
 public:
  static constexpr int kClientSilenceMs = 5000;
  static constexpr int kControllerSilenceMs = 1000;  // ten heartbeats missed
  static constexpr std::size_t kMaxClients = 16;
  static constexpr int kAnswerWaitMs = 5000;  // a forwarded command's answer, or it is given up
  // Clients' ids, apart from the HMI server's tab numbers, which count from 1.
  static constexpr std::uint64_t kFirstClientId = std::uint64_t{1} << 40;
  static constexpr const char* kDefaultAddress = "127.0.0.1:14660";

  SharedLink(LinkSession& session, ControlArbiter& arbiter) : session_(session), arbiter_(arbiter) {}
  ~SharedLink();
  SharedLink(const SharedLink&) = delete;
  SharedLink& operator=(const SharedLink&) = delete;

  // Binds "HOST:PORT" (a loopback address; port 0: any free one). False, with `error`, else.
  bool open(const std::string& host_port, std::string& error);
  bool is_open() const { return fd_ >= 0; }
  std::uint16_t port() const { return port_; }
  std::string address() const;

  // What serve tells its operator and tabs ("client 1099511627776 (127.0.0.1:40211) joined").
  void set_event_sink(void (*sink)(const char* level, const std::string& text, void* ctx), void* ctx) {
    event_ = sink;
    event_ctx_ = ctx;
  }

  // Takes what the clients sent (without blocking), hands on the platform's answers, applies
  // the silence rules. Called as often as the link is pumped.
  void step();
  // A telemetry frame from the platform, for every client (the session's telemetry sink).
  void on_telemetry(const protocol::Telemetry& t);

  std::size_t clients() const { return clients_.size(); }
  std::vector<SharedClientStats> stats() const;

 private:
  struct Client {
    SharedClientStats stats;
    sockaddr_in addr{};
    protocol::LinkDecoder decoder;
    std::uint16_t next_seq = 1;
    std::int64_t heard_ns = 0;
  };
  struct Forward {
    std::uint64_t client = 0;
    std::uint16_t platform_seq = 0;
    protocol::Command command{};  // as the client numbered it
    std::int64_t sent_ns = 0;
    bool resent = false;
  };

  void receive();
  void handle(Client& c, const std::uint8_t* p, std::size_t n);
  void forward(Client& c, const protocol::Command& cmd, bool resent);
  void hand_on_answers();
  void drop_silent();
  void forget(std::map<std::uint64_t, Client>::iterator it, const char* why);
  bool moving() const;
  void reply(Client& c, const protocol::Command& cmd, protocol::NackReason reason);
  void send_payload(Client& c, std::uint8_t* payload, std::size_t n, bool count_frame);
  void broadcast(std::uint8_t* payload, std::size_t n);
  void event(const char* level, const std::string& text);

  LinkSession& session_;
  ControlArbiter& arbiter_;
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::string host_;
  std::map<std::uint64_t, Client> clients_;  // by address (IPv4 and port)
  std::uint64_t next_id_ = kFirstClientId;
  std::vector<Forward> forwards_;
  std::uint32_t upstream_lost_seen_ = 0;
  std::uint32_t upstream_lost_ = 0;  // since serve started
  std::uint32_t last_timing_ms_ = 0;
  bool have_timing_ = false;
  void (*event_)(const char*, const std::string&, void*) = nullptr;
  void* event_ctx_ = nullptr;
};

}  // namespace stewart::station
