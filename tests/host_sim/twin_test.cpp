// The real-time twin driven over UDP by a small client, as an operator's tool would drive
// the board: the key provisioned locally at start, then connect, set and save a parameter
// (and find it in the file), calibrate the twin's miscalibrated pots (and find the result in
// the file), arm, goto_pose, run the step, lose the heartbeat; each effect seen in the
// telemetry that comes back. An unsigned sender on another socket is refused, counted, and
// gets nothing back. Real time: about 30 s, most of it the calibration.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "param_file.hpp"
#include "params/param_table.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "runtime/param_store.hpp"
#include "sil/realtime_twin.hpp"
#include "link/command_signer.hpp"
#include "udp.hpp"

namespace stewart::sim {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using Clock = std::chrono::steady_clock;

constexpr std::uint8_t kKey[protocol::kKeySize] = {0xa1, 0xb2, 0xc3, 0xd4, 0xe5, 0xf6, 0x07, 0x18, 0x29, 0x3a, 0x4b,
                                                   0x5c, 0x6d, 0x7e, 0x8f, 0x90, 0x01, 0x12, 0x23, 0x34, 0x45, 0x56,
                                                   0x67, 0x78, 0x89, 0x9a, 0xab, 0xbc, 0xcd, 0xde, 0xef, 0xf0};

// What an operator's tool does, in miniature: signs, sends, collects replies and telemetry.
class Client {
 public:
  Client(std::uint16_t port, bool sign) : signer_(kKey, 1, 0), sign_(sign) {
    const char* error = "";
    connected_ = udp_.connect("127.0.0.1", port, error);
  }
  bool connected() const { return connected_; }

  std::uint16_t send(protocol::Command c) {
    c.seq = seq_++;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    const std::size_t n = sign_ ? signer_.encode(c, station::CommandSigner::wall_stamp(), payload, sizeof payload)
                                : protocol::encode_command(c, payload, sizeof payload);
    if (recording) tape.emplace_back(payload, payload + n);
    send_raw(payload, n);
    return c.seq;
  }
  void send_raw(const std::uint8_t* payload, std::size_t n) {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    udp_.write(frame, protocol::encode_link_frame(payload, n, frame, sizeof frame));
  }
  // Receives for up to `ms`, sending a heartbeat every 200 ms while `heartbeats`.
  void pump(int ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(ms);
    while (Clock::now() < end) {
      if (heartbeats && Clock::now() >= next_heartbeat_) {
        send(protocol::make_command(MsgType::heartbeat));
        next_heartbeat_ = Clock::now() + std::chrono::milliseconds(200);
      }
      std::uint8_t buf[2048];
      const long n = udp_.receive(buf, sizeof buf, 5);
      if (n <= 0) continue;
      decoder_.feed(buf, static_cast<std::size_t>(n), [this](const std::uint8_t* p, std::size_t len) {
        protocol::Reply r{};
        protocol::Telemetry t{};
        protocol::ParamValue v{};
        // The platform's session, from every reply and telemetry frame, as docs/protocol.md says.
        if (protocol::decode_reply(p, len, r) == protocol::LinkDecode::ok) {
          replies.push_back(r);
          signer_.set_session(r.session);
        }
        if (protocol::decode_telemetry(p, len, t) == protocol::LinkDecode::ok) {
          last = t;
          ++telemetry;
          signer_.set_session(t.session);
        }
        if (protocol::decode_param_value(p, len, v) == protocol::LinkDecode::ok) values.push_back(v);
      });
    }
  }
  // Sends and waits (up to 2 s) for the reply to it; refused for another boot's session, sent
  // once more, signed for the session the refusal carried.
  protocol::Reply command(protocol::Command c, bool resend = true) {
    const std::uint16_t seq = send(c);
    for (int k = 0; k < 100; ++k) {
      pump(20);
      for (const protocol::Reply& r : replies) {
        if (r.command_seq != seq || r.command != c.type) continue;
        if (resend && r.reason == NackReason::other_session) return command(c, false);
        return r;
      }
    }
    return protocol::Reply{MsgType::telemetry, 0, MsgType::telemetry, 0, NackReason::none, 0};
  }
  // Pumps until `pred(last)` holds (true) or `ms` pass (false).
  template <class Pred>
  bool wait_for(Pred pred, int ms) {
    for (int k = 0; k < ms / 20; ++k) {
      pump(20);
      if (telemetry > 0 && pred(last)) return true;
    }
    return false;
  }

