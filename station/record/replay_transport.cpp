#include "record/replay_transport.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "record/link_recorder.hpp"
#include "record/mcap_reader.hpp"

namespace stewart::record {

namespace {

std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

class Collect final : public McapVisitor {
 public:
  explicit Collect(std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>>& out) : out_(out) {}
  void on_channel(const McapChannel& c) override {
    if (c.topic == "/link/from_platform" && c.message_encoding == kLinkBytesEncoding) channel_ = c.id;
  }
  bool on_message(const McapMessage& m) override {
    if (channel_ != 0 && m.channel_id == channel_)
      out_.emplace_back(m.log_time_ns, std::vector<std::uint8_t>(m.data, m.data + m.size));
    return true;
  }
  bool found() const { return channel_ != 0; }

 private:
  std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>>& out_;
  std::uint16_t channel_ = 0;
};

}  // namespace

bool ReplayTransport::open(const std::string& mcap_path, double speed) {
  name_ = "replay:" + mcap_path;
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    error_ = "the replay speed must be a positive number";
    return false;
  }
  speed_ = speed;
  std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>> raw;
  Collect visitor(raw);
  std::string error;
  if (!read_mcap(mcap_path, visitor, error)) {
    error_ = error;
    return false;
  }
  if (!visitor.found() || raw.empty()) {
    error_ = mcap_path + " has no /link/from_platform channel with bytes (not a stewartctl or stewart_sim recording?)";
    return false;
  }
  // File order is the order they were written in, which is log time; a stable sort keeps
  // it so for a file written otherwise.
  std::stable_sort(raw.begin(), raw.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  chunks_.reserve(raw.size());
  for (auto& r : raw) chunks_.push_back(Chunk{r.first, std::move(r.second)});
  return true;
}

std::vector<std::uint8_t> ReplayTransport::all_bytes() const {
  std::vector<std::uint8_t> all;
  for (const Chunk& c : chunks_) all.insert(all.end(), c.bytes.begin(), c.bytes.end());
  return all;
}

double ReplayTransport::duration_s() const {
  return chunks_.empty() ? 0.0 : static_cast<double>(chunks_.back().log_ns - chunks_.front().log_ns) * 1e-9;
}

long ReplayTransport::read(std::uint8_t* out, std::size_t size, int timeout_ms) {
  if (finished()) {
    if (timeout_ms > 0) {
      const timespec d{timeout_ms / 1000, (timeout_ms % 1000) * 1000000L};
      nanosleep(&d, nullptr);
    }
    return 0;
  }
  const std::int64_t now = monotonic_ns();
  if (start_wall_ns_ == 0) start_wall_ns_ = now;
  const double due_ns = static_cast<double>(chunks_[next_].log_ns - chunks_.front().log_ns) / speed_;
  const std::int64_t wait_ns = start_wall_ns_ + static_cast<std::int64_t>(due_ns) - now;
  if (wait_ns > 0) {
    const std::int64_t sleep_ns = std::min<std::int64_t>(wait_ns, static_cast<std::int64_t>(timeout_ms) * 1000000);
    const timespec d{static_cast<time_t>(sleep_ns / 1000000000), static_cast<long>(sleep_ns % 1000000000)};
    nanosleep(&d, nullptr);
    if (sleep_ns < wait_ns) return 0;
  }
  Chunk& c = chunks_[next_];
  // A chunk larger than the caller's buffer (never for ours: datagrams are <= 2 KB) is
  // handed out in parts.
  const std::size_t n = std::min(size, c.bytes.size());
  std::memcpy(out, c.bytes.data(), n);
  if (n == c.bytes.size()) {
    ++next_;
  } else {
    c.bytes.erase(c.bytes.begin(), c.bytes.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return static_cast<long>(n);
}

}  // namespace stewart::record
