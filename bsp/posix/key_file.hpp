// A signing key file (protocol/signed_command.hpp) as a person keeps one: 64 hexadecimal
// digits, optionally followed by a newline, in a file only its owner may read (like an ssh
// private key: a key others can read is refused, not used). POSIX, for the boards' shells
// and the host tools alike.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

#include "protocol/signed_command.hpp"

namespace stewart::bsp {

// 64 hex digits (either case) and at most one trailing newline.
inline bool parse_key_hex(const char* text, std::size_t n, std::uint8_t (&key)[protocol::kKeySize]) noexcept {
  if (n > 0 && text[n - 1] == '\n') --n;
  if (n > 0 && text[n - 1] == '\r') --n;
  if (n != 2 * protocol::kKeySize) return false;
  const auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < protocol::kKeySize; ++i) {
    const int hi = digit(text[2 * i]);
    const int lo = digit(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return true;
}

// Reads and checks a key file; false with `error` saying why.
inline bool read_key_file(const char* path, std::uint8_t (&key)[protocol::kKeySize], const char*& error) noexcept {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open the key file";
    return false;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    error = "the key file is not a regular file";
    return false;
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    ::close(fd);
    error = "the key file is open to others: chmod 600 it";
    return false;
  }
  char text[2 * protocol::kKeySize + 4];
  std::size_t n = 0;
  for (ssize_t k; n < sizeof text && (k = ::read(fd, text + n, sizeof text - n)) != 0;) {
    if (k < 0) {
      ::close(fd);
      error = "cannot read the key file";
      return false;
    }
    n += static_cast<std::size_t>(k);
  }
  ::close(fd);
  if (!parse_key_hex(text, n, key)) {
    error = "the key file must hold 64 hexadecimal digits";
    return false;
  }
  return true;
}

}  // namespace stewart::bsp