  bool heartbeats = true;
  bool recording = false;  // keeps every payload sent, as anyone on the network can
  std::vector<std::vector<std::uint8_t>> tape;
  std::vector<protocol::Reply> replies;
  std::vector<protocol::ParamValue> values;
  protocol::Telemetry last{};
  int telemetry = 0;

 private:
  bsp::myrio::UdpPort udp_;
  station::CommandSigner signer_;
  bool sign_;
  bool connected_ = false;
  std::uint16_t seq_ = 1;
  protocol::LinkDecoder decoder_;
  Clock::time_point next_heartbeat_ = Clock::now();
};

// The twin's parameter file, read as the myRIO shell reads it and loaded into `store`.
void load_param_file(const std::string& path, runtime::ParamStore& store, runtime::KeyRecord& key) {
  std::uint8_t image[runtime::ParamStore::kImageMax];
  std::size_t n = 0;
  const char* error = "";
  ASSERT_EQ(bsp::myrio::read_param_file(path.c_str(), image, sizeof image, n, error), bsp::myrio::ParamFileRead::ok)
      << error;
  std::uint32_t seq = 0;
  ASSERT_EQ(store.load_image(image, n, key, seq), runtime::ImageLoad::ok);
}

struct Twin {
  std::atomic<std::uint16_t> port{0};
  volatile std::sig_atomic_t stop = 0;
  TwinStats stats;
  std::thread thread;

