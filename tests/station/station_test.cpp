// The operator's side of the link, piece by piece: the serial transport over a pseudo-
// terminal, the session against a scripted platform (answers, garbage, lost frames), the
// restore plan's checks, PlotJuggler's datagrams on a loopback listener, and the MCAP
// reader on our writer's files, whole and damaged.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "record/mcap_reader.hpp"
#include "record/mcap_writer.hpp"
#include "model/geometry.hpp"
#include "live/foxglove_protocol.hpp"
#include "link/link_session.hpp"
#include "link/link_transport.hpp"
#include "link/param_client.hpp"
#include "live/plotjuggler.hpp"
#include "link/telemetry_view.hpp"
#include "live/foxglove_messages.hpp"

namespace stewart::station {
namespace {

// A platform in a box: what the session writes is kept, what it reads is queued.
class ScriptedTransport final : public Transport {
 public:
  bool write(const std::uint8_t* d, std::size_t n) override {
    written.insert(written.end(), d, d + n);
    return true;
  }
  long read(std::uint8_t* out, std::size_t size, int) override {
    const std::size_t n = std::min(size, inbox.size());
    std::copy(inbox.begin(), inbox.begin() + static_cast<std::ptrdiff_t>(n), out);
    inbox.erase(inbox.begin(), inbox.begin() + static_cast<std::ptrdiff_t>(n));
    return static_cast<long>(n);
  }
  const std::string& name() const override { return name_; }
  const std::string& error() const override { return name_; }
  void queue_payload(const std::uint8_t* p, std::size_t n) {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t len = protocol::encode_link_frame(p, n, frame, sizeof frame);
    inbox.insert(inbox.end(), frame, frame + len);
  }
  std::vector<std::uint8_t> written, inbox;
  std::string name_ = "scripted";
};

// The host's names for a frame are its view's list (telemetry_view.hpp): telemetry_json
// writes exactly those keys in that order, and the recordings' schema describes each.
TEST(TelemetryView, TheJsonAndTheSchemaHaveTheViewsKeysInOrder) {
  protocol::Telemetry t{};
  t.faults = 0x5U;
  const nlohmann::ordered_json j = telemetry_json(t);
  const nlohmann::ordered_json schema = nlohmann::ordered_json::parse(telemetry_schema());
  ASSERT_EQ(j.size(), std::size(kTelemetryView));
  ASSERT_EQ(schema["properties"].size(), std::size(kTelemetryView));
  std::size_t i = 0;
  auto prop = schema["properties"].begin();
  for (auto it = j.begin(); it != j.end(); ++it, ++prop, ++i) {
    const TelemetryViewField& f = kTelemetryView[i];
    EXPECT_EQ(it.key(), f.key);
    EXPECT_EQ(prop.key(), f.key);
    // The JSON type the view says is what telemetry_json writes.
    const std::string type = f.type;
    const nlohmann::ordered_json& v = it.value();
    const bool as_said = type == "integer"  ? v.is_number_integer()
                         : type == "string" ? v.is_string()
                         : type == "object" ? v.is_object()
                         : type == "array"  ? v.is_array()
                                            : false;
    EXPECT_TRUE(as_said) << f.key << " is not " << type;
    EXPECT_EQ(prop.value()["type"], type) << f.key;
  }
  EXPECT_EQ(schema["title"], "stewart.Telemetry");
}

// At an attach the platform answers the first heartbeat, then numbers a frame for no one
// before it adopts this end as its peer: not a loss of this end's.
TEST(LinkSession, CountsNoGapBeforeTheFirstTelemetry) {
  ScriptedTransport t;
  LinkSession s(t, nullptr);
  std::uint8_t p[protocol::kTelemetrySize];
  const protocol::Reply ack{protocol::MsgType::ack, 10, protocol::MsgType::heartbeat, 1, protocol::NackReason::none, 0};
  t.queue_payload(p, protocol::encode_reply(ack, p, sizeof p));
  for (const std::uint16_t seq : {std::uint16_t{12}, std::uint16_t{13}, std::uint16_t{15}}) {
    protocol::Telemetry tel{};
    tel.seq = seq;
    t.queue_payload(p, protocol::encode_telemetry(tel, p, sizeof p));
  }
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(s.poll(0));
  EXPECT_EQ(s.health().telemetry, 3U);
  EXPECT_EQ(s.health().telemetry_lost, 1U) << "11 was for no one; 14 was lost";
}

TEST(LinkSession, MatchesAnswersAndCountsWhatIsLostOrBroken) {
  ScriptedTransport t;
  LinkSession s(t, nullptr);
  // Telemetry 1, 2, then 5: two lost. Garbage between them: a CRC error, nothing else.
  for (const std::uint16_t seq : {std::uint16_t{1}, std::uint16_t{2}, std::uint16_t{5}}) {
    protocol::Telemetry tel{};
    tel.seq = seq;
    tel.mode = 2;
    std::uint8_t p[protocol::kTelemetrySize];
    t.queue_payload(p, protocol::encode_telemetry(tel, p, sizeof p));
    const std::uint8_t junk[] = {0x05, 0x11, 0x22, 0x33, 0x44, 0x00};
    t.inbox.insert(t.inbox.end(), junk, junk + sizeof junk);
  }
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(s.poll(0));
  EXPECT_EQ(s.health().telemetry, 3U);
  EXPECT_EQ(s.health().telemetry_lost, 2U);
  EXPECT_GE(s.health().frames.crc_errors + s.health().frames.malformed, 3U);
  EXPECT_EQ(s.telemetry().seq, 5);

  // A nack to another command's seq is not ours; the one to ours ends the wait.
  protocol::Command arm{};
  arm.type = protocol::MsgType::arm;
  std::uint16_t seq = 0;
  ASSERT_TRUE(s.send(arm, seq));
  const protocol::Reply wrong{protocol::MsgType::nack,       9,
                              protocol::MsgType::arm,        static_cast<std::uint16_t>(seq + 7),
                              protocol::NackReason::faulted, 0};
  const protocol::Reply right{protocol::MsgType::nack,          10,
                              protocol::MsgType::arm,           static_cast<std::uint16_t>(seq + 1),
                              protocol::NackReason::wrong_mode, 0};
  std::uint8_t p[32];
  t.queue_payload(p, protocol::encode_reply(wrong, p, sizeof p));
  t.queue_payload(p, protocol::encode_reply(right, p, sizeof p));
  const Outcome o = s.request(arm, 200);  // numbered seq + 1
  EXPECT_EQ(s.health().telemetry_lost, 2U + 3U) << "replies 9 and 10 after telemetry 5: 6, 7, 8 never came";
  EXPECT_EQ(o.kind, Outcome::Kind::nack);
  EXPECT_EQ(o.reason, protocol::NackReason::wrong_mode);
  EXPECT_NE(describe(o).find("not allowed in the current mode"), std::string::npos) << describe(o);
  // Nobody answers: a timeout, said as one.
  const Outcome none = s.request(arm, 30);
  EXPECT_EQ(none.kind, Outcome::Kind::timeout);
  EXPECT_EQ(describe(none), "no answer (timeout)");
}

TEST(LinkSession, KeepsTheTimingMessageAndTheStatusShowsIt) {
  ScriptedTransport t;
  LinkSession s(t, nullptr);
  protocol::Telemetry tel{};
  tel.seq = 1;
  std::uint8_t p[protocol::kTelemetrySize];
  t.queue_payload(p, protocol::encode_telemetry(tel, p, sizeof p));
  protocol::Timing m{};
  m.seq = 2;
  m.time_ms = 5000;
  m.tick_measured = 1;
  m.tick_late.count = 1000;
  m.tick_late.max_ns = 61'200;
  m.tick_late.bucket[4] = 600;  // 10-20 us
  m.tick_late.bucket[5] = 395;  // 20-50 us
  m.tick_late.bucket[6] = 5;    // 50-100 us
  m.slow_run.count = 499;
  m.slow_run.max_ns = 3'100'000;
  m.slow_run.bucket[10] = 499;  // 1-2 ms
  std::uint8_t q[protocol::kTimingSize];
  t.queue_payload(q, protocol::encode_timing(m, q, sizeof q));
  for (int k = 0; k < 3; ++k) s.poll(0);
  ASSERT_TRUE(s.have_timing());
  EXPECT_EQ(s.health().telemetry_lost, 0U) << "the timing message's seq counts as received";
  EXPECT_EQ(timing_summary(s.timing()),
            "tick late  p50 <= 20 us  p99 <= 50 us  max 61.2 us  (1000 ticks)\n"
            "slow step  p50 <= 2000 us  p99 <= 2000 us  max 3100.0 us  (499 steps)\n");
  const nlohmann::ordered_json j = timing_json(s.timing());
  EXPECT_EQ(j["tick_late"]["p99_le_us"], 50);
  EXPECT_EQ(j["tick_late"]["buckets"][5]["below_us"], 50);
  EXPECT_EQ(j["tick_late"]["buckets"][5]["count"], 395);
  EXPECT_TRUE(j["tick_late"]["buckets"][15]["below_us"].is_null());
  EXPECT_NE(status_text(s, {"scripted", false, false}).find("timing    tick late  p50 <= 20 us"), std::string::npos)
      << status_text(s, {"scripted", false, false});
  // A board that does not measure its tick says so, in words and as null.
  m.tick_measured = 0;
  m.tick_late = {};
  EXPECT_EQ(timing_summary(m).substr(0, 38), "tick late  not measured by this board\n");
  EXPECT_TRUE(timing_json(m)["tick_late"].is_null());
  EXPECT_NE(timing_table(m).find("< 2000 us"), std::string::npos);
}

TEST(SerialTransport, CarriesFramesOverAPseudoTerminal) {
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialTransport port;
  ASSERT_TRUE(port.open(name)) << port.error();
  const std::uint8_t out[] = {1, 2, 3, 0};
  ASSERT_TRUE(port.write(out, sizeof out));
  std::uint8_t got[8] = {};
  ASSERT_EQ(::read(master, got, sizeof got), 4);
  EXPECT_EQ(got[2], 3);
  const std::uint8_t in[] = {9, 8, 7};
  ASSERT_EQ(::write(master, in, sizeof in), 3);
  EXPECT_EQ(port.read(got, sizeof got, 500), 3);
  EXPECT_EQ(got[0], 9);
  EXPECT_EQ(port.read(got, sizeof got, 20), 0);  // nothing more: a timeout, not an error
  SerialTransport bad;
  EXPECT_FALSE(bad.open(name, 12345));
  EXPECT_NE(bad.error().find("baud"), std::string::npos);
  EXPECT_FALSE(bad.open("/dev/null"));
  EXPECT_NE(bad.error().find("not a serial port"), std::string::npos) << bad.error();
  close(slave);
  close(master);
}

TEST(Transport, HostPortIsCheckedWhole) {
  std::string host;
  std::uint16_t port = 0;
  EXPECT_TRUE(split_host_port("10.0.0.2:5005", host, port));
  EXPECT_EQ(host, "10.0.0.2");
  EXPECT_EQ(port, 5005);
  for (const char* bad : {"", "host", ":5005", "h:", "h:0", "h:65536", "h:12ab", "h:-1"}) {
    EXPECT_FALSE(split_host_port(bad, host, port)) << bad;
  }
  UdpTransport u;
  EXPECT_FALSE(u.open("nohostport"));
}

// What listens (a shared session, live cues): port 0 is one the kernel gives, a datagram sent
// there arrives, a port taken is refused with EADDRINUSE (the caller's hint), a name is not
// an address.
TEST(Transport, BoundSocketsListenOrSayWhyNot) {
  std::string error;
  const int fd = open_bound_udp("127.0.0.1", 0, error);
  ASSERT_GE(fd, 0) << error;
  const std::uint16_t port = bound_port(fd);
  EXPECT_GT(port, 0);
  const int to = open_connected_udp("127.0.0.1:" + std::to_string(port), false, error);
  ASSERT_GE(to, 0) << error;
  ASSERT_EQ(send(to, "cue", 3, 0), 3);
  char buf[8] = {};
  long n = -1;
  for (int k = 0; k < 100 && n < 0; ++k) {  // non-blocking: up to a second for loopback
    n = static_cast<long>(recv(fd, buf, sizeof buf, 0));
    if (n < 0) usleep(10000);
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(std::string(buf, 3), "cue");
  EXPECT_LT(open_bound_udp("127.0.0.1", port, error), 0);
  EXPECT_EQ(errno, EADDRINUSE);
  EXPECT_NE(error.find("cannot listen on 127.0.0.1:" + std::to_string(port)), std::string::npos) << error;
  EXPECT_LT(open_bound_udp("localhost", 0, error), 0);
  EXPECT_NE(error.find("not an IPv4 address"), std::string::npos) << error;
  close(to);
  close(fd);
}

std::vector<ParamRow> table() {
  ParamRow a;
  a.id = 70;
  a.name = "link_loss_timeout_ms";
  a.integer = true;
  a.modes = 0x3F;
  a.value = 500;
  a.min = 100;
  a.max = 5000;
  ParamRow b;
  b.id = 3;
  b.name = "kv";
  b.modes = 0;  // read-only
  b.value = 2.5;
  b.min = 0;
  b.max = 10;
  return {a, b};
}

TEST(ParamRestore, ChecksEverythingBeforeAnythingIsSent) {
  const std::vector<ParamRow> rows = table();
  std::vector<RestoreStep> steps;
  std::vector<std::string> problems;
  const nlohmann::ordered_json good = backup_json(rows);
  EXPECT_EQ(good["params"].size(), 1U) << "read-only rows are not backed up";
  nlohmann::ordered_json changed = good;
  changed["params"]["link_loss_timeout_ms"] = 800;
  ASSERT_TRUE(plan_restore(changed, rows, steps, problems));
  ASSERT_EQ(steps.size(), 1U);
  EXPECT_EQ(steps[0].value, 800);
  ASSERT_TRUE(plan_restore(good, rows, steps, problems));
  EXPECT_TRUE(steps.empty()) << "nothing to change";

  nlohmann::ordered_json bad = good;
  bad["params"]["link_loss_timeout_ms"] = 800.5;  // not an integer
  bad["params"]["nonsense"] = 1;
  bad["params"]["kv"] = 3.0;  // read-only, and different
  EXPECT_FALSE(plan_restore(bad, rows, steps, problems));
  EXPECT_EQ(problems.size(), 3U);
  EXPECT_TRUE(steps.empty());
  for (const char* text :
       {R"({"format":"other","version":1,"params":{}})", R"({"format":"stewart-params","version":2,"params":{}})",
        R"({"format":"stewart-params","version":1})", R"([1,2])",
        R"({"format":"stewart-params","version":1,"params":{"link_loss_timeout_ms":"800"}})",
        R"({"format":"stewart-params","version":1,"params":{"link_loss_timeout_ms":99999}})"}) {
    EXPECT_FALSE(plan_restore(nlohmann::ordered_json::parse(text), rows, steps, problems)) << text;
    EXPECT_FALSE(problems.empty()) << text;
  }
}

TEST(PlotJuggler, FlatNumbersUnderTwoKilobytesOnALoopbackListener) {
  protocol::Telemetry t{};
  t.time_ms = 12345;
  for (int i = 0; i < 12; ++i) t.estimate[i] = -1234.5678F;
  for (int i = 0; i < 6; ++i) t.duty_q15[i] = -32768;
  t.estimate[4] = std::numeric_limits<float>::quiet_NaN();  // left out, JSON has no NaN
  const std::string j = plotjuggler_json(t);
  ASSERT_LT(j.size(), kPlotJugglerMaxDatagram);
  const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse(j);
  EXPECT_DOUBLE_EQ(parsed["timestamp"].get<double>(), 12.345);
  EXPECT_EQ(parsed.count("pose/pitch_rad"), 0U);
  EXPECT_DOUBLE_EQ(parsed["duty/1"].get<double>(), -1.0);
  for (const auto& [k, v] : parsed.items()) EXPECT_TRUE(v.is_number()) << k;

  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  PlotJugglerSink sink;
  std::string error;
  ASSERT_TRUE(sink.open("127.0.0.1:" + std::to_string(ntohs(a.sin_port)), error)) << error;
  sink.send(t);
  char buf[4096];
  const ssize_t n = recv(fd, buf, sizeof buf, 0);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)), j);
  close(fd);
  EXPECT_FALSE(sink.open("nowhere", error));
}

