// The salt of a provisioning (protocol/signed_command.hpp): 64 bits from the kernel's
// random source, fresh at every provisioning, so that the boot sessions of a key provisioned
// again (after an erase, or into a second platform) are never those of before. POSIX, for
// the myRIO's shell and the host tools alike; the Zynq, with no random source of its own,
// takes the provisioner's salt from provision_key.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>

namespace stewart::bsp {

// False with `error` saying why when the random source cannot be read.
inline bool random_salt(std::uint64_t& salt, const char*& error) noexcept {
  const int fd = ::open("/dev/urandom", O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open /dev/urandom";
    return false;
  }
  std::uint8_t b[8];
  std::size_t n = 0;
  for (ssize_t k; n < sizeof b && (k = ::read(fd, b + n, sizeof b - n)) > 0;) n += static_cast<std::size_t>(k);
  ::close(fd);
  if (n != sizeof b) {
    error = "cannot read /dev/urandom";
    return false;
  }
  salt = 0;
  for (int i = 0; i < 8; ++i) salt |= static_cast<std::uint64_t>(b[i]) << (8 * i);
  return true;
}

}  // namespace stewart::bsp
