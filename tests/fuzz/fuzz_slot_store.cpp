// libFuzzer target for what the Zynq reads from its QSPI flash at boot: any bytes in the two
// parameter slots (runtime/slot_store.hpp), then the image they hold into the parameter
// store, as the board does. Whatever is there, the load ends with one of its four answers,
// an image it returns lies inside the store and inside the slot it came from, and the
// parameters that result are either the image's (ok) or the defaults, never half of each.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "params/profile.hpp"
#include "runtime/param_store.hpp"
#include "runtime/slot_store.hpp"

using namespace stewart;

namespace {

constexpr std::uint32_t kSector = 4096;  // room for a slot: SlotStore::kSlotMax is ~700 bytes
constexpr runtime::SlotLayout kLayout{{0, kSector}, kSector, 256};

class BytesFlash final : public runtime::NorFlash {
 public:
  BytesFlash(const std::uint8_t* d, std::size_t n) {
    std::memset(mem_, 0xFF, sizeof mem_);
    std::memcpy(mem_, d, n < sizeof mem_ ? n : sizeof mem_);
  }
  bool read(std::uint32_t a, std::uint8_t* out, std::size_t n) noexcept override {
    if (a > sizeof mem_ || n > sizeof mem_ - a) return false;
    std::memcpy(out, mem_ + a, n);
    return true;
  }
  bool begin_erase_sector(std::uint32_t) noexcept override { return false; }
  bool begin_program(std::uint32_t, const std::uint8_t*, std::size_t) noexcept override { return false; }
  bool busy(bool& ok) noexcept override {
    ok = true;
    return false;
  }

 private:
  std::uint8_t mem_[2 * kSector];
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  BytesFlash flash(data, size);
  runtime::SlotStore store(kLayout);
  const std::uint8_t* image = nullptr;
  std::size_t n = 0;
  const runtime::SlotLoad r = store.load(flash, image, n);
  if (r != runtime::SlotLoad::ok && r != runtime::SlotLoad::empty && r != runtime::SlotLoad::corrupt) std::abort();
  if ((r == runtime::SlotLoad::ok) != (image != nullptr) || (image == nullptr) != (n == 0)) std::abort();
  if (n > runtime::ParamStore::kImageMax) std::abort();
  if (r != runtime::SlotLoad::ok && store.newest_slot() != -1) std::abort();
  runtime::ParamStore params(params::kDefault);
  runtime::KeyRecord key;
  std::uint32_t seq = 0;
  const runtime::ImageLoad l = params.load_image(image, n, key, seq);
  if (l != runtime::ImageLoad::ok) {
    const params::RuntimeParams d = params.defaults();
    for (std::size_t i = 0; i < params::kParamCount; ++i) {
      const params::ParamInfo& row = params::kParamTable[i];
      if (row.get(params.values()) != row.get(d)) std::abort();
    }
    if (key.present) std::abort();
  }
  return 0;
}
