#include "runtime/param_store.hpp"

#include <cmath>

#include "fastloop/config.hpp"
#include "protocol/bytes.hpp"
#include "protocol/crc32.hpp"

namespace stewart::runtime {
namespace {

using protocol::NackReason;
constexpr std::uint32_t kImageMagic = 0x50575453U;  // "STWP" little-endian
constexpr std::uint16_t kImageFormat = 2;
constexpr std::uint16_t kImageFormatNoSession = 1;  // read, never written

static_assert(params::kInBoot == 1U << 0 && params::kInRun == 1U << 3 && params::kInFault == 1U << 4 &&
                  params::kInCalibrate == 1U << 5,
              "mode bits follow runtime::Mode");

std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace

bool fits_fast_loop(const params::FastLoop& p) noexcept { return fastloop::fits(p); }

const char* to_string(ImageLoad r) noexcept {
  switch (r) {
    case ImageLoad::ok: return "ok";
    case ImageLoad::missing: return "missing";
    case ImageLoad::corrupt: return "corrupt";
    case ImageLoad::inconsistent: return "inconsistent";
  }
  return "unknown";
}

ParamStore::ParamStore(const params::Profile& profile) noexcept
    : profile_(profile), values_(params::default_runtime_params(profile)) {}

bool ParamStore::modified(const params::ParamInfo& p) const noexcept { return p.get(values_) != p.get(defaults()); }

NackReason ParamStore::check(const params::ParamInfo& row, double value) const noexcept {
  if (!std::isfinite(value)) return NackReason::not_finite;
  if (row.type == params::ParamType::integer && std::floor(value) != value) return NackReason::bad_argument;
  if (value < row.min || value > row.max) return NackReason::out_of_range;
  return NackReason::none;
}

NackReason ParamStore::set(std::uint16_t id, double value, std::uint8_t mode_bit) noexcept {
  const params::ParamInfo* row = params::find_param(id);
  if (row == nullptr) return NackReason::unknown_param;
  if (row->modes == params::kCompiledIn) return NackReason::read_only;
  const NackReason r = check(*row, value);
  if (r != NackReason::none) return r;
  if ((row->modes & mode_bit) == 0U) return NackReason::wrong_mode;
  params::RuntimeParams next = values_;
  row->set(next, value);
  if (!fits_fast_loop(next.fast)) return NackReason::inconsistent;
  values_ = next;
  return NackReason::none;
}

NackReason ParamStore::set_calibration(const std::uint16_t (&retracted)[params::kFastChannels],
                                       const std::uint16_t (&extended)[params::kFastChannels]) noexcept {
  params::RuntimeParams next = values_;
  for (int i = 0; i < params::kFastChannels; ++i) {
    next.fast.adc_code_retracted[i] = retracted[i];
    next.fast.adc_code_extended[i] = extended[i];
  }
  // Each through its row, so that the rows' ranges are the one statement of what is allowed.
  for (std::size_t k = 0; k < params::kParamCount; ++k) {
    const params::ParamInfo& row = params::kParamTable[k];
    const double v = row.get(next);
    if (v != row.get(values_) && check(row, v) != NackReason::none) return NackReason::out_of_range;
  }
  if (!fits_fast_loop(next.fast)) return NackReason::inconsistent;
  values_ = next;
  return NackReason::none;
}

NackReason ParamStore::reset(std::uint16_t id, std::uint8_t mode_bit) noexcept {
  if (id == kAllParams) {
    for (std::size_t i = 0; i < params::kParamCount; ++i) {
      const std::uint8_t m = params::kParamTable[i].modes;
      if (m != params::kCompiledIn && (m & mode_bit) == 0U) return NackReason::wrong_mode;
    }
    values_ = defaults();
    return NackReason::none;
  }
  const params::ParamInfo* row = params::find_param(id);
  if (row == nullptr) return NackReason::unknown_param;
  if (row->modes == params::kCompiledIn) return NackReason::none;  // always at its default
  return set(id, row->get(defaults()), mode_bit);
}

std::size_t ParamStore::encode_image(std::uint32_t seq, const KeyRecord& key, std::uint8_t* out,
                                     std::size_t size) const noexcept {
  const std::size_t n = kImageHeader + params::kParamCount * (2 + 8) + kImageKey + 4;
  static_assert(kImageMax >= kImageHeader + 4 + kImageKey, "image header");
  if (out == nullptr || size < n || n > kImageMax) return 0;
  protocol::ByteWriter w(out);
  w.u32(kImageMagic);
  w.u16(kImageFormat);
  w.u16(static_cast<std::uint16_t>(params::kParamCount));
  w.u32(seq);
  for (std::size_t i = 0; i < params::kParamCount; ++i) {
    const params::ParamInfo& row = params::kParamTable[i];
    w.u16(row.id);
    w.f64(row.get(values_));
  }
  w.u8(key.present ? 1U : 0U);
  w.u8(key.key_id);
  for (std::uint8_t b : key.key) w.u8(key.present ? b : 0U);
  w.u64(key.stamp_high_water);
  w.u64(key.present ? key.salt : 0U);
  w.u32(key.present ? key.boots : 0U);
  protocol::Crc32 crc;
  crc.add(out, w.size());
  w.u32(crc.value());
  return w.size();
}

ImageLoad ParamStore::load_image(const std::uint8_t* data, std::size_t n, KeyRecord& key, std::uint32_t& seq) noexcept {
  values_ = defaults();
  key = KeyRecord{};
  if (data == nullptr || n == 0) return ImageLoad::missing;
  if (n < kImageHeader + kImageKeyFormat1 + 4 || n > kImageMax) return ImageLoad::corrupt;
  protocol::Crc32 crc;
  crc.add(data, n - 4);
  if (crc.value() != get_u32(data + n - 4)) return ImageLoad::corrupt;
  protocol::ByteReader r(data);
  if (r.u32() != kImageMagic) return ImageLoad::corrupt;
  const std::uint16_t format = r.u16();
  if (format != kImageFormat && format != kImageFormatNoSession) return ImageLoad::corrupt;
  const std::size_t key_size = format == kImageFormat ? kImageKey : kImageKeyFormat1;
  const std::uint16_t count = r.u16();
  const std::uint32_t image_seq = r.u32();
  if (n != kImageHeader + static_cast<std::size_t>(count) * (2 + 8) + key_size + 4) return ImageLoad::corrupt;
  params::RuntimeParams next = defaults();
  for (std::uint16_t i = 0; i < count; ++i) {
    const std::uint16_t id = r.u16();
    const double v = r.f64();
    const params::ParamInfo* row = params::find_param(id);
    // Written by a newer firmware, or compiled in here: this build's value stands.
    if (row == nullptr || row->modes == params::kCompiledIn) continue;
    if (check(*row, v) != NackReason::none) return ImageLoad::inconsistent;
    row->set(next, v);
  }
  if (!fits_fast_loop(next.fast)) return ImageLoad::inconsistent;
  KeyRecord k;
  k.present = r.u8() == 1U;
  k.key_id = r.u8();
  r.bytes(k.key, sizeof k.key);
  k.stamp_high_water = r.u64();
  if (format == kImageFormat) {
    k.salt = r.u64();
    k.boots = r.u32();
  }
  values_ = next;
  key = k;
  seq = image_seq;
  return ImageLoad::ok;
}

}  // namespace stewart::runtime
