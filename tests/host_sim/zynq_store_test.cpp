// The Zynq image's parameter store in QEMU, with the QSPI flash as a file (-drive if=mtd;
// xilinx-zynq-a9 gives its QSPI controller's first flash, an N25Q128, MTD unit 8): the key
// provisioned over the serial link, a parameter set and saved, QEMU restarted on the same
// file and both found again; then the same file in the state a power cut leaves at each
// step of a save (the target sector erased, then page by page), each booting on the set
// before that save. And a signed session recorded on the serial line, replayed after QEMU
// restarts on the same flash: refused, nothing changed. Run by the zynq-pil build's ctest,
// which names the image.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "params/board_zynq.hpp"
#include "pil/qemu_process.hpp"
#include "zynq_boot_report.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/slot_store.hpp"
#include "link/command_signer.hpp"

namespace stewart::sim {
namespace {

using Clock = std::chrono::steady_clock;
using protocol::MsgType;
using protocol::NackReason;

constexpr std::uint8_t kKey[protocol::kKeySize] = {0x5a, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xaa,
                                                   0xbb, 0xcc, 0xdd, 0xee, 0xff, 0x0f, 0x1e, 0x2d, 0x3c, 0x4b, 0x5a,
                                                   0x69, 0x78, 0x87, 0x96, 0xa5, 0xb4, 0xc3, 0xd2, 0xe1, 0xf0};
constexpr std::uint8_t kKeyId = 4;
constexpr const params::ZynqBoard& kBoard = params::kZynqBoard;
const std::uint32_t kSlot[2] = {kBoard.qspi_flash_bytes - 2U * kBoard.qspi_sector_bytes,
                                kBoard.qspi_flash_bytes - kBoard.qspi_sector_bytes};

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
void write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// One boot of the image on the flash file: its boot report's params line, then the link.
class Board {
 public:
  explicit Board(const std::string& flash) {
    const char* image = std::getenv("STEWART_ZYNQ_IMAGE");
    if (image == nullptr) {
      error = "STEWART_ZYNQ_IMAGE is not set (ctest of the zynq-pil build sets it)";
      return;
    }
    if (!q_.start(image, true, {"-drive", "if=mtd,index=8,format=raw,file=" + flash})) {
      error = q_.error();
      return;
    }
    std::string text;
    const std::size_t tick = read_boot_report(q_, text, error);
    if (tick == std::string::npos) return;
    const std::size_t at = text.find("params ");
    if (at == std::string::npos) {
      error = "no params line in the boot report:\n" + text;
      return;
    }
    params_line = text.substr(at, text.find('\n', at) - at);
    const std::string after = text.substr(text.find('\n', tick) + 1);
    feed(reinterpret_cast<const std::uint8_t*>(after.data()), after.size());
    ok = true;
  }

  // Sends `c` (signed with kKey unless `unsigned_`, for the session the board announces)
  // until it is answered (up to 20 s); its payload is kept in last_payload.
  protocol::Reply command(protocol::Command c, bool unsigned_ = false) {
    bool resent = false;
    for (;;) {
      c.seq = seq_++;
      std::uint8_t payload[protocol::kLinkMaxPayload];
      const std::size_t len = unsigned_
                                  ? protocol::encode_command(c, payload, sizeof payload)
                                  : signer_.encode(c, station::CommandSigner::wall_stamp(), payload, sizeof payload);
      last_payload.assign(payload, payload + len);
      const protocol::Reply r = send_raw(last_payload);
      // Signed before the board announced its session (its refusal carries it), or the board
      // is still storing it: signed again, as a host tool does.
      if (r.reason == NackReason::other_session && !resent) {
        resent = true;
        continue;
      }
      if (r.reason != NackReason::session_unsaved) return r;
      const long n = q_.receive(payload, sizeof payload, 100);
      if (n > 0) feed(payload, static_cast<std::size_t>(n));
    }
  }
  // Sends a payload as it is (a recording) until it is answered (up to 20 s).
  protocol::Reply send_raw(const std::vector<std::uint8_t>& payload) {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t flen = protocol::encode_link_frame(payload.data(), payload.size(), frame, sizeof frame);
    const MsgType type = static_cast<MsgType>(payload[0]);
    const std::uint16_t seq = static_cast<std::uint16_t>(payload[2] | (payload[3] << 8));
    // The first frames after boot may meet a receiver that is still starting: resent once
    // a second until answered.
    auto next = Clock::now();
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    std::uint8_t buf[512];
    while (Clock::now() < deadline) {
      if (telemetry_ >= 3 && Clock::now() >= next) {
        if (!q_.send(frame, flen)) break;
        next = Clock::now() + std::chrono::seconds(5);
      }
      const long n = q_.receive(buf, sizeof buf, 200);
      if (n < 0) break;
      feed(buf, static_cast<std::size_t>(n));
      for (const protocol::Reply& r : replies_) {
        if (r.command_seq == seq && r.command == type) return r;
      }
    }
    return protocol::Reply{MsgType::telemetry, 0, MsgType::telemetry, 0, NackReason::none, 0};
  }
  // Stops QEMU as a shutdown does, after the link has been quiet for a moment.
  void stop() { q_.stop(); }

