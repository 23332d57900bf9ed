// The boot session (protocol/signed_command.hpp through the Firmware): a session recorded
// on the network is refused after the platform restarts, for every command type, whatever
// was or was not saved; nothing is taken before the boot's session is stored; a power cut
// anywhere in that write still boots refusing the old session; the same key provisioned
// again opens none of its old sessions; the refusal reaches its sender over UDP.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "protocol/crc32.hpp"
#include "runtime/slot_store.hpp"
#include "support/fw_bench.hpp"
#include "support/sim_flash.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

// Signs `c` as the bench's host does now, sends it, and keeps the payload, as anyone on the
// network can.
std::vector<std::uint8_t> record(FwBench& b, protocol::Command c, protocol::Reply* reply = nullptr) {
  c.seq = b.next_seq++;
  std::vector<std::uint8_t> p(protocol::kLinkMaxPayload);
  p.resize(b.signer.encode(c, b.stamp_base + b.ms * protocol::kStampPerMs, p.data(), p.size()));
  const protocol::Reply r = b.send_payload(p.data(), p.size(), c.seq);
  if (reply != nullptr) *reply = r;
  return p;
}

std::vector<std::uint8_t> image_of(const Firmware& fw) {
  std::vector<std::uint8_t> v(ParamStore::kImageMax);
  v.resize(fw.params().encode_image(0, KeyRecord{}, v.data(), v.size()));
  return v;
}

