#include "link/link_transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace stewart::station {
namespace {

// Waits for `fd` to be readable; 1 readable, 0 timed out, -1 error.
int wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  const int r = poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  return r;
}

bool baud_constant(unsigned baud, speed_t& out) {
  struct Row {
    unsigned baud;
    speed_t code;
  };
  static constexpr Row kRows[] = {{9600, B9600},      {19200, B19200},     {38400, B38400},     {57600, B57600},
                                  {115200, B115200},  {230400, B230400},   {460800, B460800},   {500000, B500000},
                                  {921600, B921600},  {1000000, B1000000}, {2000000, B2000000}, {3000000, B3000000},
                                  {4000000, B4000000}};
  for (const Row& r : kRows) {
    if (r.baud == baud) {
      out = r.code;
      return true;
    }
  }
  return false;
}

}  // namespace

bool split_host_port(const std::string& text, std::string& host, std::uint16_t& port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return false;
  const std::string digits = text.substr(colon + 1);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 5) return false;
  const long p = std::strtol(digits.c_str(), nullptr, 10);
  if (p < 1 || p > 65535) return false;
  host = text.substr(0, colon);
  port = static_cast<std::uint16_t>(p);
  return true;
}

int open_connected_udp(const std::string& host_port, bool nonblocking, std::string& error) {
  std::string host;
  std::uint16_t port = 0;
  if (!split_host_port(host_port, host, port)) {
    error = "'" + host_port + "' is not HOST:PORT";
    return -1;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
    error = "cannot resolve '" + host + "'";
    return -1;
  }
  sockaddr_in to{};
  std::memcpy(&to, res->ai_addr, sizeof to);
  freeaddrinfo(res);
  to.sin_port = htons(port);
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | (nonblocking ? SOCK_NONBLOCK : 0), 0);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
    error = std::string("cannot open a UDP socket to ") + host_port + ": " + std::strerror(errno);
    if (fd >= 0) close(fd);
    return -1;
  }
  return fd;
}

int open_bound_udp(const std::string& host, std::uint16_t port, std::string& error) {
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &at.sin_addr) != 1) {
    error = "'" + host + "' is not an IPv4 address";
    errno = EINVAL;
    return -1;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
    const int why = errno;
    error = "cannot listen on " + host + ":" + std::to_string(port) + ": " + std::strerror(why);
    if (fd >= 0) close(fd);
    errno = why;
    return -1;
  }
  return fd;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in at{};
  socklen_t len = sizeof at;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&at), &len) != 0) return 0;
  return ntohs(at.sin_port);
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) close(fd_);
}

bool UdpTransport::open(const std::string& host_port) {
  name_ = "udp:" + host_port;
  fd_ = open_connected_udp(host_port, false, error_);
  return fd_ >= 0;
}

bool UdpTransport::write(const std::uint8_t* data, std::size_t n) {
  // The board reads datagrams of up to 1024 bytes (bsp/posix/udp.hpp).
  constexpr std::size_t kMaxDatagram = 1024;
  while (n > 0) {
    const std::size_t k = n < kMaxDatagram ? n : kMaxDatagram;
    const ssize_t sent = ::send(fd_, data, k, 0);
    if (sent != static_cast<ssize_t>(k)) {
      // A refused send is the ICMP of an earlier datagram: nothing listens there.
      error_ = errno == ECONNREFUSED ? "nothing listens on " + name_ : std::string("send: ") + std::strerror(errno);
      return false;
    }
    data += k;
    n -= k;
  }
  return true;
}

long UdpTransport::read(std::uint8_t* out, std::size_t size, int timeout_ms) {
  const int r = wait_readable(fd_, timeout_ms);
  if (r <= 0) return r;
  const ssize_t n = ::recv(fd_, out, size, 0);
  if (n >= 0) return static_cast<long>(n);
  if (errno == EINTR || errno == EAGAIN) return 0;
  if (errno == ECONNREFUSED) {
    // Port unreachable: nobody there now, which may change (a board rebooting); the
    // session reports it as silence, and says so in its health.
    error_ = "nothing listens on " + name_;
    return 0;
  }
  error_ = std::string("recv: ") + std::strerror(errno);
  return -1;
}

SerialTransport::~SerialTransport() {
  if (fd_ >= 0) close(fd_);
}

bool SerialTransport::open(const std::string& path, unsigned baud) {
  name_ = "serial:" + path;
  speed_t code{};
  if (!baud_constant(baud, code)) {
    error_ = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error_ = "cannot open " + path + ": " + std::strerror(errno) +
             (errno == EACCES ? " (is this user in the dialout group?)" : "");
    return false;
  }
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    error_ = path + " is not a serial port";
    return false;
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, code) != 0 || cfsetospeed(&t, code) != 0 || tcsetattr(fd_, TCSANOW, &t) != 0) {
    error_ = "cannot set " + path + " to " + std::to_string(baud) + " baud 8N1";
    return false;
  }
  tcflush(fd_, TCIOFLUSH);
  return true;
}

bool SerialTransport::write(const std::uint8_t* data, std::size_t n) {
  // Bounded: a port that takes nothing for a second has gone.
  for (int stalls = 0; n > 0;) {
    const ssize_t k = ::write(fd_, data, n);
    if (k > 0) {
      data += k;
      n -= static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno != EAGAIN && errno != EINTR) {
      error_ = name_ + ": " + std::strerror(errno);
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 100) == 0 && ++stalls >= 10) {
      error_ = name_ + " takes no more bytes";
      return false;
    }
  }
  return true;
}

long SerialTransport::read(std::uint8_t* out, std::size_t size, int timeout_ms) {
  const int r = wait_readable(fd_, timeout_ms);
  if (r <= 0) return r;
  const ssize_t n = ::read(fd_, out, size);
  if (n > 0) return static_cast<long>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  error_ = n == 0 ? name_ + " was closed (unplugged?)" : name_ + ": " + std::strerror(errno);
  return -1;
}

}  // namespace stewart::station
