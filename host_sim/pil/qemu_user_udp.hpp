// The myRIO binary (bsp/myrio) under qemu-arm on Debian's armel runtime, in its --pil mode:
// it sends to a UDP socket this side binds on 127.0.0.1 (any free port), and replies go to
// the address its first datagram (the announcement) came from.
#pragma once

#include <netinet/in.h>

#include <string>

#include "process/child_process.hpp"
#include "pil/pil_link.hpp"

namespace stewart::sim {

// Where Debian's libc6-armel-cross puts the runtime qemu-arm -L needs.
inline constexpr const char* kArmelRuntime = "/usr/arm-linux-gnueabi";

class QemuUserUdp final : public PilLink {
 public:
  QemuUserUdp() = default;
  ~QemuUserUdp() override;
  QemuUserUdp(const QemuUserUdp&) = delete;
  QemuUserUdp& operator=(const QemuUserUdp&) = delete;

  bool start(const std::string& binary);
  bool send(const std::uint8_t* data, std::size_t n) override;
  long receive(std::uint8_t* out, std::size_t size, int timeout_ms) override;
  const std::string& error() const override { return error_; }

 private:
  bool fail(const std::string& why);
  int fd_ = -1;
  sockaddr_in peer_{};
  bool have_peer_ = false;
  std::string error_;
  ChildProcess child_;
};

}  // namespace stewart::sim
