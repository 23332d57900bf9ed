// The byte pipe under a host tool's link to the platform: UDP to the myRIO or the twin, a
// serial port (termios, raw 8N1) to the Zynq. Both carry the link framing's byte stream
// (protocol/link_frame.hpp), which does not care where datagrams or reads split it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stewart::station {

class Transport {
 public:
  virtual ~Transport() = default;
  // All of it, or false (error() says why).
  virtual bool write(const std::uint8_t* data, std::size_t n) = 0;
  // Up to `size` bytes that arrived within `timeout_ms`; 0 if none, -1 when the transport
  // has failed (error() says why).
  virtual long read(std::uint8_t* out, std::size_t size, int timeout_ms) = 0;
  // "udp:HOST:PORT", "serial:/dev/ttyUSB1": what the operator sees it called.
  virtual const std::string& name() const = 0;
  virtual const std::string& error() const = 0;
};

class UdpTransport final : public Transport {
 public:
  UdpTransport() = default;
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  // "HOST:PORT". Connected UDP, so an ICMP "port unreachable" (nothing listening) is seen.
  bool open(const std::string& host_port);
  bool write(const std::uint8_t* data, std::size_t n) override;
  long read(std::uint8_t* out, std::size_t size, int timeout_ms) override;
  const std::string& name() const override { return name_; }
  const std::string& error() const override { return error_; }

 private:
  int fd_ = -1;
  std::string name_, error_;
};

// The Zynq's link: its UART at 921600 baud 8N1 (params/board_zynq.hpp's divisors).
inline constexpr unsigned kZynqLinkBaud = 921600;

class SerialTransport final : public Transport {
 public:
  SerialTransport() = default;
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  // A baud rate termios knows (9600 .. 4000000); anything else is refused.
  bool open(const std::string& path, unsigned baud = kZynqLinkBaud);
  bool write(const std::uint8_t* data, std::size_t n) override;
  long read(std::uint8_t* out, std::size_t size, int timeout_ms) override;
  const std::string& name() const override { return name_; }
  const std::string& error() const override { return error_; }

 private:
  int fd_ = -1;
  std::string name_, error_;
};

// "HOST:PORT" with a port of 1-65535; false on anything else.
bool split_host_port(const std::string& text, std::string& host, std::uint16_t& port);

// A UDP socket connected to "HOST:PORT" (IPv4), close-on-exec, non-blocking if asked; -1
// with `error` saying why.
int open_connected_udp(const std::string& host_port, bool nonblocking, std::string& error);

// A UDP socket that listens on HOST (an IPv4 address) and PORT (0: one the kernel picks),
// close-on-exec and non-blocking: a shared session's clients, live cues. -1 with `error`
// saying why, and errno as the failing call left it (EADDRINUSE: another program is there).
int open_bound_udp(const std::string& host, std::uint16_t port, std::string& error);
// The port a bound socket listens on; 0 when it cannot be read.
std::uint16_t bound_port(int fd);

}  // namespace stewart::station
