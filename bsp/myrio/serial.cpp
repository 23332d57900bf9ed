#include "serial.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

namespace stewart::bsp::myrio {

SerialPort::~SerialPort() {
  if (fd_ >= 0) close(fd_);
}

bool SerialPort::open(const char* path, const char*& error) noexcept {
  fd_ = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) {
    error = "cannot open the IMU's serial port";
    return false;
  }
  termios t{};
  if (tcgetattr(fd_, &t) != 0) {
    error = "the IMU's port is not a serial port";
    return false;
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, B921600) != 0 || cfsetospeed(&t, B921600) != 0 || tcsetattr(fd_, TCSANOW, &t) != 0) {
    error = "cannot set the IMU's port to 921600 baud 8N1";
    return false;
  }
  tcflush(fd_, TCIFLUSH);
  return true;
}

long SerialPort::read(std::uint8_t* out, std::size_t size) noexcept {
  const ssize_t n = ::read(fd_, out, size);
  if (n >= 0) return static_cast<long>(n);
  return errno == EAGAIN || errno == EINTR ? 0 : -1;
}

}  // namespace stewart::bsp::myrio
