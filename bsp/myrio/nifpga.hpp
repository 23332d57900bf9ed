// The few functions of NI's FPGA Interface C API this board needs, loaded at run time from
// libNiFpga.so with dlopen: no NI header or library is needed to build. The symbols are the
// library's own (NiFpgaDll_*), and only ones that NI's own wrapper (NiFpga.c, FPGA Interface
// C API 15.0) loads from it: that wrapper's NiFpga_Initialize and NiFpga_Finalize are its
// dlopen and dlclose, not library functions, so nothing here asks the library for them. The
// types are the API's: session u32, status i32 (0 success, < 0 error, > 0 warning).
//
// open() does what NI's MyRio_Open does: open the bitfile without running it, reset the VI
// (so no register keeps a value from whatever ran before), then run it. The caller then
// waits for the personality's SYSRDY.
#pragma once

#include <cstdint>

namespace stewart::bsp::myrio {

class NiFpga {
 public:
  using Session = std::uint32_t;
  using Status = std::int32_t;

  // Statuses of NiFpga.h that an operator may meet at start-up.
  static constexpr Status kFpgaAlreadyRunning = -61003;
  static constexpr Status kResourceNotFound = -52006;
  static constexpr Status kBitfileReadError = -63101;
  static constexpr Status kSignatureMismatch = -63106;
  static constexpr Status kInvalidResourceName = -63192;
  static constexpr Status kFpgaBusy = -61141;
  // What a status means, in NiFpga.h's words (shortened); "" if not one of the above.
  static const char* meaning(Status s) noexcept;

  NiFpga() = default;
  ~NiFpga();
  NiFpga(const NiFpga&) = delete;
  NiFpga& operator=(const NiFpga&) = delete;

  // Loads the library, opens the bitfile on the resource with `open_attribute` (NoRun),
  // resets and runs the VI. False with a message naming the step that failed and its status
  // (`error` points into this object, valid until the next call).
  bool open(const char* library, const char* bitfile, const char* signature, const char* resource,
            std::uint32_t open_attribute, const char*& error) noexcept;
  // Closes the session with attribute 0: NI resets the VI when its last session closes, so
  // every output of the personality goes back to its default (off).
  void close() noexcept;
  bool is_open() const noexcept { return opened_; }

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
  const char* failed(const char* step, Status s) noexcept;
  void* lib_ = nullptr;
  Session session_ = 0;
  bool opened_ = false;
  Status last_ = 0;
  char message_[200] = {};
  Status (*open_)(const char*, const char*, const char*, std::uint32_t, Session*) = nullptr;
  Status (*close_)(Session, std::uint32_t) = nullptr;
  Status (*reset_)(Session) = nullptr;
  Status (*run_)(Session, std::uint32_t) = nullptr;
  Status (*read_u16_)(Session, std::uint32_t, std::uint16_t*) = nullptr;
  Status (*read_u8_)(Session, std::uint32_t, std::uint8_t*) = nullptr;
  Status (*read_bool_)(Session, std::uint32_t, std::uint8_t*) = nullptr;
  Status (*write_u16_)(Session, std::uint32_t, std::uint16_t) = nullptr;
  Status (*write_u8_)(Session, std::uint32_t, std::uint8_t) = nullptr;
};

}  // namespace stewart::bsp::myrio
