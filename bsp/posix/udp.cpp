#include "udp.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace stewart::bsp::myrio {
namespace {

bool resolve(const char* host, std::uint16_t port, sockaddr_in& out) noexcept {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host, nullptr, &hints, &res) != 0 || res == nullptr) return false;
  std::memcpy(&out, res->ai_addr, sizeof out);
  freeaddrinfo(res);
  out.sin_port = htons(port);
  return true;
}

}  // namespace

UdpPort::~UdpPort() {
  if (fd_ >= 0) close(fd_);
}

bool UdpPort::listen(const char* bind_host, std::uint16_t port, const char* peer_host, std::uint16_t peer_port,
                     const char*& error) noexcept {
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) {
    error = "cannot open a UDP socket";
    return false;
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind_host != nullptr && !resolve(bind_host, port, local)) {
    error = "cannot resolve the address to listen on";
    return false;
  }
  local.sin_port = htons(port);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    error = "cannot bind the link's UDP port (in use?)";
    return false;
  }
  if (peer_host != nullptr) {
    if (!resolve(peer_host, peer_port, peer_)) {
      error = "cannot resolve the link peer";
      return false;
    }
    have_peer_ = fixed_peer_ = true;
  }
  return true;
}

bool UdpPort::connect(const char* host, std::uint16_t port, const char*& error) noexcept {
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) {
    error = "cannot open a UDP socket";
    return false;
  }
  if (!resolve(host, port, peer_)) {
    error = "cannot resolve the host to connect to";
    return false;
  }
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) != 0) {
    error = "cannot connect the UDP socket to the host";
    return false;
  }
  have_peer_ = fixed_peer_ = true;
  return true;
}

long UdpPort::receive(std::uint8_t* out, std::size_t size, int timeout_ms) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, timeout_ms);
  if (ready == 0 || (ready < 0 && errno == EINTR)) return 0;
  if (ready < 0) return -1;
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = recvfrom(fd_, out, size, 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return errno == EINTR || errno == EAGAIN ? 0 : -1;
  if (!fixed_peer_) {
    last_from_ = from;  // adopted only once it proves itself (adopt_last_sender)
    have_last_from_ = true;
  }
  return static_cast<long>(n);
}

void UdpPort::write(const std::uint8_t* data, std::size_t n) noexcept {
  if (!have_peer_) {
    dropped_ += static_cast<std::uint32_t>(n);
    return;
  }
  while (n > 0) {
    const std::size_t k = n < kMaxDatagram ? n : kMaxDatagram;
    const ssize_t sent = sendto(fd_, data, k, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (sent != static_cast<ssize_t>(k)) dropped_ += static_cast<std::uint32_t>(k);
    data += k;
    n -= k;
  }
}

std::uint16_t UdpPort::local_port() const noexcept {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

void UdpPort::answer_last_sender(const std::uint8_t* data, std::size_t n) noexcept {
  if (fixed_peer_) {
    write(data, n);
    return;
  }
  if (!have_last_from_ || n == 0 || n > kMaxDatagram) return;
  if (sendto(fd_, data, n, 0, reinterpret_cast<const sockaddr*>(&last_from_), sizeof last_from_) !=
      static_cast<ssize_t>(n)) {
    dropped_ += static_cast<std::uint32_t>(n);
  }
}

void UdpPort::adopt_last_sender() noexcept {
  if (fixed_peer_ || !have_last_from_) return;
  peer_ = last_from_;
  have_peer_ = true;
}

bool parse_port(const char* text, std::uint16_t& port) noexcept {
  char* end = nullptr;
  errno = 0;
  const long p = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || p < 1 || p > 65535) return false;
  port = static_cast<std::uint16_t>(p);
  return true;
}

bool parse_host_port(const char* text, char* host, std::size_t host_size, std::uint16_t& port) noexcept {
  const char* colon = std::strrchr(text, ':');
  if (colon == nullptr || colon == text) return false;
  const std::size_t hn = static_cast<std::size_t>(colon - text);
  if (hn + 1 > host_size || !parse_port(colon + 1, port)) return false;
  std::memcpy(host, text, hn);
  host[hn] = '\0';
  return true;
}

}  // namespace stewart::bsp::myrio
