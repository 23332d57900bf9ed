// The IMU's serial port (a CP2102 on the myRIO's USB host port): raw 8N1 at 921600 baud
// through termios, non-blocking.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stewart::bsp::myrio {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool open(const char* path, const char*& error) noexcept;
  // What has arrived, up to `size` bytes; 0 if nothing, -1 if the port has gone.
  long read(std::uint8_t* out, std::size_t size) noexcept;
  int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace stewart::bsp::myrio
