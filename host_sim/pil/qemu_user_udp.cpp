#include "pil/qemu_user_udp.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace stewart::sim {

QemuUserUdp::~QemuUserUdp() {
  if (fd_ >= 0) close(fd_);
}

bool QemuUserUdp::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool QemuUserUdp::start(const std::string& binary) {
  if (access(binary.c_str(), R_OK) != 0) return fail("cannot read the binary '" + binary + "'");
  fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) return fail(std::string("socket: ") + std::strerror(errno));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  local.sin_port = 0;
  socklen_t len = sizeof local;
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0 ||
      getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len) != 0) {
    return fail(std::string("bind: ") + std::strerror(errno));
  }
  const std::string where = "127.0.0.1:" + std::to_string(ntohs(local.sin_port));
  const char* argv[] = {"qemu-arm", "-L", kArmelRuntime, binary.c_str(), "--pil", where.c_str(), nullptr};
  std::string why;
  return child_.spawn(argv, -1, -1, {fd_}, why) || fail(why);
}

bool QemuUserUdp::send(const std::uint8_t* data, std::size_t n) {
  if (!have_peer_) return fail("the binary has not announced itself yet");
  while (n > 0) {
    const std::size_t k = n < 1024 ? n : 1024;
    const ssize_t sent = sendto(fd_, data, k, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (sent < 0 && errno == EINTR) continue;
    if (sent != static_cast<ssize_t>(k)) return fail(std::string("sendto: ") + std::strerror(errno));
    data += k;
    n -= k;
  }
  return true;
}

long QemuUserUdp::receive(std::uint8_t* out, std::size_t size, int timeout_ms) {
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, timeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      if (child_.exited()) {
        fail("qemu-arm exited");
        return -1;
      }
      return 0;
    }
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(fd_, out, size, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      fail(std::string("recvfrom: ") + std::strerror(errno));
      return -1;
    }
    peer_ = from;
    have_peer_ = true;
    return static_cast<long>(n);
  }
}

}  // namespace stewart::sim
