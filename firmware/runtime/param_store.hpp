// The parameter store (docs/architecture.md 11): the values of params::kParamTable the firmware
// runs with, the rules a change must pass, and the byte image a board's shell persists.
//
// A set is judged whole before anything changes: a known id, a finite value, an integer
// where the row says so, the row's range, a mode the row allows, and then the rules across
// values on the set as it would be (fits_fast_loop below). A refused set leaves every value
// as it was. The Firmware turns an accepted change into a new fast-loop calibration, which
// the tick adopts whole between two ticks, and new EKF noise figures (runtime/firmware.hpp).
//
// The image (docs/parameters.md has the bytes): magic, format version, a sequence number
// the shell increments per save, every value by id, the signing key record, and a CRC-32
// over all of it. A missing, short, corrupt or inconsistent image loads as the defaults
// and says why; an id the firmware does not know (a newer image) is skipped. Format 1 (a
// key record without the salt and the boot count) still loads, as salt 0 and boot 0.
#pragma once

#include <cstddef>
#include <cstdint>

#include "params/param_table.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::runtime {

// The rules across values that the fast loop's formats impose (fastloop/config.hpp).
bool fits_fast_loop(const params::FastLoop& p) noexcept;

// The signing key (protocol/signed_command.hpp) travels in the image but never on the link.
struct KeyRecord {
  bool present = false;
  std::uint8_t key_id = 0;
  std::uint8_t key[32] = {};
  std::uint64_t stamp_high_water = 0;  // newest command stamp accepted when it was saved
  // The boot sessions' inputs (protocol/signed_command.hpp): the provisioner's salt, and the
  // boots since, raised and stored at every boot before the first command is taken.
  std::uint64_t salt = 0;
  std::uint32_t boots = 0;
  static constexpr std::uint32_t kBootsMax = 0xFFFFFFFFU;
};

enum class ImageLoad : std::uint8_t {
  ok = 0,
  missing = 1,       // no image (the shell had none, or a zero-length one)
  corrupt = 2,       // wrong magic, format, length or CRC
  inconsistent = 3,  // a value out of its range or a set the rules refuse
};
const char* to_string(ImageLoad r) noexcept;

class ParamStore {
 public:
  explicit ParamStore(const params::Profile& profile) noexcept;

  const params::RuntimeParams& values() const noexcept { return values_; }
  // Computed, not kept: the store holds one set of values (the Zynq's RAM is tight).
  params::RuntimeParams defaults() const noexcept { return params::default_runtime_params(profile_); }
  bool modified(const params::ParamInfo& p) const noexcept;

  // `mode_bit` is the current supervisor mode as a params::kIn* bit.
  protocol::NackReason set(std::uint16_t id, double value, std::uint8_t mode_bit) noexcept;
  // One parameter (or, with kAllParams, every one) back to its default, under the same
  // mode rule as a set (all: allowed only where every row allows it).
  static constexpr std::uint16_t kAllParams = 0xFFFF;
  protocol::NackReason reset(std::uint16_t id, std::uint8_t mode_bit) noexcept;
  // Every leg's calibration at once (the calibration routine's result), judged whole like
  // a set: each code in its row's range, then the rules across values. No mode rule: the
  // routine runs only where the Firmware starts it.
  protocol::NackReason set_calibration(const std::uint16_t (&retracted)[params::kFastChannels],
                                       const std::uint16_t (&extended)[params::kFastChannels]) noexcept;

  static constexpr std::size_t kImageHeader = 4 + 2 + 2 + 4;
  static constexpr std::size_t kImageKey = 1 + 1 + 32 + 8 + 8 + 4;
  static constexpr std::size_t kImageKeyFormat1 = 1 + 1 + 32 + 8;
  // Every row of the table, 2 bytes of id and 8 of value each.
  static constexpr std::size_t kImageMax = kImageHeader + params::kParamRowCount * (2 + 8) + kImageKey + 4;
  // Returns the image length, 0 if `size` is too small.
  std::size_t encode_image(std::uint32_t seq, const KeyRecord& key, std::uint8_t* out, std::size_t size) const noexcept;
  // On ok the values (and `key`) are replaced; otherwise the defaults are loaded and `key`
  // is left absent. `seq` receives the image's sequence number on ok.
  ImageLoad load_image(const std::uint8_t* data, std::size_t n, KeyRecord& key, std::uint32_t& seq) noexcept;

 private:
  protocol::NackReason check(const params::ParamInfo& row, double value) const noexcept;

  const params::Profile& profile_;
  params::RuntimeParams values_;
};

}  // namespace stewart::runtime
