#include "param_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace stewart::bsp::myrio {
namespace {

constexpr std::size_t kPathMax = 512;

bool write_all(int fd, const std::uint8_t* p, std::size_t n) noexcept {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// The folder of `path` ("." when it has none), into `out`.
void folder_of(const char* path, char* out, std::size_t size) noexcept {
  const char* slash = std::strrchr(path, '/');
  if (slash == nullptr) {
    std::snprintf(out, size, ".");
  } else if (slash == path) {
    std::snprintf(out, size, "/");
  } else {
    std::snprintf(out, size, "%.*s", static_cast<int>(slash - path), path);
  }
}

}  // namespace

ParamFileRead read_param_file(const char* path, std::uint8_t* out, std::size_t size, std::size_t& n,
                              const char*& error) noexcept {
  n = 0;
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return ParamFileRead::missing;
    error = "cannot open the parameter file";
    return ParamFileRead::error;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    error = "the parameter file is not a regular file";
    return ParamFileRead::error;
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    ::close(fd);
    error = "the parameter file (it holds the signing key) is open to others: chmod 600 it";
    return ParamFileRead::error;
  }
  if (static_cast<std::size_t>(st.st_size) > size) {
    ::close(fd);
    error = "the parameter file is longer than any image";
    return ParamFileRead::error;
  }
  while (n < size) {
    const ssize_t k = ::read(fd, out + n, size - n);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      ::close(fd);
      error = "cannot read the parameter file";
      return ParamFileRead::error;
    }
    if (k == 0) break;
    n += static_cast<std::size_t>(k);
  }
  ::close(fd);
  return ParamFileRead::ok;
}

bool write_param_file(const char* path, const std::uint8_t* data, std::size_t n, const char*& error) noexcept {
  char tmp[kPathMax];
  char dir[kPathMax];
  if (std::snprintf(tmp, sizeof tmp, "%s.tmp", path) >= static_cast<int>(sizeof tmp)) {
    error = "the parameter path is too long";
    return false;
  }
  folder_of(path, dir, sizeof dir);
  // The folder itself on first use (/etc/stewart on a fresh board), root's alone; a missing
  // parent is an error below.
  if (mkdir(dir, 0700) != 0 && errno != EEXIST) {
    error = "cannot create the parameter folder";
    return false;
  }
  const int fd = ::open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    error = "cannot create the temporary parameter file";
    return false;
  }
  // O_CREAT's mode applies only to a new file: a stale .tmp keeps its own, so set it.
  const bool written = fchmod(fd, 0600) == 0 && write_all(fd, data, n) && fsync(fd) == 0;
  if (::close(fd) != 0 || !written) {
    ::unlink(tmp);
    error = "cannot write the temporary parameter file";
    return false;
  }
  if (std::rename(tmp, path) != 0) {
    ::unlink(tmp);
    error = "cannot rename the temporary parameter file into place";
    return false;
  }
  const int dfd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) {
    error = "cannot open the parameter folder to sync it";
    return false;
  }
  const bool synced = fsync(dfd) == 0;
  ::close(dfd);
  if (!synced) {
    error = "cannot sync the parameter folder";
    return false;
  }
  return true;
}

}  // namespace stewart::bsp::myrio
