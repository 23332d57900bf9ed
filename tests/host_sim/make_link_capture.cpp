// Writes a link capture for the link-decode tests: a firmware on the test bench boots,
// is armed and sent to a pose, with every byte that crossed the link in either direction
// appended in order, plus one frame of an unknown version, a corrupted frame and garbage.
//   make_link_capture OUT.bin
#include <cstdio>
#include <memory>
#include <vector>

#include "support/fw_bench.hpp"
#include "support/workspace.hpp"

using namespace stewart;

namespace {

std::vector<std::uint8_t> capture;

// Moves what the firmware sent into the capture (the bench then sees nothing: it does not
// need to here).
void collect(test::FwBench& b) {
  std::uint8_t buf[512];
  for (std::size_t n; (n = b.fw.take_link_bytes(buf, sizeof buf)) > 0;) capture.insert(capture.end(), buf, buf + n);
}

void send(test::FwBench& b, const std::uint8_t* payload, std::size_t n) {
  std::uint8_t frame[protocol::kLinkMaxFrame];
  const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
  capture.insert(capture.end(), frame, frame + len);
  b.fw.on_link_bytes(frame, len);
}

void command(test::FwBench& b, protocol::Command c) {
  c.seq = b.next_seq++;
  std::uint8_t payload[protocol::kLinkMaxPayload];
  send(b, payload, b.signer.encode(c, test::kBenchStampBase + b.ms * protocol::kStampPerMs, payload, sizeof payload));
  collect(b);  // the reply follows its command, as on the wire
}

void run(test::FwBench& b, int ms) {
  for (int k = 0; k < ms; ++k) {
    collect(b);
    b.tick();
  }
  collect(b);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_link_capture OUT.bin\n");
    return 2;
  }
  auto b = std::make_unique<test::FwBench>();
  b->drain_link = false;
  b->heartbeats = false;  // the capture holds only what it shows (1.5 s, inside the timeout)
  run(*b, 1200);          // boot to IDLE: 120 telemetry messages
  command(*b, protocol::make_command(protocol::MsgType::arm));
  const model::Vec6 target = test::make_pose(0.005, 0.0, 0.33, 0.0, 0.0, 0.01);
  protocol::Command g = b->goto_cmd(target, 1000);
  command(*b, g);
  g.duration_ms = 1;  // far too fast: nack too_fast
  command(*b, g);
  run(*b, 300);
  const std::uint8_t bad_version[] = {0x01, 9, 0x34, 0x12};
  send(*b, bad_version, sizeof bad_version);
  // A frame whose CRC is broken, then plain garbage ending in a delimiter.
  std::uint8_t frame[protocol::kLinkMaxFrame];
  const std::uint8_t disarm[] = {0x02, protocol::kLinkVersion, 0x99, 0};
  const std::size_t len = protocol::encode_link_frame(disarm, sizeof disarm, frame, sizeof frame);
  frame[1] ^= 0x40;
  capture.insert(capture.end(), frame, frame + len);
  const std::uint8_t garbage[] = {0x13, 0x37, 0xFF, 0x01, 0x00};
  capture.insert(capture.end(), garbage, garbage + sizeof garbage);
  collect(*b);
  std::FILE* f = std::fopen(argv[1], "wb");
  if (f == nullptr || std::fwrite(capture.data(), 1, capture.size(), f) != capture.size()) {
    std::fprintf(stderr, "make_link_capture: cannot write %s\n", argv[1]);
    return 1;
  }
  std::fclose(f);
  return 0;
}