  // Starts it; false if it did not come up.
  bool start(const SilConfig& sim, const TwinConfig& cfg) {
    thread = std::thread([this, sim, cfg] {
      stats = run_twin(
          sim, cfg, stop, [](std::uint16_t p, void* ctx) { static_cast<Twin*>(ctx)->port.store(p); }, this);
    });
    for (int k = 0; k < 500 && port.load() == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return port.load() != 0;
  }
  // What SIGINT does to stewart_sim --realtime.
  void halt() {
    stop = 1;
    if (thread.joinable()) thread.join();
  }
};

// The attack, as someone on the lab's network would make it: record a signed session
// on the twin, power-cycle it (the same parameter file), send the recording again.
TEST(Twin, ASessionRecordedBeforeARestartIsRefusedAfterIt) {
  char dir_template[] = "/tmp/stewart_twin_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string params_file = dir + "/params.bin";
  SilConfig sim;  // --pot-error off
  sim.sensors.pot_offset_max_codes = 0.0;
  sim.sensors.pot_span_error_max = 0.0;
  TwinConfig cfg;
  cfg.port = 0;
  cfg.params_file = params_file;

  std::vector<std::vector<std::uint8_t>> tape;
  float z_home = 0.0F;
  {
    Twin first;
    ASSERT_TRUE(first.start(sim, cfg)) << first.stats.error;
    Client c(first.port.load(), true);
    // Provisioned over loopback, as over the Zynq's serial cable.
    protocol::Command prov = protocol::make_command(MsgType::provision_key);
    prov.key_id = 1;
    for (std::size_t i = 0; i < protocol::kKeySize; ++i) prov.key[i] = kKey[i];
    prov.salt = 0x5a17ULL;
    c.heartbeats = false;
    EXPECT_EQ(c.command(prov).type, MsgType::ack);
    c.heartbeats = true;
    c.recording = true;
    ASSERT_TRUE(c.wait_for([](const protocol::Telemetry& t) { return t.mode == 2; }, 4000)) << "IDLE";
    z_home = c.last.estimate[2];
    EXPECT_EQ(c.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
    protocol::Command go = protocol::make_command(MsgType::goto_pose);
    go.pose[2] = 0.36F;
    go.duration_ms = 2000;
    EXPECT_EQ(c.command(go).type, MsgType::ack);
    EXPECT_TRUE(
        c.wait_for([](const protocol::Telemetry& t) { return std::fabs(t.estimate[2] - 0.36F) < 0.004F; }, 4000))
        << "z " << c.last.estimate[2];
    EXPECT_EQ(c.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
    first.halt();
    ASSERT_TRUE(first.stats.ok) << first.stats.error;
    tape = c.tape;
  }
  ASSERT_GT(tape.size(), 10U);

  Twin again;
  ASSERT_TRUE(again.start(sim, cfg)) << again.stats.error;
  Client attacker(again.port.load(), true);
  attacker.heartbeats = false;
  std::vector<protocol::Reply> refusals;
  for (const std::vector<std::uint8_t>& p : tape) {
    if (static_cast<MsgType>(p[0]) == MsgType::disarm) continue;  // the harmless one
    attacker.send_raw(p.data(), p.size());
    attacker.pump(15);
  }
  attacker.pump(500);
  // Each was answered, to its sender, with its reason; none was taken.
  std::size_t other_session = 0;
  std::string reasons;
  for (const protocol::Reply& r : attacker.replies) {
    other_session += r.reason == NackReason::other_session ? 1U : 0U;
    reasons += std::string(protocol::to_string(r.command)) + ":" + protocol::to_string(r.reason) + " ";
  }
  EXPECT_EQ(other_session, tape.size() - 1U) << "one refusal per recorded command: " << reasons;
  EXPECT_EQ(attacker.telemetry, 0) << "no telemetry for a sender that was never accepted";
  // The operator connects (its first command learns the new session) and sees nothing moved.
  Client op(again.port.load(), true);
  EXPECT_EQ(op.command(protocol::make_command(MsgType::heartbeat)).type, MsgType::ack)
      << "no manual step after a restart";
  ASSERT_TRUE(op.wait_for([](const protocol::Telemetry& t) { return t.mode == 2; }, 4000)) << "IDLE";
  EXPECT_EQ(op.last.mode, 2) << "not armed";
  EXPECT_LT(std::fabs(op.last.estimate[2] - z_home), 0.003F) << "z " << op.last.estimate[2] << " home " << z_home;
  // Counted as replays (and so were the operator's first sends, signed for no session yet).
  EXPECT_GE(op.last.counters[runtime::kReplayedCommands], tape.size() - 1U);
  EXPECT_NE(op.last.link_flags & protocol::kLinkFlagSessionStored, 0U);
  again.halt();
  ASSERT_TRUE(again.stats.ok) << again.stats.error;
  std::remove(params_file.c_str());
  rmdir(dir.c_str());
}

TEST(Twin, AClientOperatesItOverUdp) {
  char dir_template[] = "/tmp/stewart_twin_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string key_file = dir + "/key";
  const std::string params_file = dir + "/params.bin";
  {
    std::FILE* f = std::fopen(key_file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    for (std::uint8_t b : kKey) std::fprintf(f, "%02x", b);
    std::fprintf(f, "\n");
    std::fclose(f);
    ASSERT_EQ(chmod(key_file.c_str(), 0600), 0);
  }
  SilConfig sim;
  sim.sensors.pot_offset_max_codes = 150.0;  // stewart_sim --pot-error on, the twin's default
  sim.sensors.pot_span_error_max = 0.04;
  TwinConfig cfg;
  cfg.port = 0;
  cfg.key_file = key_file;
  cfg.params_file = params_file;
  Twin twin;
  twin.thread = std::thread([&] {
    twin.stats = run_twin(
        sim, cfg, twin.stop, [](std::uint16_t p, void* ctx) { static_cast<Twin*>(ctx)->port.store(p); }, &twin);
  });
  for (int k = 0; k < 500 && twin.port.load() == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(twin.port.load(), 0) << twin.stats.error;

  Client c(twin.port.load(), true);
  ASSERT_TRUE(c.connected());
  // Connect: the first signed heartbeat makes this client the peer; telemetry follows.
  EXPECT_EQ(c.command(protocol::make_command(MsgType::heartbeat)).type, MsgType::ack);
  ASSERT_TRUE(c.wait_for([](const protocol::Telemetry& t) { return t.mode == 2; }, 4000)) << "IDLE after boot";
  EXPECT_NE(c.last.link_flags & protocol::kLinkFlagKey, 0U) << "provisioned locally at start";

  // An intruder on another socket: unsigned, refused, counted, and no telemetry for it.
  Client intruder(twin.port.load(), false);
  intruder.heartbeats = false;
  intruder.send(protocol::make_command(MsgType::arm));
  intruder.pump(300);
  c.pump(100);
  EXPECT_EQ(intruder.telemetry, 0);
  EXPECT_TRUE(intruder.replies.empty());
  EXPECT_EQ(c.last.counters[runtime::kUnsignedCommands], 1U);
  EXPECT_EQ(c.last.mode, 2);

  // Set and save a parameter; the file holds it.
  const protocol::Reply set = [&] {
    protocol::Command s = protocol::make_command(MsgType::param_set);
    s.param_id = 70;
    s.param_value = 800.0;
    return c.command(s);
  }();
  EXPECT_EQ(set.type, MsgType::ack);
  ASSERT_FALSE(c.values.empty());
  EXPECT_EQ(c.values.back().value, 800.0);
  EXPECT_EQ(c.command(protocol::make_command(MsgType::param_save)).type, MsgType::ack);
  {
    runtime::ParamStore store(params::kDefault);
    runtime::KeyRecord key;
    ASSERT_NO_FATAL_FAILURE(load_param_file(params_file, store, key));
    EXPECT_EQ(store.values().link_loss_timeout_ms, 800);
    EXPECT_TRUE(key.present);
  }

  // Calibrate: each phase in the telemetry, then the codes applied, saved, and in the file.
  protocol::Command cal = protocol::make_command(MsgType::calibrate);
  cal.calibrate_flags = protocol::kCalibrateSave;
  EXPECT_EQ(c.command(cal).type, MsgType::ack);
  const auto phase_is = [](runtime::CalPhase p) {
    return [p](const protocol::Telemetry& t) { return t.cal_phase == static_cast<std::uint8_t>(p); };
  };
  EXPECT_TRUE(c.wait_for(phase_is(runtime::CalPhase::retracting), 500));
  EXPECT_EQ(c.last.mode, static_cast<std::uint8_t>(runtime::Mode::calibrate));
  EXPECT_TRUE(c.wait_for(phase_is(runtime::CalPhase::extending), 30000));
  EXPECT_EQ(c.last.cal_stopped, 0U);
  for (int i = 0; i < 6; ++i) EXPECT_GT(c.last.cal_retracted[i], 0U) << i;
  EXPECT_TRUE(c.wait_for(phase_is(runtime::CalPhase::homing), 30000));
  EXPECT_TRUE(c.wait_for(phase_is(runtime::CalPhase::passed), 30000))
      << "phase " << int{c.last.cal_phase} << " reason " << int{c.last.cal_reason};
  ASSERT_TRUE(c.wait_for([](const protocol::Telemetry& t) { return t.mode == 2 && t.params_unsaved == 0; }, 5000))
      << "IDLE again, saved";
  {
    runtime::ParamStore store(params::kDefault);
    runtime::KeyRecord key;
    ASSERT_NO_FATAL_FAILURE(load_param_file(params_file, store, key));
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(store.values().fast.adc_code_retracted[i], c.last.cal_retracted[i]) << i;
      EXPECT_EQ(store.values().fast.adc_code_extended[i], c.last.cal_extended[i]) << i;
      EXPECT_EQ(c.last.cal_result[i], static_cast<std::uint8_t>(runtime::CalLegResult::ok)) << i;
    }
    EXPECT_EQ(store.values().link_loss_timeout_ms, 800);  // the earlier set is still there
  }

  // Arm, goto a pose, then the step scenario.
  EXPECT_EQ(c.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  ASSERT_TRUE(c.wait_for([](const protocol::Telemetry& t) { return t.mode == 3; }, 500));
  protocol::Command go = protocol::make_command(MsgType::goto_pose);
  const float z_to = c.last.estimate[2] - 0.02F;  // 20 mm down from where the calibration left it
  go.pose[2] = z_to;
  go.duration_ms = 1000;
  EXPECT_EQ(c.command(go).reason, NackReason::none);
  EXPECT_TRUE(
      c.wait_for([z_to](const protocol::Telemetry& t) { return std::fabs(t.estimate[2] - z_to) < 0.002F; }, 2500))
      << "z " << c.last.estimate[2];
  protocol::Command run = protocol::make_command(MsgType::run_scenario);
  run.scenario = 1;
  EXPECT_EQ(c.command(run).type, MsgType::ack);
  // The step scenario's reference (paper eq. 16: z at 0.4 m) replaces the goto's.
  EXPECT_TRUE(c.wait_for(
      [](const protocol::Telemetry& t) { return t.scenario == 1 && std::fabs(t.reference[2] - 0.4F) < 1e-4F; }, 2000))
      << "scenario " << int{c.last.scenario} << " z_ref " << c.last.reference[2];

  // Lose the heartbeat: the stop, then the link_loss fault (800 ms timeout + 1 s stop).
  c.heartbeats = false;
  EXPECT_TRUE(
      c.wait_for([](const protocol::Telemetry& t) { return (t.link_flags & protocol::kLinkFlagStopping) != 0; }, 1500));
  EXPECT_TRUE(c.wait_for(
      [](const protocol::Telemetry& t) { return (t.faults & runtime::fault_mask(runtime::kFaultLinkLoss)) != 0U; },
      1500));
  EXPECT_EQ(c.last.mode, 4);
  EXPECT_NE(c.last.link_loss_ms, 0U);

  twin.stop = 1;
  twin.thread.join();
  ASSERT_TRUE(twin.stats.ok) << twin.stats.error;
  EXPECT_EQ(twin.stats.fw_heap_allocs, 0U);
  std::printf("twin: %llu ticks, %llu slips, lateness p50 %.0f us, p99 %.0f us, max %.0f us\n",
              static_cast<unsigned long long>(twin.stats.ticks), static_cast<unsigned long long>(twin.stats.slips),
              twin.stats.late_p50_us, twin.stats.late_p99_us, twin.stats.late_max_us);
  std::remove(key_file.c_str());
  std::remove(params_file.c_str());
  rmdir(dir.c_str());
}

TEST(Twin, RefusesAKeyFileOthersCanRead) {
  char dir_template[] = "/tmp/stewart_twin_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string key_file = std::string(dir_template) + "/key";
  std::FILE* f = std::fopen(key_file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "%064d\n", 0);
  std::fclose(f);
  ASSERT_EQ(chmod(key_file.c_str(), 0644), 0);
  SilConfig sim;
  sim.sensors.pot_offset_max_codes = 150.0;  // stewart_sim --pot-error on, the twin's default
  sim.sensors.pot_span_error_max = 0.04;
  TwinConfig cfg;
  cfg.port = 0;
  cfg.key_file = key_file;
  volatile std::sig_atomic_t stop = 0;
  const TwinStats s = run_twin(sim, cfg, stop);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("open to others"), std::string::npos) << s.error;
  std::remove(key_file.c_str());
  rmdir(dir_template);
}

}  // namespace
}  // namespace stewart::sim
