#include "hmi/hmi_server.hpp"

#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "live/tcp_listen.hpp"

namespace stewart::hmi {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// ---- pure parts ---------------------------------------------------------------------------

namespace {

bool safe_relative(const std::string& rel) {
  if (rel.empty() || rel.size() > 200) return false;
  std::size_t start = 0;
  while (start <= rel.size()) {
    const std::size_t slash = rel.find('/', start);
    const std::string part = rel.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == ".." || part[0] == '.') return false;
    for (const char ch : part) {
      const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
                      ch == '_' || ch == '.';
      if (!ok) return false;
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

bool ends_with(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

std::string query_value(const std::string& target, const std::string& key) {
  const std::size_t q = target.find('?');
  if (q == std::string::npos) return "";
  std::istringstream in(target.substr(q + 1));
  std::string pair;
  while (std::getline(in, pair, '&')) {
    if (pair.compare(0, key.size() + 1, key + "=") == 0) return pair.substr(key.size() + 1);
  }
  return "";
}

bool equal_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

}  // namespace

std::string resolve_path(const std::string& target, const std::string& web_root, const std::string& vendor_root) {
  const std::string path = target.substr(0, target.find('?'));
  if (path == "/" || path == "/index.html") return web_root + "/index.html";
  static const char* const kVendors[] = {"three", "uplot"};
  for (const char* v : kVendors) {
    const std::string prefix = std::string("/vendor/") + v + "/";
    if (path.compare(0, prefix.size(), prefix) == 0) {
      const std::string rel = path.substr(prefix.size());
      return safe_relative(rel) ? vendor_root + "/" + v + "/" + rel : "";
    }
  }
  if (path.size() > 1 && path[0] == '/' && safe_relative(path.substr(1))) {
    const std::string rel = path.substr(1);
    if (rel.compare(0, 4, "css/") == 0 || rel.compare(0, 3, "js/") == 0 || rel.compare(0, 4, "img/") == 0) {
      return web_root + "/" + rel;
    }
  }
  return "";
}

const char* content_type(const std::string& path) {
  if (ends_with(path, ".html")) return "text/html; charset=utf-8";
  if (ends_with(path, ".js")) return "text/javascript; charset=utf-8";
  if (ends_with(path, ".css")) return "text/css; charset=utf-8";
  if (ends_with(path, ".json") || ends_with(path, ".map")) return "application/json";
  if (ends_with(path, ".png")) return "image/png";
  if (ends_with(path, ".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

bool host_acceptable(const std::string& host) {
  if (host.empty() || host.size() > 64) return false;
  std::string name = host;
  if (name[0] == '[') {
    const std::size_t close = name.find(']');
    if (close == std::string::npos) return false;
    beast::error_code ec;
    net::ip::make_address_v6(name.substr(1, close - 1), ec);
    return !ec;
  }
  const std::size_t colon = name.rfind(':');
  if (colon != std::string::npos) name = name.substr(0, colon);
  if (name == "localhost") return true;
  beast::error_code ec;
  net::ip::make_address_v4(name, ec);
  return !ec;
}

bool origin_matches(const std::string& origin, const std::string& host) {
  return !host.empty() && origin == "http://" + host;
}

bool token_ok(const std::string& expected, const std::string& target, const std::string& cookie) {
  if (expected.empty()) return true;
  if (equal_constant_time(query_value(target, "token"), expected)) return true;
  std::istringstream in(cookie);
  std::string part;
  while (std::getline(in, part, ';')) {
    while (!part.empty() && part[0] == ' ') part.erase(0, 1);
    if (part.compare(0, 14, "stewart_token=") == 0 && equal_constant_time(part.substr(14), expected)) return true;
  }
  return false;
}

std::string make_token() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char b[16];
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return "";
  std::string t;
  char hex[3];
  for (const unsigned char c : b) {
    std::snprintf(hex, sizeof hex, "%02x", c);
    t += hex;
  }
  return t;
}

// ---- the server -------------------------------------------------------------------------

namespace {

struct Shared {
  HmiServerConfig config;
  std::mutex inbox_mutex;
  std::deque<HmiEvent> inbox;
  std::atomic<std::uint32_t> clients{0};
  std::atomic<std::uint64_t> http_requests{0}, http_refused{0}, ws_accepted{0}, ws_refused{0}, sent{0}, dropped{0},
      inbox_dropped{0};
  std::atomic<std::uint64_t> next_id{1};

  void push(HmiEvent e) {
    std::lock_guard<std::mutex> lock(inbox_mutex);
    // Opens and closes always go in: the bridge must know who is there.
    if (e.kind == HmiEvent::Kind::text && inbox.size() >= HmiServer::kInboxLimit) {
      inbox_dropped.fetch_add(1);
      return;
    }
    inbox.push_back(std::move(e));
  }
};

// About 60 telemetry frames; at LAN round trips, megabytes a second.
constexpr int kSendBufferBytes = 128 * 1024;

class Tab;
using Tabs = std::map<std::uint64_t, std::shared_ptr<Tab>>;

// One browser tab's WebSocket, on the server's thread only.
class Tab : public std::enable_shared_from_this<Tab> {
 public:
  Tab(websocket::stream<beast::tcp_stream> ws, std::uint64_t id, Shared& shared, Tabs& tabs)
      : ws_(std::move(ws)), id_(id), shared_(shared), tabs_(tabs) {}

  void accept(const http::request<http::string_body>& req) {
    // A small kernel send buffer: what a slow tab has not taken waits in our queue, where
    // telemetry is dropped, not in megabytes of stale frames the kernel would keep sending.
    beast::error_code buffer_ec;  // without it, the kernel's own size: the queue still bounds
    beast::get_lowest_layer(ws_).socket().set_option(net::socket_base::send_buffer_size(kSendBufferBytes), buffer_ec);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "stewartctl"); }));
    ws_.read_message_max(HmiServer::kMaxClientMessage);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->end();
      self->open_ = true;
      self->shared_.ws_accepted.fetch_add(1);
      self->shared_.clients.fetch_add(1);
      beast::error_code e2;
      const auto ep = beast::get_lowest_layer(self->ws_).socket().remote_endpoint(e2);
      self->shared_.push({HmiEvent::Kind::opened, self->id_, e2 ? std::string("?") : ep.address().to_string()});
      self->read();
    });
  }

