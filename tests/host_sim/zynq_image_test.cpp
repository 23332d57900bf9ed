// The bare-metal board image in QEMU, under -icount shift=0 so that its timers count
// instructions: in real time a busy host delays QEMU's timer interrupts, and the tick check
// (20 periods within 5 %) saw 6-12 % on a loaded machine. The image boots,
// passes its self tests, takes the 1 kHz tick interrupt, finds no PL I/O block, and then
// speaks the link through its interrupt-driven UART1 with the drives off. Run by the
// zynq-pil build's ctest, which names the image in STEWART_ZYNQ_IMAGE.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pil/qemu_process.hpp"
#include "zynq_boot_report.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "link/command_signer.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"

namespace stewart::sim {
namespace {

using Clock = std::chrono::steady_clock;

TEST(ZynqImage, BootsTicksAndAnswersOnTheLinkWithTheDrivesOffWithoutPl) {
  const char* image = std::getenv("STEWART_ZYNQ_IMAGE");
  ASSERT_NE(image, nullptr) << "STEWART_ZYNQ_IMAGE is not set (ctest of the zynq-pil build sets it)";
  QemuProcess q;
  ASSERT_TRUE(q.start(image, true)) << q.error();

  // The boot report, as text, up to the end of the tick check's line.
  std::string text, error;
  const std::size_t tick_line = read_boot_report(q, text, error);
  ASSERT_NE(tick_line, std::string::npos) << error;
  std::uint8_t buf[512];
  const std::string line = text.substr(tick_line, text.find('\n', tick_line) - tick_line);
  EXPECT_NE(text.find("pi_trace "), std::string::npos) << text;
  // QEMU's QSPI flash without a file behind it is blank: nothing stored, the defaults.
  EXPECT_NE(text.find("params qspi_id=0x0020ba18 slots=empty slot=0 seq=0 load=missing key=none"), std::string::npos)
      << text;
  EXPECT_NE(line.find("pl_io=absent"), std::string::npos) << line;
  // Without the block the CPU steps the fast loop (the fabric one needs the block).
  EXPECT_NE(line.find("fast_loop=cpu"), std::string::npos) << line;
  EXPECT_NE(line.find("selftest=pass"), std::string::npos) << line;

  // A signed command over the link: this image has no key yet (none was provisioned into
  // its flash), so it must refuse the arm with that reason, before anything else is judged.
  protocol::Command arm{};
  arm.type = protocol::MsgType::arm;
  arm.seq = 7;
  const std::uint8_t key[protocol::kKeySize] = {1, 2, 3};
  station::CommandSigner signer(key, 1, 0);
  std::uint8_t payload[64], frame[protocol::kLinkMaxFrame];
  const std::size_t len = signer.encode(arm, station::CommandSigner::wall_stamp(), payload, sizeof payload);
  const std::size_t flen = protocol::encode_link_frame(payload, len, frame, sizeof frame);
  ASSERT_GT(flen, 0U);
  // Bytes after the report: the tail of the report and the first frame share a delimiter.
  const std::string after = text.substr(text.find('\n', tick_line) + 1);

  protocol::LinkDecoder dec;
  int telemetry = 0;
  bool replied = false;
  protocol::Reply reply{};
  protocol::Telemetry last{};
  const auto sink = [&](const std::uint8_t* p, std::size_t n) {
    protocol::Reply r{};
    protocol::Telemetry t{};
    if (protocol::decode_reply(p, n, r) == protocol::LinkDecode::ok && r.command_seq == arm.seq) {
      reply = r;
      replied = true;
    } else if (protocol::decode_telemetry(p, n, t) == protocol::LinkDecode::ok) {
      last = t;
      ++telemetry;
    }
  };
  dec.feed(reinterpret_cast<const std::uint8_t*>(after.data()), after.size(), sink);
  // Sent once the link is up, and again every 5 s as a host would (at most 3 times): a lost
  // byte is worth knowing about (printed), a dead receive path fails.
  int sends = 0;
  auto next_send = Clock::now();
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < deadline && !(replied && telemetry >= 20)) {
    if (!replied && sends < 3 && telemetry >= 3 && Clock::now() >= next_send) {
      ASSERT_TRUE(q.send(frame, flen)) << q.error();
      ++sends;
      next_send = Clock::now() + std::chrono::seconds(5);
    }
    const long n = q.receive(buf, sizeof buf, 500);
    ASSERT_GE(n, 0) << q.error();
    dec.feed(buf, static_cast<std::size_t>(n), sink);
  }
  std::printf("zynq image: reply after %d send(s), %d telemetry frames\n", sends, telemetry);
  EXPECT_GE(telemetry, 20) << "telemetry at 100 Hz from the slow loop";
  ASSERT_TRUE(replied) << "no reply to the arm command; the image's link counters: frames "
                       << last.counters[runtime::kLinkFrames] << ", crc errors "
                       << last.counters[runtime::kLinkCrcErrors] << ", malformed "
                       << last.counters[runtime::kLinkMalformed] << ", rejected "
                       << last.counters[runtime::kRejectedCommands] << ", telemetry dropped "
                       << last.counters[runtime::kTelemetryDropped] << "; host decoder: frames "
                       << dec.counters().frames << ", crc errors " << dec.counters().crc_errors;
  EXPECT_EQ(reply.type, protocol::MsgType::nack);
  EXPECT_EQ(reply.command, protocol::MsgType::arm);
  EXPECT_EQ(reply.reason, protocol::NackReason::no_key);
  EXPECT_EQ(last.link_flags & protocol::kLinkFlagKey, 0U);
  EXPECT_EQ(last.mode, static_cast<std::uint8_t>(runtime::Mode::fault));
  EXPECT_EQ(last.faults & runtime::kFaultPotOpenMask, runtime::kFaultPotOpenMask) << "codes of 0: open pots";
  EXPECT_EQ(last.duty_q15[0], 0);
}

}  // namespace
}  // namespace stewart::sim
