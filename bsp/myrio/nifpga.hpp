// The few functions of NI's FPGA Interface C API this board needs, loaded at run time from
// libNiFpga.so with dlopen: no NI header or library is needed to build. The symbols are the
// library's own (NiFpgaDll_*); the types are the API's (session u32, status i32, < 0 error).
#pragma once

#include <cstdint>

namespace stewart::bsp::myrio {

class NiFpga {
 public:
  using Session = std::uint32_t;
  using Status = std::int32_t;

  NiFpga() = default;
  ~NiFpga();
  NiFpga(const NiFpga&) = delete;
  NiFpga& operator=(const NiFpga&) = delete;

  // Loads the library and opens the bitfile on the resource (downloading and running it if
  // needed). False with a message naming what failed.
  bool open(const char* library, const char* bitfile, const char* signature, const char* resource,
            const char*& error) noexcept;
  void close() noexcept;

  bool read_u16(std::uint32_t reg, std::uint16_t& v) noexcept;
  bool read_u8(std::uint32_t reg, std::uint8_t& v) noexcept;
  bool read_bool(std::uint32_t reg, bool& v) noexcept;
  bool write_u16(std::uint32_t reg, std::uint16_t v) noexcept;
  bool write_u8(std::uint32_t reg, std::uint8_t v) noexcept;
  Status last_status() const noexcept { return last_; }

 private:
  bool ok(Status s) noexcept {
    if (s < 0) last_ = s;
    return s >= 0;
  }
  void* lib_ = nullptr;
  Session session_ = 0;
  bool opened_ = false;
  Status last_ = 0;
  Status (*initialize_)() = nullptr;
  Status (*finalize_)() = nullptr;
  Status (*open_)(const char*, const char*, const char*, std::uint32_t, Session*) = nullptr;
  Status (*close_)(Session, std::uint32_t) = nullptr;
  Status (*read_u16_)(Session, std::uint32_t, std::uint16_t*) = nullptr;
  Status (*read_u8_)(Session, std::uint32_t, std::uint8_t*) = nullptr;
  Status (*read_bool_)(Session, std::uint32_t, std::uint8_t*) = nullptr;
  Status (*write_u16_)(Session, std::uint32_t, std::uint16_t) = nullptr;
  Status (*write_u8_)(Session, std::uint32_t, std::uint8_t) = nullptr;
};

}  // namespace stewart::bsp::myrio