  void offer(const std::shared_ptr<const std::string>& text, bool droppable) {
    if (!open_) return;
    if (droppable && queue_.size() >= HmiServer::kDroppableLimit) {
      shared_.dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (queue_.size() >= HmiServer::kQueueLimit) return end();
    shared_.sent.fetch_add(1, std::memory_order_relaxed);
    queue_.push_back(text);
    write_next();
  }

  void end() {
    if (ended_) return;
    ended_ = true;
    const auto keep = shared_from_this();  // the map's reference goes below
    if (open_) {
      shared_.clients.fetch_sub(1);
      shared_.push({HmiEvent::Kind::closed, id_, ""});
    }
    open_ = false;
    if (writing_ && !queue_.empty()) {
      queue_.erase(queue_.begin() + 1, queue_.end());
    } else {
      queue_.clear();
    }
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
    tabs_.erase(id_);
  }

 private:
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->end();
      if (self->ws_.got_text()) {
        self->shared_.push({HmiEvent::Kind::text, self->id_, beast::buffers_to_string(self->in_.data())});
      }
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  void write_next() {
    if (writing_ || queue_.empty() || !open_) return;
    writing_ = true;
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (!self->queue_.empty()) self->queue_.pop_front();
      if (ec) return self->end();
      self->write_next();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::uint64_t id_;
  Shared& shared_;
  Tabs& tabs_;
  beast::flat_buffer in_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool open_ = false, writing_ = false, ended_ = false;
};

// One HTTP connection: files, or the upgrade to a Tab.
class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
 public:
  HttpConnection(tcp::socket s, Shared& shared, Tabs& tabs) : stream_(std::move(s)), shared_(shared), tabs_(tabs) {}

  void start() { read(); }

 private:
  void read() {
    request_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->on_request();
    });
  }

  void answer(http::status status, const std::string& body, const char* type = "text/plain; charset=utf-8",
              const std::string& cookie = "") {
    auto res = std::make_shared<http::response<http::string_body>>(status, request_.version());
    res->set(http::field::server, "stewartctl");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-cache");
    res->set("X-Content-Type-Options", "nosniff");
    res->set("X-Frame-Options", "DENY");
    res->set(
        "Content-Security-Policy",
        "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; frame-ancestors 'none'");
    if (!cookie.empty()) res->set(http::field::set_cookie, cookie);
    res->keep_alive(request_.keep_alive());
    res->body() = body;
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) {
        beast::error_code e2;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, e2);
        return;
      }
      self->read();
    });
  }

  void on_request() {
    shared_.http_requests.fetch_add(1);
    const std::string target(request_.target());
    const std::string host(request_[http::field::host]);
    if (!host_acceptable(host)) {
      shared_.http_refused.fetch_add(1);
      return answer(http::status::misdirected_request, "stewartctl: ask for this page by its address, not a name\n");
    }
    if (!token_ok(shared_.config.token, target, std::string(request_[http::field::cookie]))) {
      shared_.http_refused.fetch_add(1);
      return answer(http::status::forbidden,
                    "stewartctl: this page moves a machine; open the address with the token that stewartctl serve "
                    "printed in its terminal\n");
    }
    const std::string path = target.substr(0, target.find('?'));
    if (path == "/ws") {
      if (!websocket::is_upgrade(request_) || !origin_matches(std::string(request_[http::field::origin]), host)) {
        shared_.ws_refused.fetch_add(1);
        return answer(http::status::forbidden, "stewartctl: the WebSocket is for this server's own page\n");
      }
      if (shared_.clients.load() >= HmiServer::kMaxClients) {
        shared_.ws_refused.fetch_add(1);
        return answer(http::status::service_unavailable, "stewartctl: too many tabs open\n");
      }
      stream_.expires_never();
      const std::uint64_t id = shared_.next_id.fetch_add(1);
      auto tab = std::make_shared<Tab>(websocket::stream<beast::tcp_stream>(std::move(stream_)), id, shared_, tabs_);
      tabs_[id] = tab;
      tab->accept(request_);
      return;
    }
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      shared_.http_refused.fetch_add(1);
      return answer(http::status::method_not_allowed, "stewartctl: GET only\n");
    }
    const std::string file = resolve_path(target, shared_.config.web_root, shared_.config.vendor_root);
    struct stat st {};
    if (file.empty() || ::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > (16 << 20)) {
      shared_.http_refused.fetch_add(1);
      return answer(http::status::not_found, "stewartctl: no such page: " + path + "\n");
    }
    std::ifstream in(file, std::ios::binary);
    std::stringstream body;
    body << in.rdbuf();
    // The token becomes a cookie for the page's own requests (its scripts and its WebSocket).
    const std::string cookie = shared_.config.token.empty()
                                   ? ""
                                   : "stewart_token=" + shared_.config.token + "; HttpOnly; SameSite=Strict; Path=/";
    answer(http::status::ok, body.str(), content_type(file), cookie);
  }

  beast::tcp_stream stream_;
  Shared& shared_;
  Tabs& tabs_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

}  // namespace

