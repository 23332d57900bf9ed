#include "nifpga.hpp"

#include <dlfcn.h>

namespace stewart::bsp::myrio {
namespace {

template <class F>
bool bind(void* lib, const char* name, F& fn) noexcept {
  fn = reinterpret_cast<F>(dlsym(lib, name));
  return fn != nullptr;
}

}  // namespace

NiFpga::~NiFpga() { close(); }

bool NiFpga::open(const char* library, const char* bitfile, const char* signature, const char* resource,
                  const char*& error) noexcept {
  lib_ = dlopen(library, RTLD_NOW | RTLD_LOCAL);
  if (lib_ == nullptr) {
    error = dlerror();
    return false;
  }
  if (!bind(lib_, "NiFpgaDll_Initialize", initialize_) || !bind(lib_, "NiFpgaDll_Finalize", finalize_) ||
      !bind(lib_, "NiFpgaDll_Open", open_) || !bind(lib_, "NiFpgaDll_Close", close_) ||
      !bind(lib_, "NiFpgaDll_ReadU16", read_u16_) || !bind(lib_, "NiFpgaDll_ReadU8", read_u8_) ||
      !bind(lib_, "NiFpgaDll_ReadBool", read_bool_) || !bind(lib_, "NiFpgaDll_WriteU16", write_u16_) ||
      !bind(lib_, "NiFpgaDll_WriteU8", write_u8_)) {
    error = "libNiFpga.so lacks a NiFpgaDll_ function this board needs";
    return false;
  }
  if (!ok(initialize_())) {
    error = "NiFpga_Initialize failed";
    return false;
  }
  if (!ok(open_(bitfile, signature, resource, 0, &session_))) {
    error = "NiFpga_Open failed (bitfile, signature or resource; is another program using the FPGA?)";
    finalize_();
    return false;
  }
  opened_ = true;
  return true;
}

void NiFpga::close() noexcept {
  if (opened_) {
    close_(session_, 0);
    finalize_();
    opened_ = false;
  }
  if (lib_ != nullptr) {
    dlclose(lib_);
    lib_ = nullptr;
  }
}

bool NiFpga::read_u16(std::uint32_t reg, std::uint16_t& v) noexcept { return opened_ && ok(read_u16_(session_, reg, &v)); }
bool NiFpga::read_u8(std::uint32_t reg, std::uint8_t& v) noexcept { return opened_ && ok(read_u8_(session_, reg, &v)); }
bool NiFpga::read_bool(std::uint32_t reg, bool& v) noexcept {
  std::uint8_t b = 0;
  if (!opened_ || !ok(read_bool_(session_, reg, &b))) return false;
  v = b != 0;
  return true;
}
bool NiFpga::write_u16(std::uint32_t reg, std::uint16_t v) noexcept { return opened_ && ok(write_u16_(session_, reg, v)); }
bool NiFpga::write_u8(std::uint32_t reg, std::uint8_t v) noexcept { return opened_ && ok(write_u8_(session_, reg, v)); }

}  // namespace stewart::bsp::myrio
