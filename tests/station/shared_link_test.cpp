// The shared session (shared/shared_link.hpp) over a serial link: serve's session on one end
// of a pseudo-terminal, a scripted platform on the other, and clients on the loopback
// endpoint. What the clients get is what the twin's end-to-end test (python/tests/
// test_shared.py) shows over UDP: the relay does not care what its link is.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

#include "link/link_session.hpp"
#include "link/link_transport.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "shared/shared_link.hpp"

namespace stewart::station {
namespace {

using protocol::MsgType;
using protocol::NackReason;

std::vector<std::uint8_t> framed(const std::uint8_t* payload, std::size_t n) {
  std::uint8_t f[protocol::kLinkMaxFrame];
  const std::size_t len = protocol::encode_link_frame(payload, n, f, sizeof f);
  return {f, f + len};
}

// The platform's end of the line: answers every command with an ack (a param_get with its
// value first), numbering all it sends from one counter, and sends telemetry when told.
struct ScriptedPlatform {
  int fd = -1;
  std::uint16_t seq = 1;
  protocol::LinkDecoder decoder;
  std::vector<protocol::Command> received;

  void send(const std::uint8_t* payload, std::size_t n) {
    const std::vector<std::uint8_t> f = framed(payload, n);
    ASSERT_EQ(::write(fd, f.data(), f.size()), static_cast<ssize_t>(f.size()));
  }
  void telemetry(std::uint32_t time_ms, bool lose = false) {
    protocol::Telemetry t{};
    t.seq = seq++;
    t.time_ms = time_ms;
    t.mode = 2;        // idle
    if (lose) return;  // numbered, never sent: lost on the way
    std::uint8_t p[protocol::kLinkMaxPayload];
    send(p, protocol::encode_telemetry(t, p, sizeof p));
  }
  void answer() {
    std::uint8_t buf[1024];
    for (;;) {
      pollfd pfd{fd, POLLIN, 0};
      if (::poll(&pfd, 1, 0) <= 0) return;
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) return;
      decoder.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* p, std::size_t m) {
        protocol::Command c{};
        ASSERT_EQ(protocol::decode_command(p, m, c), protocol::LinkDecode::ok) << "serve sends what it was sent";
        received.push_back(c);
        std::uint8_t out[protocol::kLinkMaxPayload];
        if (c.type == MsgType::param_get) {
          protocol::ParamValue v{};
          v.seq = seq++;
          v.command_seq = c.seq;
          v.id = c.param_id;
          v.value = 250.0;
          send(out, protocol::encode_param_value(v, out, sizeof out));
        }
        protocol::Reply r{};
        r.type = MsgType::ack;
        r.seq = seq++;
        r.command = c.type;
        r.command_seq = c.seq;
        send(out, protocol::encode_reply(r, out, sizeof out));
      });
    }
  }
};

// A client of the shared session written against the protocol: its own socket and numbers.
struct Client {
  int fd = -1;
  std::uint16_t seq = 0;
  protocol::LinkDecoder decoder;
  std::vector<std::vector<std::uint8_t>> got;  // payloads

  explicit Client(std::uint16_t port) {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  ~Client() { close(fd); }
  std::uint16_t send(protocol::Command c) {
    c.seq = ++seq;
    std::uint8_t p[protocol::kLinkMaxPayload];
    send_raw(p, protocol::encode_command(c, p, sizeof p));
    return c.seq;
  }
  void send_raw(const std::uint8_t* p, std::size_t n) {
    const std::vector<std::uint8_t> f = framed(p, n);
    ::send(fd, f.data(), f.size(), 0);
  }
  void read() {
    std::uint8_t buf[2048];
    for (ssize_t n; (n = recv(fd, buf, sizeof buf, 0)) > 0;) {
      decoder.feed(buf, static_cast<std::size_t>(n),
                   [&](const std::uint8_t* p, std::size_t m) { got.emplace_back(p, p + m); });
    }
  }
  // The reply to command `s`, or a reply of type none.
  protocol::Reply reply_to(std::uint16_t s) const {
    for (const auto& p : got) {
      protocol::Reply r{};
      if (protocol::decode_reply(p.data(), p.size(), r) == protocol::LinkDecode::ok && r.command_seq == s) return r;
    }
    return protocol::Reply{};
  }
  std::vector<std::uint16_t> telemetry_seqs() const {
    std::vector<std::uint16_t> out;
    for (const auto& p : got) {
      protocol::Telemetry t{};
      if (protocol::decode_telemetry(p.data(), p.size(), t) == protocol::LinkDecode::ok) out.push_back(t.seq);
    }
    return out;
  }
};

class SharedOverSerial : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[128];
    ASSERT_EQ(openpty(&platform.fd, &slave, name, nullptr, nullptr), 0);
    ASSERT_TRUE(serial.open(name)) << serial.error();
    std::string error;
    ASSERT_TRUE(shared.open("127.0.0.1:0", error)) << error;
    session.set_telemetry_sink(
        [](const protocol::Telemetry& t, void* ctx) { static_cast<SharedLink*>(ctx)->on_telemetry(t); }, &shared);
  }
  void TearDown() override {
    close(slave);
    close(platform.fd);
  }
  // A few rounds of everyone's work: the clients' datagrams, serve, the line, the platform.
  void pump(std::vector<Client*> clients, int rounds = 20) {
    for (int k = 0; k < rounds; ++k) {
      shared.step();
      platform.answer();
      session.poll(1);
      shared.step();
      for (Client* c : clients) c->read();
    }
  }

  ScriptedPlatform platform;
  int slave = -1;
  SerialTransport serial;
  LinkSession session{serial, nullptr};
  ControlArbiter arbiter;
  SharedLink shared{session, arbiter};
};

