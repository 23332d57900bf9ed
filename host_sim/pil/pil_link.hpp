// The byte stream between the PIL runner and a firmware image under emulation: the link
// framing's bytes, in whatever pieces the transport delivers them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stewart::sim {

class PilLink {
 public:
  virtual ~PilLink() = default;
  virtual bool send(const std::uint8_t* data, std::size_t n) = 0;
  // Up to `size` bytes; 0 after timeout_ms without any, -1 when the image has gone.
  virtual long receive(std::uint8_t* out, std::size_t size, int timeout_ms) = 0;
  virtual const std::string& error() const = 0;
};

}  // namespace stewart::sim
