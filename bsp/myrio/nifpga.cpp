#include "nifpga.hpp"

#include <dlfcn.h>

#include <cstdio>

namespace stewart::bsp::myrio {
namespace {

template <class F>
bool bind(void* lib, const char* name, F& fn, const char*& missing) noexcept {
  fn = reinterpret_cast<F>(dlsym(lib, name));
  if (fn == nullptr) missing = name;
  return fn != nullptr;
}

}  // namespace

const char* NiFpga::meaning(Status s) noexcept {
  switch (s) {
    case kFpgaAlreadyRunning: return "the FPGA is already running";
    case kResourceNotFound: return "a required resource was not found (the NiFpga library or the RIO resource)";
    case kBitfileReadError: return "the bitfile cannot be read: is it in /var/local/natinst/bitfiles/ (--bitfile)?";
    case kSignatureMismatch: return "the bitfile's signature is not the one this build expects: another personality";
    case kInvalidResourceName: return "no RIO device by that resource name";
    case kFpgaBusy: return "the FPGA is busy: stop the program (or LabVIEW) that uses it";
    default: return "";
  }
}

NiFpga::~NiFpga() { close(); }

const char* NiFpga::failed(const char* step, Status s) noexcept {
  const char* m = meaning(s);
  std::snprintf(message_, sizeof message_, "%s failed: status %d%s%s", step, static_cast<int>(s),
                *m != '\0' ? ", " : "", m);
  return message_;
}

bool NiFpga::open(const char* library, const char* bitfile, const char* signature, const char* resource,
                  std::uint32_t open_attribute, const char*& error) noexcept {
  close();
  // Lazy binding, as NI's wrapper loads it: a symbol this board never calls is never resolved.
  lib_ = dlopen(library, RTLD_LAZY | RTLD_LOCAL);
  if (lib_ == nullptr) {
    error = dlerror();
    return false;
  }
  const char* missing = "";
  if (!bind(lib_, "NiFpgaDll_Open", open_, missing) || !bind(lib_, "NiFpgaDll_Close", close_, missing) ||
      !bind(lib_, "NiFpgaDll_Reset", reset_, missing) || !bind(lib_, "NiFpgaDll_Run", run_, missing) ||
      !bind(lib_, "NiFpgaDll_ReadU16", read_u16_, missing) || !bind(lib_, "NiFpgaDll_ReadU8", read_u8_, missing) ||
      !bind(lib_, "NiFpgaDll_ReadBool", read_bool_, missing) ||
      !bind(lib_, "NiFpgaDll_WriteU16", write_u16_, missing) || !bind(lib_, "NiFpgaDll_WriteU8", write_u8_, missing)) {
    std::snprintf(message_, sizeof message_, "%s has no %s (not NI's FPGA Interface library?)", library, missing);
    error = message_;
    dlclose(lib_);
    lib_ = nullptr;
    return false;
  }
  Status s = open_(bitfile, signature, resource, open_attribute, &session_);
  if (!ok(s)) {
    error = failed("NiFpga_Open", s);
    return false;
  }
  opened_ = true;
  s = reset_(session_);
  if (!ok(s)) {
    error = failed("NiFpga_Reset", s);
    close();
    return false;
  }
  // After a reset the VI is stopped; "already running" (as an error or a warning) would say
  // another session started it in between, which NI's MyRio_Open also lets pass.
  s = run_(session_, 0);
  if (s != kFpgaAlreadyRunning && s != -kFpgaAlreadyRunning && !ok(s)) {
    error = failed("NiFpga_Run", s);
    close();
    return false;
  }
  return true;
}

void NiFpga::close() noexcept {
  if (opened_) {
    close_(session_, 0);
    opened_ = false;
  }
  if (lib_ != nullptr) {
    dlclose(lib_);
    lib_ = nullptr;
  }
}

bool NiFpga::read_u16(std::uint32_t reg, std::uint16_t& v) noexcept {
  return opened_ && ok(read_u16_(session_, reg, &v));
}
bool NiFpga::read_u8(std::uint32_t reg, std::uint8_t& v) noexcept { return opened_ && ok(read_u8_(session_, reg, &v)); }
bool NiFpga::read_bool(std::uint32_t reg, bool& v) noexcept {
  std::uint8_t b = 0;
  if (!opened_ || !ok(read_bool_(session_, reg, &b))) return false;
  v = b != 0;
  return true;
}
bool NiFpga::write_u16(std::uint32_t reg, std::uint16_t v) noexcept {
  return opened_ && ok(write_u16_(session_, reg, v));
}
bool NiFpga::write_u8(std::uint32_t reg, std::uint8_t v) noexcept { return opened_ && ok(write_u8_(session_, reg, v)); }

}  // namespace stewart::bsp::myrio