TEST(BootSession, EveryCommandTypeRecordedBeforeARestartIsRefusedAfterIt) {
  FwBench a;
  ASSERT_TRUE(a.boot_to_idle());
  const std::uint32_t accepted_before = a.fw.accepted_commands();
  std::vector<std::vector<std::uint8_t>> tape;
  // A save first: the stamps recorded after it are all above the stored high-water stamp.
  tape.push_back(record(a, protocol::make_command(MsgType::param_save)));
  std::size_t n = 0;
  const std::uint8_t* saved = a.fw.save_request(n);
  ASSERT_NE(saved, nullptr);
  const std::vector<std::uint8_t> stored(saved, saved + n);
  a.fw.save_done(true);
  a.run_ms(20);
  protocol::Command sel = protocol::make_command(MsgType::select_controller);
  sel.controller = static_cast<std::uint8_t>(control::ControllerId::kinematic);
  tape.push_back(record(a, sel));
  tape.push_back(record(a, protocol::make_command(MsgType::select_controller)));  // back to FL-LQR
  protocol::Command set = protocol::make_command(MsgType::param_set);
  set.param_id = 70;  // link_loss_timeout_ms
  set.param_value = 900;
  tape.push_back(record(a, set));
  protocol::Command get = protocol::make_command(MsgType::param_get);
  get.param_id = 70;
  tape.push_back(record(a, get));
  protocol::Command reset = protocol::make_command(MsgType::param_reset);
  reset.param_id = 70;
  tape.push_back(record(a, reset));
  protocol::Command list = protocol::make_command(MsgType::param_list);
  list.param_count = 6;
  tape.push_back(record(a, list));
  tape.push_back(record(a, protocol::make_command(MsgType::clear_fault)));
  tape.push_back(record(a, protocol::make_command(MsgType::heartbeat)));
  protocol::Command cal = protocol::make_command(MsgType::calibrate);
  tape.push_back(record(a, cal));
  a.run_ms(20);
  tape.push_back(record(a, protocol::make_command(MsgType::disarm)));  // stops the calibration
  ASSERT_TRUE(a.boot_to_idle());
  tape.push_back(record(a, protocol::make_command(MsgType::arm)));
  a.run_ms(50);
  model::Vec6 up = model::home_pose(a.profile.geometry);
  up(2) += 0.02;
  tape.push_back(record(a, a.goto_cmd(up, 2000)));
  a.run_ms(50);
  tape.push_back(record(a, protocol::make_command(MsgType::hold)));
  protocol::Command run = protocol::make_command(MsgType::run_scenario);
  run.scenario = static_cast<std::uint8_t>(protocol::ScenarioId::stream);
  tape.push_back(record(a, run));
  protocol::Command point = protocol::make_command(MsgType::stream_point);
  point.t_ms = 100;
  for (int i = 0; i < 6; ++i) point.pose[i] = static_cast<float>(up(i));
  tape.push_back(record(a, point));
  a.run_ms(50);
  tape.push_back(record(a, protocol::make_command(MsgType::disarm)));
  // Every one of them was genuine in its boot (taken, whatever its answer on its merits).
  EXPECT_GE(a.fw.accepted_commands() - accepted_before, tape.size());
  EXPECT_EQ(a.fw.counter(kReplayedCommands), 0U);

  // A power cycle: the next boot reads what was stored, an hour later by the host's clock.
  FwBench b(stored);
  b.heartbeats = false;
  b.stamp_base = a.stamp_base + a.ms * protocol::kStampPerMs + 3600ULL * 1000U * protocol::kStampPerMs;
  ASSERT_TRUE(b.fw.session_stored());
  EXPECT_NE(b.fw.session(), a.fw.session());
  EXPECT_EQ(b.fw.boots(), a.fw.boots() + 1U);
  ASSERT_TRUE(b.boot_to_idle());
  const std::uint32_t setpoints_before = b.fw.setpoints_posted();
  const std::vector<std::uint8_t> values_before = image_of(b.fw);
  int max_duty = 0;
  const auto run_watching = [&](int ms) {
    for (int k = 0; k < ms; ++k) {
      b.tick();
      for (int i = 0; i < 6; ++i) max_duty = std::max(max_duty, std::abs(static_cast<int>(b.last.duty_q15[i])));
    }
  };
  for (std::size_t k = 0; k < tape.size(); ++k) {
    const std::uint16_t seq = static_cast<std::uint16_t>(tape[k][2] | (tape[k][3] << 8));
    const protocol::Reply r = b.send_payload(tape[k].data(), tape[k].size(), seq);
    EXPECT_EQ(r.type, MsgType::nack) << k;
    EXPECT_EQ(r.reason, NackReason::other_session) << k;
    EXPECT_EQ(r.session, b.fw.session()) << k;
    run_watching(20);
  }
  run_watching(500);
  EXPECT_EQ(b.fw.accepted_commands(), 0U);
  EXPECT_EQ(b.fw.counter(kReplayedCommands), tape.size());
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.faults(), 0U);
  EXPECT_EQ(b.fw.calibration_routine().phase(), CalPhase::none);
  EXPECT_EQ(image_of(b.fw), values_before) << "no parameter changed";
  EXPECT_EQ(b.fw.save_request(n), nullptr) << "nothing to save";
  EXPECT_EQ(max_duty, 0) << "no leg was driven";
  EXPECT_EQ(b.fw.setpoints_posted(), setpoints_before) << "no motion was planned";
  // The host that is really there signs for this boot (its reply told it) and is obeyed.
  EXPECT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
}

// A firmware booted from a stored image, driven by hand.
struct Booted {
  explicit Booted(const std::vector<std::uint8_t>& image)
      : fw(params::kDefault, Clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1}) {
    last_load = fw.load_params(image.empty() ? nullptr : image.data(), image.size());
    signer.set_session(fw.session());
  }
  protocol::Reply send(protocol::Command c, std::uint64_t stamp) {
    c.seq = ++seq;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    const std::size_t n = signer.encode(c, stamp, payload, sizeof payload);
    std::uint8_t frame[protocol::kLinkMaxFrame];
    fw.on_link_bytes(frame, protocol::encode_link_frame(payload, n, frame, sizeof frame));
    std::uint8_t out[2048];
    protocol::Reply got{MsgType::telemetry, 0, MsgType::telemetry, 0, NackReason::none, 0};
    d.feed(out, fw.take_link_bytes(out, sizeof out), [&](const std::uint8_t* q, std::size_t len) {
      protocol::Reply r{};
      if (protocol::decode_reply(q, len, r) == protocol::LinkDecode::ok && r.command_seq == c.seq) got = r;
    });
    return got;
  }
  Firmware fw;
  ImageLoad last_load = ImageLoad::missing;
  station::CommandSigner signer{test::kBenchKey, test::kBenchKeyId, 1};
  protocol::LinkDecoder d;
  std::uint16_t seq = 0;
};