TEST_F(SharedOverSerial, EveryClientGetsEveryFrameRenumberedAndCountsWhatWasLostBeforeServe) {
  Client a(shared.port()), b(shared.port());
  const std::uint16_t ha = a.send(protocol::make_command(MsgType::heartbeat));
  const std::uint16_t hb = b.send(protocol::make_command(MsgType::heartbeat));
  pump({&a, &b});
  EXPECT_EQ(a.reply_to(ha).type, MsgType::ack) << "serve answers heartbeats itself";
  EXPECT_EQ(b.reply_to(hb).type, MsgType::ack);
  EXPECT_EQ(shared.clients(), 2U);
  EXPECT_TRUE(platform.received.empty()) << "a client's heartbeat is not the platform's business";
  for (std::uint32_t k = 0; k < 40; ++k) {
    platform.telemetry(k * 10, k == 20);
    pump({&a, &b}, 2);
  }
  for (const Client* c : {&a, &b}) {
    const std::vector<std::uint16_t> seqs = c->telemetry_seqs();
    ASSERT_EQ(seqs.size(), 39U);
    int gaps = 0;
    for (std::size_t i = 1; i < seqs.size(); ++i) gaps += seqs[i] - seqs[i - 1] - 1;
    EXPECT_EQ(gaps, 1) << "the frame lost before serve is a gap in each client's numbers";
    EXPECT_EQ(seqs.front(), 2) << "after the heartbeat's ack: the client's own numbering";
  }
}

TEST_F(SharedOverSerial, CommandsGoThroughFromTheOneInControlAnswersUnderTheClientsNumbers) {
  Client a(shared.port()), b(shared.port());
  a.send(protocol::make_command(MsgType::heartbeat));
  b.send(protocol::make_command(MsgType::heartbeat));
  pump({&a, &b});
  // A's first command that needs control takes it and goes to the platform.
  a.seq = 76;
  const std::uint16_t hold_a = a.send(protocol::make_command(MsgType::hold));
  pump({&a, &b});
  ASSERT_EQ(platform.received.size(), 1U);
  EXPECT_EQ(platform.received[0].type, MsgType::hold);
  EXPECT_EQ(a.reply_to(hold_a).type, MsgType::ack);
  EXPECT_EQ(a.reply_to(hold_a).command, MsgType::hold);
  // B is refused here and the platform hears nothing of it.
  const std::uint16_t hold_b = b.send(protocol::make_command(MsgType::hold));
  pump({&a, &b});
  EXPECT_EQ(b.reply_to(hold_b).type, MsgType::nack);
  EXPECT_EQ(b.reply_to(hold_b).reason, NackReason::not_in_control);
  EXPECT_EQ(platform.received.size(), 1U);
  // Reading a parameter and disarming are anyone's: the value comes back under B's number.
  protocol::Command get = protocol::make_command(MsgType::param_get);
  get.param_id = 7;
  const std::uint16_t get_b = b.send(get);
  const std::uint16_t disarm_b = b.send(protocol::make_command(MsgType::disarm));
  pump({&a, &b});
  EXPECT_EQ(b.reply_to(get_b).type, MsgType::ack);
  EXPECT_EQ(b.reply_to(disarm_b).type, MsgType::ack);
  bool value = false;
  for (const auto& p : b.got) {
    protocol::ParamValue v{};
    if (protocol::decode_param_value(p.data(), p.size(), v) == protocol::LinkDecode::ok) {
      value = v.command_seq == get_b && v.id == 7 && v.value == 250.0;
    }
  }
  EXPECT_TRUE(value) << "the param_value, before the ack, under B's number";
  ASSERT_EQ(platform.received.size(), 3U);
  // A plain take is refused; a take-over passes control, and A is refused from then on.
  protocol::Command take = protocol::make_command(MsgType::take_control);
  const std::uint16_t take_plain = b.send(take);
  take.take_over = 1;
  const std::uint16_t take_over = b.send(take);
  pump({&a, &b});
  EXPECT_EQ(b.reply_to(take_plain).reason, NackReason::not_in_control);
  EXPECT_EQ(b.reply_to(take_over).type, MsgType::ack);
  const std::uint16_t arm_a = a.send(protocol::make_command(MsgType::arm));
  pump({&a, &b});
  EXPECT_EQ(a.reply_to(arm_a).reason, NackReason::not_in_control);
  EXPECT_EQ(platform.received.size(), 3U) << "take_control is serve's, never the platform's";
}

