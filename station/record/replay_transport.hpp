// A recording played back as if it were the platform: the bytes of its /link/from_platform
// channel come out of read() at their recorded pace (divided by `speed`), so `watch`, the
// recorder and the live outputs run on them unchanged. Nothing written reaches anything
// (a replay never commands a platform); the whole file is read first, so a replay at any
// speed costs no file I/O while it runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "link/link_transport.hpp"

namespace stewart::record {

class ReplayTransport final : public station::Transport {
 public:
  // False with error() when the file cannot be read or holds no platform bytes.
  bool open(const std::string& mcap_path, double speed);
  bool write(const std::uint8_t*, std::size_t) override { return true; }
  long read(std::uint8_t* out, std::size_t size, int timeout_ms) override;
  const std::string& name() const override { return name_; }
  const std::string& error() const override { return error_; }
  bool finished() const { return next_ >= chunks_.size(); }
  double duration_s() const;
  std::size_t chunks() const { return chunks_.size(); }
  // Every byte the platform sent, in order, at once (an export needs no pacing).
  std::vector<std::uint8_t> all_bytes() const;

 private:
  struct Chunk {
    std::uint64_t log_ns;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Chunk> chunks_;
  std::size_t next_ = 0;
  double speed_ = 1.0;
  std::int64_t start_wall_ns_ = 0;
  std::string name_, error_;
};

}  // namespace stewart::record
