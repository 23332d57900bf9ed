// A live data source for Foxglove (or Lichtblick): a WebSocket server speaking
// foxglove.websocket.v1 (foxglove_protocol.hpp), on loopback unless told otherwise, on a
// thread of its own. The caller publishes; each client gets what it subscribed to.
//
// A slow client loses messages and never makes the others (or the caller) wait: each has
// a bounded queue, and what does not fit is dropped and counted. A client that sends
// something malformed gets an error Status; one that breaks the WebSocket framing, sends
// more than kFoxgloveMaxClientMessage, or goes silent past the keep-alive is disconnected.
// Boost.Beast (Debian's libboost) does the HTTP upgrade and the framing.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "live/foxglove_protocol.hpp"

namespace stewart::station {

struct FoxgloveStats {
  std::uint32_t clients = 0;        // connected now
  std::uint64_t accepted = 0;       // connections that completed the handshake
  std::uint64_t refused = 0;        // handshakes refused (no subprotocol of ours, not a WebSocket)
  std::uint64_t sent = 0;           // Message Data frames queued to clients
  std::uint64_t dropped = 0;        // ... dropped because a client's queue was full
  std::uint64_t client_errors = 0;  // malformed client messages answered with a Status
};

class FoxgloveServer {
 public:
  // Messages a client may have queued before new ones are dropped for it: 2.5 s of all four
  // channels at 100 Hz.
  static constexpr std::size_t kQueueLimit = 1000;

  FoxgloveServer();
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  // "PORT" or "HOST:PORT" (port 0: any free one). False with `error`.
  bool start(const std::string& where, const std::vector<FoxgloveChannel>& channels, std::string& error);
  std::uint16_t port() const;
  // Thread-safe; copies nothing per client but the 13-byte header.
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload);
  FoxgloveStats stats() const;
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stewart::station