TEST_F(SharedOverSerial, BadInputIsRefusedInWordsAndReachesNothing) {
  Client c(shared.port());
  c.send(protocol::make_command(MsgType::heartbeat));
  pump({&c});
  // A goto two bytes short: bad_length under its own number.
  protocol::Command g = protocol::make_command(MsgType::goto_pose);
  g.seq = 40;
  std::uint8_t p[protocol::kLinkMaxPayload];
  const std::size_t n = protocol::encode_command(g, p, sizeof p);
  c.send_raw(p, n - 2);
  // A type that is no command, a version from elsewhere, a flag out of range, a key.
  const std::uint8_t telemetry_type[] = {0x90, protocol::kLinkVersion, 41, 0};
  c.send_raw(telemetry_type, sizeof telemetry_type);
  std::uint8_t old_version[8];
  protocol::Command arm = protocol::make_command(MsgType::arm);
  arm.seq = 42;
  const std::size_t an = protocol::encode_command(arm, old_version, sizeof old_version);
  old_version[1] = protocol::kLinkVersion - 1;
  c.send_raw(old_version, an);
  protocol::Command take = protocol::make_command(MsgType::take_control);
  take.take_over = 9;
  const std::uint16_t take_seq = c.send(take);
  const std::uint16_t key_seq = c.send(protocol::make_command(MsgType::provision_key));
  // Noise that is no frame at all.
  const std::uint8_t noise[] = {3, 1, 1, 0, 7, 7, 7, 7, 0};
  ::send(c.fd, noise, sizeof noise, 0);
  pump({&c});
  EXPECT_EQ(c.reply_to(40).reason, NackReason::bad_length);
  EXPECT_EQ(c.reply_to(41).reason, NackReason::unknown_type);
  EXPECT_EQ(c.reply_to(42).reason, NackReason::bad_version);
  EXPECT_EQ(c.reply_to(take_seq).reason, NackReason::bad_argument);
  EXPECT_EQ(c.reply_to(key_seq).reason, NackReason::not_local);
  EXPECT_TRUE(platform.received.empty());
  EXPECT_EQ(arbiter.controller(), 0U) << "nothing refused took control";
  ASSERT_EQ(shared.stats().size(), 1U);
  EXPECT_EQ(shared.stats()[0].malformed, 3U);
}

TEST(SharedLinkOpen, OnlyLoopbackAndAFreePort) {
  UdpTransport unopened;
  LinkSession session{unopened, nullptr};
  ControlArbiter arbiter;
  SharedLink a(session, arbiter), b(session, arbiter);
  std::string error;
  EXPECT_FALSE(a.open("0.0.0.0:0", error));
  EXPECT_NE(error.find("loopback"), std::string::npos) << error;
  EXPECT_FALSE(a.open("localhost", error));
  EXPECT_FALSE(a.open("host:0", error));
  ASSERT_TRUE(a.open("127.0.0.1:0", error)) << error;
  EXPECT_FALSE(b.open(a.address(), error)) << "the port is taken";
  EXPECT_NE(error.find("another serve"), std::string::npos) << error;
}

}  // namespace
}  // namespace stewart::station