std::vector<std::uint8_t> provisioned_image(std::uint64_t salt) {
  Firmware fw(params::kDefault, Clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1});
  fw.load_params(nullptr, 0);
  fw.provision_key(test::kBenchKeyId, test::kBenchKey, salt);
  std::size_t n = 0;
  const std::uint8_t* image = fw.save_request(n);
  return std::vector<std::uint8_t>(image, image + n);
}

TEST(BootSession, NothingIsTakenBeforeTheBootsSessionIsStored) {
  Booted p(provisioned_image(5));
  ASSERT_EQ(p.last_load, ImageLoad::ok);
  std::size_t n = 0;
  ASSERT_NE(p.fw.save_request(n), nullptr) << "the boot asks for its save at once";
  EXPECT_FALSE(p.fw.session_stored());
  EXPECT_EQ(p.send(protocol::make_command(MsgType::heartbeat), 1000).reason, NackReason::session_unsaved);
  // The write fails: still nothing taken, and the next command asks for it again.
  p.fw.save_done(false);
  EXPECT_EQ(p.fw.save_request(n), nullptr);
  EXPECT_EQ(p.send(protocol::make_command(MsgType::heartbeat), 1001).reason, NackReason::session_unsaved);
  ASSERT_NE(p.fw.save_request(n), nullptr);
  p.fw.save_done(true);
  EXPECT_TRUE(p.fw.session_stored());
  EXPECT_EQ(p.send(protocol::make_command(MsgType::heartbeat), 1002).type, MsgType::ack);
  EXPECT_EQ(p.fw.accepted_commands(), 1U);
  // An unsigned or forged command is refused for what it is, not for the session.
  Booted q(provisioned_image(5));
  q.signer = station::CommandSigner(test::kBenchKey, test::kBenchKeyId + 1, 1);
  EXPECT_EQ(q.send(protocol::make_command(MsgType::heartbeat), 1000).reason, NackReason::unknown_key);
}

