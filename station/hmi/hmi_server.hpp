// The browser HMI's server: the page's files over HTTP and one WebSocket (/ws) per tab, on
// one port, on a thread of its own (Boost.Beast). It only carries bytes; what a tab may do
// is decided by the caller (hmi_bridge.hpp), which takes the tabs' messages from an inbox
// and sends them text.
//
// Because this page moves a machine:
// - it listens on loopback unless another address is named, and then only with a token
//   made at start (printed in the terminal), asked of every request: `?token=` once, then
//   a cookie;
// - a WebSocket upgrade must come from a page of this server (Origin equal to Host), and
//   Host must name an address, not a domain (a DNS-rebinding page cannot reach it);
// - files are served only from the page's folder and the two libraries' folders.
// A slow tab loses telemetry frames and never makes the others, or the link, wait: each
// tab has a bounded queue, and a droppable message that does not fit is dropped and
// counted. A tab that does not take even its replies is disconnected.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace stewart::hmi {

struct HmiServerConfig {
  std::string listen = "127.0.0.1:8080";  // HOST:PORT or PORT (loopback); port 0: any free one
  bool allow_remote = false;              // needed for an address other than loopback
  std::string token;                      // required of every request when not empty
  std::string web_root;                   // index.html, css/, js/
  std::string vendor_root;                // node_modules with three/ and uplot/
};

struct HmiEvent {
  enum class Kind { opened, text, closed };
  Kind kind = Kind::text;
  std::uint64_t client = 0;
  std::string text;  // the message (text), or the peer's address (opened)
};

struct HmiServerStats {
  std::uint32_t clients = 0;
  std::uint64_t http_requests = 0, http_refused = 0;
  std::uint64_t ws_accepted = 0, ws_refused = 0;
  std::uint64_t sent = 0, dropped = 0, inbox_dropped = 0;
};

class HmiServer {
 public:
  // Messages a tab may have queued: droppable ones (telemetry) beyond kDroppableLimit are
  // dropped; beyond kQueueLimit the tab is disconnected.
  static constexpr std::size_t kDroppableLimit = 50;  // half a second of telemetry
  static constexpr std::size_t kQueueLimit = 2000;
  static constexpr std::size_t kInboxLimit = 1000;
  static constexpr std::size_t kMaxClientMessage = 4u << 20;  // a trajectory file or a backup
  static constexpr std::size_t kMaxClients = 16;

  HmiServer();
  ~HmiServer();
  HmiServer(const HmiServer&) = delete;
  HmiServer& operator=(const HmiServer&) = delete;

  bool start(const HmiServerConfig& config, std::string& error);
  std::uint16_t port() const;
  // The address the page is at ("http://127.0.0.1:8080/", with ?token= when there is one).
  std::string url() const;

  // Thread-safe.
  void send(std::uint64_t client, const std::string& text, bool droppable = false);
  void broadcast(const std::string& text, bool droppable = false);
  void disconnect(std::uint64_t client);
  // The oldest event, if any.
  bool pop(HmiEvent& out);
  HmiServerStats stats() const;
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Pure parts, tested alone.
// The file a GET path names under the roots, or "" when it names none we serve.
std::string resolve_path(const std::string& target, const std::string& web_root, const std::string& vendor_root);
const char* content_type(const std::string& path);
// Host is an IP literal or localhost (with a port); Origin is http://Host.
bool host_acceptable(const std::string& host);
bool origin_matches(const std::string& origin, const std::string& host);
// The token from "?token=..." or a "stewart_token=..." cookie; equal in constant time.
bool token_ok(const std::string& expected, const std::string& target, const std::string& cookie);
// 32 hex digits from /dev/urandom, or "" if it cannot be read.
std::string make_token();

}  // namespace stewart::hmi