TEST(FoxgloveProtocol, SubprotocolsFramesAndSubscriptions) {
  EXPECT_EQ(choose_subprotocol("foxglove.sdk.v1, foxglove.websocket.v1"), kFoxgloveSubprotocol);
  EXPECT_EQ(choose_subprotocol("foxglove.sdk.v1"), kFoxgloveSdkSubprotocol);
  EXPECT_EQ(choose_subprotocol("something.else,foxglove.websocket.v2"), "");
  // Message Data: 0x01, subscription u32 LE, timestamp u64 LE, payload.
  const std::string m = message_data(0x04030201U, 0x0807060504030201ULL, "hi");
  ASSERT_EQ(m.size(), 15U);
  EXPECT_EQ(static_cast<unsigned char>(m[0]), 0x01);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(static_cast<unsigned char>(m[1 + i]), i + 1);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<unsigned char>(m[5 + i]), i + 1);
  EXPECT_EQ(m.substr(13), "hi");

  const std::vector<FoxgloveChannel> ch = {{1, "/telemetry", "json", "t", "{}", "jsonschema"},
                                           {2, "/tf", "json", "f", "{}", "jsonschema"}};
  FoxgloveSubscriptions subs;
  auto r = subs.apply(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":9}]})", ch);
  EXPECT_TRUE(r.changed);
  ASSERT_EQ(r.errors.size(), 1U) << "channel 9 was never advertised";
  std::uint32_t id = 0;
  EXPECT_TRUE(subs.subscription_for(1, id));
  EXPECT_EQ(id, 7U);
  r = subs.apply(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2}]})", ch);
  EXPECT_FALSE(r.changed) << "an id already in use";
  EXPECT_FALSE(subs.subscription_for(2, id));
  r = subs.apply(R"({"op":"unsubscribe","subscriptionIds":[7, 99]})", ch);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(r.errors.size(), 1U);
  EXPECT_FALSE(subs.subscription_for(1, id));
  for (const char* bad : {"", "[]", "{}", R"({"op":1})", R"({"op":"advertise","channels":[]})", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"}) {
    EXPECT_FALSE(subs.apply(bad, ch).errors.empty()) << bad;
    EXPECT_EQ(subs.size(), 0U) << bad;
  }
  EXPECT_FALSE(subs.apply(std::string(kFoxgloveMaxClientMessage + 1, ' '), ch).errors.empty());
}