TEST(BootSession, ACutPowerAnywhereInTheBootSaveStillRefusesTheOldSession) {
  // The saves one boot makes on the Zynq's store, erase and pages, counted once.
  using test::SimFlash;
  const std::vector<std::uint8_t> first = provisioned_image(9);
  int per_save = 0;
  {
    SimFlash f;
    SlotStore s(test::kSimFlashLayout);
    ASSERT_TRUE(s.begin_save(first.data(), first.size()));
    while (s.poll(f) == SlotStore::Progress::busy) {
    }
    per_save = f.ops;
  }
  ASSERT_GT(per_save, 2);
  const auto run_save = [](Firmware& fw, SlotStore& s, SimFlash& f, bool report) {
    std::size_t n = 0;
    const std::uint8_t* image = fw.save_request(n);
    if (image == nullptr || !s.begin_save(image, n)) return;
    SlotStore::Progress p = SlotStore::Progress::busy;
    for (int k = 0; k < 100000 && p == SlotStore::Progress::busy; ++k) p = s.poll(f);
    if (report) fw.save_done(p == SlotStore::Progress::done);
  };
  const auto boot_from = [](SimFlash& f, SlotStore& s) {
    const std::uint8_t* image = nullptr;
    std::size_t n = 0;
    const SlotLoad r = s.load(f, image, n);
    return r == SlotLoad::ok ? std::vector<std::uint8_t>(image, image + n) : std::vector<std::uint8_t>();
  };
  for (int cut = 0; cut <= per_save; ++cut) {
    for (bool half : {false, true}) {
      SimFlash f;
      // Boot A: provisioned and stored; its session obeys a recorded arm-like heartbeat.
      {
        SlotStore s(test::kSimFlashLayout);
        ASSERT_TRUE(s.begin_save(first.data(), first.size()));
        while (s.poll(f) == SlotStore::Progress::busy) {
        }
      }
      SlotStore sa(test::kSimFlashLayout);
      Booted a(boot_from(f, sa));
      run_save(a.fw, sa, f, true);
      ASSERT_TRUE(a.fw.session_stored());
      protocol::Command hb = protocol::make_command(MsgType::heartbeat);
      hb.seq = 40;
      std::uint8_t rec[protocol::kLinkMaxPayload];
      a.signer.set_session(a.fw.session());
      const std::size_t rec_n = a.signer.encode(hb, 500000, rec, sizeof rec);
      std::uint8_t frame[protocol::kLinkMaxFrame];
      a.fw.on_link_bytes(frame, protocol::encode_link_frame(rec, rec_n, frame, sizeof frame));
      ASSERT_EQ(a.fw.accepted_commands(), 1U);

      // Boot B: its save cut at `cut`; until then it took nothing.
      SlotStore sb(test::kSimFlashLayout);
      Booted b(boot_from(f, sb));
      EXPECT_EQ(b.send(protocol::make_command(MsgType::heartbeat), 600000).reason, NackReason::session_unsaved);
      f.cut_after = f.ops + cut;
      f.cut_half = half;
      run_save(b.fw, sb, f, false);  // the power is gone: nobody hears how it ended
      f.cut_after = -1;

      // Boot C, from whatever the flash holds: A's recording is refused.
      SlotStore sc(test::kSimFlashLayout);
      Booted c(boot_from(f, sc));
      ASSERT_EQ(c.last_load, ImageLoad::ok) << "cut " << cut << (half ? " half" : "");
      run_save(c.fw, sc, f, true);
      ASSERT_TRUE(c.fw.session_stored()) << cut;
      EXPECT_NE(c.fw.session(), a.fw.session()) << cut;
      EXPECT_GT(c.fw.boots(), a.fw.boots()) << cut;
      c.fw.on_link_bytes(frame, protocol::encode_link_frame(rec, rec_n, frame, sizeof frame));
      EXPECT_EQ(c.fw.accepted_commands(), 0U) << "cut " << cut << (half ? " half" : "");
      EXPECT_EQ(c.fw.counter(kReplayedCommands), 1U) << cut;
      EXPECT_EQ(c.send(protocol::make_command(MsgType::heartbeat), 700000).type, MsgType::ack) << cut;
    }
  }
}

