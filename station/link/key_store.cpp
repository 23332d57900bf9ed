#include "link/key_store.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace stewart::station {

std::string default_key_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg != nullptr && xdg[0] == '/') return std::string(xdg) + "/stewart/key";
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : ".") + "/.config/stewart/key";
}

bool generate_key_file(const std::string& path, std::uint8_t (&key)[protocol::kKeySize], std::string& error) {
  const std::size_t slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) {
    // Each missing folder on the way, private.
    for (std::size_t i = 1; i <= slash; ++i) {
      if (i == slash || path[i] == '/') {
        const std::string dir = path.substr(0, i);
        if (mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
          error = "cannot create " + dir + ": " + std::strerror(errno);
          return false;
        }
      }
    }
  }
  if (getrandom(key, sizeof key, 0) != static_cast<ssize_t>(sizeof key)) {
    error = std::string("no random bytes from the kernel: ") + std::strerror(errno);
    return false;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    error = errno == EEXIST ? path + " exists already: not replaced"
                            : "cannot create " + path + ": " + std::strerror(errno);
    return false;
  }
  char text[2 * protocol::kKeySize + 1];
  for (std::size_t i = 0; i < protocol::kKeySize; ++i) std::snprintf(text + 2 * i, 3, "%02x", key[i]);
  text[2 * protocol::kKeySize] = '\n';
  const bool ok = ::write(fd, text, sizeof text) == static_cast<ssize_t>(sizeof text) && fsync(fd) == 0;
  ::close(fd);
  if (!ok) {
    error = "cannot write " + path;
    std::remove(path.c_str());
  }
  return ok;
}

}  // namespace stewart::station