struct HmiServer::Impl {
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  Shared shared;
  Tabs tabs;
  std::thread thread;
  std::uint16_t port = 0;
  std::string host;

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
      if (ec) return;
      std::make_shared<HttpConnection>(std::move(s), shared, tabs)->start();
      accept();
    });
  }
};

HmiServer::HmiServer() : impl_(std::make_unique<Impl>()) {}
HmiServer::~HmiServer() { stop(); }

bool HmiServer::start(const HmiServerConfig& config, std::string& error) {
  net::ip::address address;
  std::string host;
  std::uint16_t port = 0;
  if (!station::parse_listen_address(config.listen, "--listen", address, host, port, error)) return false;
  if (!address.is_loopback() && !config.allow_remote) {
    error = "--listen " + config.listen +
            " is not loopback: this page moves a machine; give --allow-remote to serve it "
            "to other hosts (with a token)";
    return false;
  }
  if (!address.is_loopback() && config.token.empty()) {
    error = "--allow-remote needs a token (none could be made)";
    return false;
  }
  impl_->shared.config = config;
  if (!station::listen_on(impl_->acceptor, tcp::endpoint(address, port), "--listen", config.listen, error))
    return false;
  impl_->port = impl_->acceptor.local_endpoint().port();
  impl_->host = address.is_v6() ? "[" + host + "]" : host;
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
  return true;
}

std::uint16_t HmiServer::port() const { return impl_->port; }

std::string HmiServer::url() const {
  std::string u = "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/";
  if (!impl_->shared.config.token.empty()) u += "?token=" + impl_->shared.config.token;
  return u;
}

void HmiServer::send(std::uint64_t client, const std::string& text, bool droppable) {
  if (!impl_->thread.joinable()) return;
  auto shared = std::make_shared<const std::string>(text);
  net::post(impl_->ioc, [this, client, shared, droppable] {
    const auto it = impl_->tabs.find(client);
    if (it != impl_->tabs.end()) it->second->offer(shared, droppable);
  });
}

void HmiServer::broadcast(const std::string& text, bool droppable) {
  if (!impl_->thread.joinable()) return;
  auto shared = std::make_shared<const std::string>(text);
  net::post(impl_->ioc, [this, shared, droppable] {
    const Tabs tabs = impl_->tabs;  // a failed write ends a tab, which edits the map
    for (const auto& t : tabs) t.second->offer(shared, droppable);
  });
}

void HmiServer::disconnect(std::uint64_t client) {
  if (!impl_->thread.joinable()) return;
  net::post(impl_->ioc, [this, client] {
    const auto it = impl_->tabs.find(client);
    if (it != impl_->tabs.end()) it->second->end();
  });
}

bool HmiServer::pop(HmiEvent& out) {
  std::lock_guard<std::mutex> lock(impl_->shared.inbox_mutex);
  if (impl_->shared.inbox.empty()) return false;
  out = std::move(impl_->shared.inbox.front());
  impl_->shared.inbox.pop_front();
  return true;
}

HmiServerStats HmiServer::stats() const {
  const Shared& s = impl_->shared;
  HmiServerStats r;
  r.clients = s.clients.load();
  r.http_requests = s.http_requests.load();
  r.http_refused = s.http_refused.load();
  r.ws_accepted = s.ws_accepted.load();
  r.ws_refused = s.ws_refused.load();
  r.sent = s.sent.load();
  r.dropped = s.dropped.load();
  r.inbox_dropped = s.inbox_dropped.load();
  return r;
}

void HmiServer::stop() {
  if (!impl_->thread.joinable()) return;
  net::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    const Tabs tabs = impl_->tabs;
    for (const auto& t : tabs) t.second->end();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  impl_->ioc.stop();
  impl_->thread.join();
}

}  // namespace stewart::hmi