TEST(BootSession, TheSameKeyProvisionedAgainOpensNoOldSession) {
  // Provisioned, used, then the store erased and the same key file provisioned again.
  Booted a(provisioned_image(100));
  std::size_t n = 0;
  a.fw.save_request(n);
  a.fw.save_done(true);
  protocol::Command hb = protocol::make_command(MsgType::heartbeat);
  hb.seq = 7;
  std::uint8_t rec[protocol::kLinkMaxPayload];
  const std::size_t rec_n = a.signer.encode(hb, 9000, rec, sizeof rec);
  std::uint8_t frame[protocol::kLinkMaxFrame];
  a.fw.on_link_bytes(frame, protocol::encode_link_frame(rec, rec_n, frame, sizeof frame));
  ASSERT_EQ(a.fw.accepted_commands(), 1U);
  for (std::uint64_t salt : {101ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    Booted again(provisioned_image(salt));
    again.fw.save_request(n);
    again.fw.save_done(true);
    EXPECT_EQ(again.fw.boots(), a.fw.boots()) << "the count starts again";
    EXPECT_NE(again.fw.session(), a.fw.session());
    again.fw.on_link_bytes(frame, protocol::encode_link_frame(rec, rec_n, frame, sizeof frame));
    EXPECT_EQ(again.fw.accepted_commands(), 0U);
    EXPECT_EQ(again.fw.counter(kReplayedCommands), 1U);
  }
}

TEST(BootSession, TheLastBootCountOpensNoSession) {
  // An image whose boot count cannot be raised (4 billion boots, or a crafted image).
  std::vector<std::uint8_t> img = provisioned_image(3);
  KeyRecord key;
  std::uint32_t seq = 0;
  ParamStore store(params::kDefault);
  ASSERT_EQ(store.load_image(img.data(), img.size(), key, seq), ImageLoad::ok);
  key.boots = KeyRecord::kBootsMax;
  img.resize(ParamStore::kImageMax);
  img.resize(store.encode_image(seq, key, img.data(), img.size()));
  Booted p(img);
  ASSERT_EQ(p.last_load, ImageLoad::ok);
  std::size_t n = 0;
  EXPECT_EQ(p.fw.save_request(n), nullptr) << "no session to store";
  EXPECT_EQ(p.send(protocol::make_command(MsgType::heartbeat), 1000).reason, NackReason::session_unsaved);
  EXPECT_EQ(p.fw.save_request(n), nullptr) << "and none asked for";
  EXPECT_EQ(p.fw.accepted_commands(), 0U);
}

TEST(BootSession, AFormatOneImageKeepsItsKeyAndStartsCounting) {
  // Format 1: the key record without salt and boot count (what the earlier firmware wrote).
  std::vector<std::uint8_t> img = provisioned_image(3);
  img[4] = 1;  // format
  img.erase(img.end() - 4 - 12, img.end() - 4);
  protocol::Crc32 crc;
  crc.add(img.data(), img.size() - 4);
  const std::uint32_t c = crc.value();
  for (int i = 0; i < 4; ++i)
    img[img.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
  Booted p(img);
  ASSERT_EQ(p.last_load, ImageLoad::ok);
  EXPECT_TRUE(p.fw.has_key());
  EXPECT_EQ(p.fw.boots(), 1U);
  std::size_t n = 0;
  ASSERT_NE(p.fw.save_request(n), nullptr);
  p.fw.save_done(true);
  EXPECT_EQ(p.send(protocol::make_command(MsgType::heartbeat), 1000).type, MsgType::ack);
}

TEST(BootSession, OverANetworkTheRefusalGoesToItsSenderAlone) {
  Booted p(provisioned_image(8));
  p.fw.set_sender_answers(true);
  std::size_t n = 0;
  p.fw.save_request(n);
  p.fw.save_done(true);
  station::CommandSigner stale_host(test::kBenchKey, test::kBenchKeyId, 2);
  stale_host.set_session(p.fw.session() + 1U);  // an earlier boot's
  protocol::Command hb = protocol::make_command(MsgType::heartbeat);
  hb.seq = 11;
  std::uint8_t payload[protocol::kLinkMaxPayload];
  const std::size_t len = stale_host.encode(hb, 4000, payload, sizeof payload);
  std::uint8_t frame[protocol::kLinkMaxFrame];
  p.fw.on_link_bytes(frame, protocol::encode_link_frame(payload, len, frame, sizeof frame));
  std::uint8_t out[256];
  EXPECT_EQ(p.fw.take_link_bytes(out, sizeof out), 0U) << "nothing for the telemetry's peer";
  const std::size_t k = p.fw.take_sender_answer(out, sizeof out);
  ASSERT_GT(k, 0U);
  EXPECT_EQ(p.fw.take_sender_answer(out, sizeof out), 0U) << "taken once";
  protocol::Reply r{};
  protocol::LinkDecoder d;
  d.feed(out, k, [&](const std::uint8_t* q, std::size_t m) { protocol::decode_reply(q, m, r); });
  EXPECT_EQ(r.reason, NackReason::other_session);
  EXPECT_EQ(r.command_seq, 11);
  EXPECT_EQ(r.session, p.fw.session());
  // Learnt from it, the same host is obeyed, and its answers go the usual way.
  stale_host.set_session(r.session);
  const std::size_t len2 = stale_host.encode(hb, 4001, payload, sizeof payload);
  p.fw.on_link_bytes(frame, protocol::encode_link_frame(payload, len2, frame, sizeof frame));
  EXPECT_EQ(p.fw.accepted_commands(), 1U);
  EXPECT_GT(p.fw.take_link_bytes(out, sizeof out), 0U);
  EXPECT_EQ(p.fw.take_sender_answer(out, sizeof out), 0U);
}

}  // namespace
}  // namespace stewart::runtime