class Collect final : public record::McapVisitor {
 public:
  void on_channel(const record::McapChannel& c) override { topics.push_back(c.topic); }
  bool on_message(const record::McapMessage& m) override {
    payloads.emplace_back(reinterpret_cast<const char*>(m.data), m.size);
    return true;
  }
  std::vector<std::string> topics, payloads;
};

TEST(McapReader, ReadsOurFilesAndRefusesDamagedOnes) {
  const std::string path = testing::TempDir() + "reader.mcap";
  record::McapWriter w;
  ASSERT_TRUE(w.open(path, "", "test", 256));  // small chunks: several of them
  const std::uint16_t ch = w.add_channel(0, "/raw", "stewart.link-bytes");
  for (std::uint32_t i = 0; i < 100; ++i)
    ASSERT_TRUE(w.write(ch, i, i * 1000, i * 1000, "message " + std::to_string(i)));
  ASSERT_TRUE(w.close());
  Collect c;
  std::string error;
  ASSERT_TRUE(record::read_mcap(path, c, error)) << error;
  ASSERT_EQ(c.payloads.size(), 100U);
  EXPECT_EQ(c.payloads[99], "message 99");
  EXPECT_EQ(c.topics.at(0), "/raw");

  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::vector<char> bytes(1 << 16);
  bytes.resize(std::fread(bytes.data(), 1, bytes.size(), f));
  std::fclose(f);
  const auto rewrite = [&](const std::vector<char>& b) {
    std::FILE* g = std::fopen(path.c_str(), "wb");
    std::fwrite(b.data(), 1, b.size(), g);
    std::fclose(g);
  };
  std::vector<char> flipped = bytes;
  flipped[200] ^= 0x40;  // inside the first chunk's records
  rewrite(flipped);
  Collect d;
  EXPECT_FALSE(record::read_mcap(path, d, error));
  EXPECT_NE(error.find("damaged"), std::string::npos) << error;
  rewrite(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)));
  Collect e;
  EXPECT_FALSE(record::read_mcap(path, e, error));
  EXPECT_NE(error.find("cut short"), std::string::npos) << error;
  rewrite(std::vector<char>{'n', 'o', 't'});
  EXPECT_FALSE(record::read_mcap(path, e, error));
  EXPECT_NE(error.find("not an MCAP"), std::string::npos) << error;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace stewart::station