  bool ok = false;
  std::string error;
  std::string params_line;
  std::vector<protocol::ParamValue> values;
  std::vector<std::uint8_t> last_payload;
  protocol::Telemetry last{};

 private:
  void feed(const std::uint8_t* p, std::size_t n) {
    dec_.feed(p, n, [this](const std::uint8_t* m, std::size_t len) {
      protocol::Reply r{};
      protocol::ParamValue v{};
      protocol::Telemetry t{};
      // The board's boot session, from what it sends, as a host's signer learns it.
      if (protocol::decode_reply(m, len, r) == protocol::LinkDecode::ok) {
        replies_.push_back(r);
        signer_.set_session(r.session);
      }
      if (protocol::decode_param_value(m, len, v) == protocol::LinkDecode::ok) values.push_back(v);
      if (protocol::decode_telemetry(m, len, t) == protocol::LinkDecode::ok) {
        ++telemetry_;
        last = t;
        signer_.set_session(t.session);
      }
    });
  }
  QemuProcess q_;
  protocol::LinkDecoder dec_;
  station::CommandSigner signer_{kKey, kKeyId, 0};
  std::vector<protocol::Reply> replies_;
  int telemetry_ = 0;
  std::uint16_t seq_ = 1;
};

std::string temp_flash() {
  char path[] = "/tmp/stewart_qspi_XXXXXX";
  const int fd = mkstemp(path);
  if (fd >= 0) close(fd);
  write_file(path, std::vector<std::uint8_t>(kBoard.qspi_flash_bytes, 0xFF));
  return path;
}

TEST(ZynqImage, QspiStoreKeepsTheKeyAndParametersAcrossARebootAndAnyPowerCut) {
  const std::string flash = temp_flash();
  {
    Board b(flash);
    ASSERT_TRUE(b.ok) << b.error;
    EXPECT_NE(b.params_line.find("qspi_id=0x0020ba18"), std::string::npos) << b.params_line;
    EXPECT_NE(b.params_line.find("slots=empty"), std::string::npos) << b.params_line;
    EXPECT_NE(b.params_line.find("load=missing key=none"), std::string::npos) << b.params_line;
    // The key over the serial line, unsigned (there is none to sign with), answered once
    // it is in the flash; a second one is refused.
    protocol::Command prov = protocol::make_command(MsgType::provision_key);
    prov.key_id = kKeyId;
    for (std::size_t i = 0; i < sizeof kKey; ++i) prov.key[i] = kKey[i];
    prov.salt = 0x2a2a2a2aULL;
    EXPECT_EQ(b.command(prov, true).type, MsgType::ack);
    protocol::Reply again = b.command(prov, true);
    EXPECT_EQ(again.reason, NackReason::key_present);
    // Signed with it from now on: a parameter set and saved.
    protocol::Command set = protocol::make_command(MsgType::param_set);
    set.param_id = 70;  // link_loss_timeout_ms
    set.param_value = 900.0;
    EXPECT_EQ(b.command(set).type, MsgType::ack);
    EXPECT_EQ(b.command(protocol::make_command(MsgType::param_save)).type, MsgType::ack);
    b.stop();
  }
  std::vector<std::uint8_t> saved_once;  // the file after the provisioning and the save
  {
    Board b(flash);
    ASSERT_TRUE(b.ok) << b.error;
    // Provisioning wrote slot 1 (sequence 1), the save slot 2 (sequence 2); this boot's
    // session goes to slot 1 (sequence 3) before the first command is taken.
    EXPECT_NE(b.params_line.find("slots=ok slot=2 seq=2 load=ok key=present"), std::string::npos) << b.params_line;
    protocol::Command get = protocol::make_command(MsgType::param_get);
    get.param_id = 70;
    const protocol::Reply got = b.command(get);
    EXPECT_EQ(got.type, MsgType::ack) << "signed with the key from the flash: " << protocol::to_string(got.reason);
    ASSERT_FALSE(b.values.empty());
    EXPECT_EQ(b.values.back().value, 900.0);
    // One more save, of another value, for the power-cut states below.
    protocol::Command set = protocol::make_command(MsgType::param_set);
    set.param_id = 70;
    set.param_value = 1200.0;
    EXPECT_EQ(b.command(set).type, MsgType::ack);
    saved_once = read_file(flash);
    EXPECT_EQ(b.command(protocol::make_command(MsgType::param_save)).type, MsgType::ack);
    b.stop();
  }
  const std::vector<std::uint8_t> after = read_file(flash);
  ASSERT_EQ(after.size(), kBoard.qspi_flash_bytes);
  // That save went to slot 2 again (sequence 4; the boot's session was 3, in slot 1); its
  // bytes as written.
  const std::uint32_t base = kSlot[1];
  std::size_t slot_len = 0;
  {
    const std::uint8_t* p = after.data() + base;
    const std::uint32_t len = p[8] | (p[9] << 8) | (p[10] << 16) | (static_cast<std::uint32_t>(p[11]) << 24);
    slot_len = runtime::SlotStore::kHeader + len + 4U;
    ASSERT_EQ(p[4], 4);  // sequence 4
    ASSERT_EQ(after[kSlot[0] + 4], 3);
  }
  const std::size_t pages = (slot_len + kBoard.qspi_page_bytes - 1) / kBoard.qspi_page_bytes;
  // The states a cut leaves: the sector erased, then k pages programmed, or half of page k.
  for (std::size_t k = 0; k < pages; ++k) {
    for (bool half : {false, true}) {
      if (k == 0 && half) continue;
      std::vector<std::uint8_t> cut = saved_once;
      for (std::uint32_t i = 0; i < kBoard.qspi_sector_bytes; ++i) cut[base + i] = 0xFF;
      const std::size_t full = k * kBoard.qspi_page_bytes;
      const std::size_t page = slot_len - full < kBoard.qspi_page_bytes ? slot_len - full : kBoard.qspi_page_bytes;
      const std::size_t bytes = full + (half ? page / 2 : 0);
      for (std::size_t i = 0; i < bytes && i < slot_len; ++i) cut[base + i] = after[base + i];
      write_file(flash, cut);
      Board b(flash);
      ASSERT_TRUE(b.ok) << b.error;
      EXPECT_NE(b.params_line.find("slots=ok slot=1 seq=3 load=ok key=present"), std::string::npos)
          << "cut after " << k << " pages" << (half ? " and a half" : "") << ": " << b.params_line;
      b.stop();
    }
  }
  // And the file as the save left it: the new set.
  write_file(flash, after);
  {
    Board b(flash);
    ASSERT_TRUE(b.ok) << b.error;
    EXPECT_NE(b.params_line.find("slots=ok slot=2 seq=4 load=ok key=present"), std::string::npos) << b.params_line;
    b.stop();
  }
  std::remove(flash.c_str());
}

// The replay after a restart, on the board's own image and flash: a session recorded on the
// serial line (the key provisioned, a parameter set and saved, heartbeats, an arm), QEMU
// stopped and started again on the same flash file, the recording sent again unchanged.
TEST(ZynqImage, ASessionRecordedBeforeARebootIsRefusedAfterIt) {
  const std::string flash = temp_flash();
  std::vector<std::vector<std::uint8_t>> tape;
  {
    Board b(flash);
    ASSERT_TRUE(b.ok) << b.error;
    protocol::Command prov = protocol::make_command(MsgType::provision_key);
    prov.key_id = kKeyId;
    for (std::size_t i = 0; i < sizeof kKey; ++i) prov.key[i] = kKey[i];
    prov.salt = 0x600dULL;
    ASSERT_EQ(b.command(prov, true).type, MsgType::ack);
    protocol::Command set = protocol::make_command(MsgType::param_set);
    set.param_id = 70;  // link_loss_timeout_ms
    set.param_value = 900.0;
    ASSERT_EQ(b.command(set).type, MsgType::ack);
    tape.push_back(b.last_payload);
    ASSERT_EQ(b.command(protocol::make_command(MsgType::param_save)).type, MsgType::ack);
    tape.push_back(b.last_payload);
    // After the save: stamps above the stored one, the case a stamp alone lets through.
    set.param_value = 1500.0;
    ASSERT_EQ(b.command(set).type, MsgType::ack);
    tape.push_back(b.last_payload);
    ASSERT_EQ(b.command(protocol::make_command(MsgType::heartbeat)).type, MsgType::ack);
    tape.push_back(b.last_payload);
    b.command(protocol::make_command(MsgType::arm));  // whatever its answer on its merits, it was signed
    tape.push_back(b.last_payload);
    b.stop();
  }
  {
    Board b(flash);
    ASSERT_TRUE(b.ok) << b.error;
    for (std::size_t k = 0; k < tape.size(); ++k) {
      const protocol::Reply r = b.send_raw(tape[k]);
      EXPECT_EQ(r.type, MsgType::nack) << k;
      EXPECT_EQ(r.reason, NackReason::other_session) << k << ": " << protocol::to_string(r.reason);
    }
    // The operator's tool learns the new session and is obeyed: the value is the saved one.
    protocol::Command get = protocol::make_command(MsgType::param_get);
    get.param_id = 70;
    b.values.clear();
    EXPECT_EQ(b.command(get).type, MsgType::ack);
    ASSERT_FALSE(b.values.empty());
    EXPECT_EQ(b.values.back().value, 900.0) << "the replayed set changed nothing";
    EXPECT_NE(b.last.mode, 3) << "not armed";
    b.stop();
  }
  std::remove(flash.c_str());
}

}  // namespace
}  // namespace stewart::sim
