#include "live/foxglove_server.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "live/tcp_listen.hpp"

namespace stewart::station {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

struct Counters {
  std::atomic<std::uint32_t> clients{0};
  std::atomic<std::uint64_t> accepted{0}, refused{0}, sent{0}, dropped{0}, client_errors{0};
};

// One client, on the server's thread only.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const std::vector<FoxgloveChannel>& channels, Counters& counters,
          std::set<std::shared_ptr<Session>>& sessions)
      : ws_(std::move(socket)), channels_(channels), counters_(counters), sessions_(sessions) {}

  void start() {
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    http::async_read(beast::get_lowest_layer(ws_), buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  // A message for `channel`, if this client subscribed to it.
  void offer(std::uint32_t channel, std::uint64_t ts, const std::shared_ptr<const std::string>& payload) {
    std::uint32_t sub = 0;
    if (!open_ || !subs_.subscription_for(channel, sub)) return;
    if (queue_.size() >= FoxgloveServer::kQueueLimit) {
      counters_.dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    counters_.sent.fetch_add(1, std::memory_order_relaxed);
    queue_.push_back(Out{std::make_shared<const std::string>(message_data(sub, ts, *payload)), false});
    write_next();
  }

  void close() {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  struct Out {
    std::shared_ptr<const std::string> bytes;
    bool text;
  };

  void on_request(beast::error_code ec) {
    if (ec) return end();
    const std::string protocol = choose_subprotocol(std::string(request_[http::field::sec_websocket_protocol]));
    if (!websocket::is_upgrade(request_) || protocol.empty()) {
      // Not a client of ours: a plain HTTP answer that says what this port is.
      counters_.refused.fetch_add(1, std::memory_order_relaxed);
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, request_.version());
      res->set(http::field::content_type, "text/plain");
      res->body() = std::string("stewartctl: a Foxglove WebSocket server; connect with the subprotocol ") +
                    kFoxgloveSubprotocol + "\n";
      res->prepare_payload();
      http::async_write(beast::get_lowest_layer(ws_), *res,
                        [self = shared_from_this(), res](beast::error_code, std::size_t) { self->end(); });
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([protocol](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, protocol);
      res.set(http::field::server, "stewartctl");
    }));
    ws_.read_message_max(kFoxgloveMaxClientMessage);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) return end();
    open_ = true;
    counters_.accepted.fetch_add(1, std::memory_order_relaxed);
    counters_.clients.fetch_add(1, std::memory_order_relaxed);
    counted_ = true;
    send_text(server_info_json("stewartctl", std::to_string(reinterpret_cast<std::uintptr_t>(this))));
    send_text(advertise_json(channels_));
    read();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return end();  // closed, broken framing, too large, or the keep-alive ran out
    if (!ws_.got_text()) {
      counters_.client_errors.fetch_add(1, std::memory_order_relaxed);
      send_text(status_json(2, "binary client messages are not supported (no client publishing)"));
    } else {
      const FoxgloveSubscriptions::Result r = subs_.apply(beast::buffers_to_string(in_.data()), channels_);
      for (const std::string& e : r.errors) {
        counters_.client_errors.fetch_add(1, std::memory_order_relaxed);
        send_text(status_json(2, e));
      }
    }
    in_.consume(in_.size());
    read();
  }

  void send_text(const std::string& s) {
    // Control answers go out even when data is being dropped, but still bounded.
    if (queue_.size() >= 2 * FoxgloveServer::kQueueLimit) return;
    queue_.push_back(Out{std::make_shared<const std::string>(s), true});
    write_next();
  }

  void write_next() {
    if (writing_ || queue_.empty() || !open_) return;
    writing_ = true;
    ws_.text(queue_.front().text);
    ws_.async_write(net::buffer(*queue_.front().bytes), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (!self->queue_.empty()) self->queue_.pop_front();
      if (ec) return self->end();
      self->write_next();
    });
  }

  void end() {
    if (counted_) counters_.clients.fetch_sub(1, std::memory_order_relaxed);
    counted_ = false;
    open_ = false;
    // The frame being written stays alive until its handler runs; the rest can go.
    if (writing_ && !queue_.empty()) {
      queue_.erase(queue_.begin() + 1, queue_.end());
    } else {
      queue_.clear();
    }
    close();
    sessions_.erase(shared_from_this());
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_, in_;
  http::request<http::string_body> request_;
  const std::vector<FoxgloveChannel>& channels_;
  Counters& counters_;
  std::set<std::shared_ptr<Session>>& sessions_;
  FoxgloveSubscriptions subs_;
  std::deque<Out> queue_;
  bool writing_ = false, open_ = false, counted_ = false;
};

}  // namespace

struct FoxgloveServer::Impl {
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::vector<FoxgloveChannel> channels;
  std::set<std::shared_ptr<Session>> sessions;
  Counters counters;
  std::thread thread;
  std::uint16_t port = 0;

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
      if (ec) return;  // the acceptor was closed
      auto session = std::make_shared<Session>(std::move(s), channels, counters, sessions);
      sessions.insert(session);
      session->start();
      accept();
    });
  }
};

FoxgloveServer::FoxgloveServer() : impl_(std::make_unique<Impl>()) {}
FoxgloveServer::~FoxgloveServer() { stop(); }

bool FoxgloveServer::start(const std::string& where, const std::vector<FoxgloveChannel>& channels, std::string& error) {
  net::ip::address address;
  std::string host;
  std::uint16_t port = 0;
  if (!parse_listen_address(where, "--foxglove", address, host, port, error)) return false;
  impl_->channels = channels;
  if (!listen_on(impl_->acceptor, tcp::endpoint(address, port), "--foxglove", where, error)) return false;
  impl_->port = impl_->acceptor.local_endpoint().port();
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
  return true;
}

std::uint16_t FoxgloveServer::port() const { return impl_->port; }

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload) {
  if (!impl_->thread.joinable()) return;
  auto shared = std::make_shared<const std::string>(payload);
  net::post(impl_->ioc, [this, channel_id, timestamp_ns, shared] {
    for (const auto& s : impl_->sessions) s->offer(channel_id, timestamp_ns, shared);
  });
}

FoxgloveStats FoxgloveServer::stats() const {
  const Counters& c = impl_->counters;
  FoxgloveStats s;
  s.clients = c.clients.load();
  s.accepted = c.accepted.load();
  s.refused = c.refused.load();
  s.sent = c.sent.load();
  s.dropped = c.dropped.load();
  s.client_errors = c.client_errors.load();
  return s;
}

void FoxgloveServer::stop() {
  if (!impl_->thread.joinable()) return;
  net::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    const auto sessions = impl_->sessions;  // close() ends them, which edits the set
    for (const auto& s : sessions) s->close();
  });
  // Bounded: a moment for the closes to go out; whatever a client has not read is abandoned.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  impl_->ioc.stop();
  impl_->thread.join();
}

}  // namespace stewart::station
