// A UDP endpoint for the link and for PIL frames: the byte stream of the link framing, sent
// as datagrams of at most kMaxDatagram bytes (the framing does not care where they split).
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>

namespace stewart::bsp::myrio {

class UdpPort {
 public:
  static constexpr std::size_t kMaxDatagram = 1024;

  UdpPort() = default;
  ~UdpPort();
  UdpPort(const UdpPort&) = delete;
  UdpPort& operator=(const UdpPort&) = delete;

  // Listens on `port` (all interfaces). The peer is `peer` if given; otherwise nobody until
  // adopt_last_sender names the sender of the last datagram (the board calls it when that
  // datagram carried a correctly signed command: telemetry goes to no one else).
  // `bind_host` nullptr: every interface (the board); the host's twin binds loopback unless
  // told otherwise.
  bool listen(const char* bind_host, std::uint16_t port, const char* peer_host, std::uint16_t peer_port,
              const char*& error) noexcept;
  // The port actually bound (the one asked for, or the system's choice for port 0).
  std::uint16_t local_port() const noexcept;
  // Sends to host:port, and receives only from it.
  bool connect(const char* host, std::uint16_t port, const char*& error) noexcept;

  // Up to `size` bytes of one datagram; 0 after timeout_ms, -1 on an error.
  long receive(std::uint8_t* out, std::size_t size, int timeout_ms) noexcept;
  // Sends in datagrams; bytes to no peer yet are dropped (and counted).
  void write(const std::uint8_t* data, std::size_t n) noexcept;
  void adopt_last_sender() noexcept;
  // Sends to the sender of the last datagram, whoever the peer is (with a fixed peer: to
  // it), adopting nobody.
  void answer_last_sender(const std::uint8_t* data, std::size_t n) noexcept;
  int fd() const noexcept { return fd_; }
  std::uint32_t dropped() const noexcept { return dropped_; }

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
  sockaddr_in last_from_{};
  bool have_last_from_ = false;
  bool have_peer_ = false;
  bool fixed_peer_ = false;
  std::uint32_t dropped_ = 0;
};

// A port number, 1-65535, and nothing else.
bool parse_port(const char* text, std::uint16_t& port) noexcept;
// "HOST:PORT" into its parts; false on anything else.
bool parse_host_port(const char* text, char* host, std::size_t host_size, std::uint16_t& port) noexcept;

}  // namespace stewart::bsp::myrio
