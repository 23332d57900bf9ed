// libFuzzer target for the host's side of the link (station/link/link_session.hpp): any
// bytes from a platform, in pieces of any size, into a LinkSession that has commands
// waiting. No crash or UB; the counts stay consistent (telemetry received never exceeds the
// good frames); an answer is only ever matched to a command that was sent.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "link/link_session.hpp"

using namespace stewart;
using namespace stewart::station;

namespace {

class FuzzTransport final : public Transport {
 public:
  FuzzTransport(const std::uint8_t* d, std::size_t n) : data_(d), size_(n) {}
  bool write(const std::uint8_t*, std::size_t) override { return true; }
  long read(std::uint8_t* out, std::size_t size, int) override {
    if (at_ >= size_) return 0;
    // The first byte of each piece says how long the piece is.
    const std::size_t want = std::min<std::size_t>({size, size_ - at_, static_cast<std::size_t>(data_[at_]) + 1U});
    std::copy(data_ + at_, data_ + at_ + want, out);
    at_ += want;
    return static_cast<long>(want);
  }
  const std::string& name() const override { return name_; }
  const std::string& error() const override { return name_; }
  bool done() const { return at_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
  std::string name_ = "fuzz";
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kKey[protocol::kKeySize] = {1, 2, 3};
  FuzzTransport t(data, size);
  CommandSigner signer(kKey, 1, 1);
  LinkSession s(t, &signer);
  protocol::Command c{};
  c.type = protocol::MsgType::param_list;
  c.param_count = 6;
  std::uint16_t seq = 0;
  for (int k = 0; k < 3; ++k) s.send(c, seq);
  // Bounded: each poll consumes at least one byte.
  for (std::size_t k = 0; k <= size && !t.done(); ++k) {
    if (!s.poll(0)) std::abort();
  }
  const LinkHealth& h = s.health();
  if (h.telemetry > h.frames.frames) std::abort();
  if (h.heartbeat_acks > h.frames.frames) std::abort();
  // A request now: whatever the bytes were, it gets an answer or a timeout, never a match
  // with a seq it does not have.
  const Outcome o = s.request(c, 0);
  if (o.kind == Outcome::Kind::ack || o.kind == Outcome::Kind::nack) {
    if (o.seq != 4) std::abort();
  }
  return 0;
}
