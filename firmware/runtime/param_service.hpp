// The parameters as the link sees them (the param_* commands of protocol/link_layout.hpp):
// the store of values (param_store.hpp) with whether they changed since the last save or
// load, what the boot's load found, and the pages and values the link's answers carry.
// Persisting is the shell's: the image it writes is a SaveRequest (save_request.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "params/param_table.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/param_store.hpp"

namespace stewart::runtime {

class ParamService {
 public:
  explicit ParamService(const params::Profile& profile) noexcept : store_(profile) {}

  const ParamStore& store() const noexcept { return store_; }
  const params::RuntimeParams& values() const noexcept { return store_.values(); }
  ImageLoad load_result() const noexcept { return load_; }
  std::uint32_t seq() const noexcept { return seq_; }  // of the image last loaded or saved
  bool unsaved() const noexcept { return unsaved_; }

  // At boot: the shell's image (on ok, `key` receives its key record), or the defaults and
  // why there is no image. Either way nothing is unsaved.
  ImageLoad load(const std::uint8_t* image, std::size_t n, KeyRecord& key) noexcept;
  void load_defaults(ImageLoad why) noexcept;
  // A save of image `seq` was written.
  void saved(std::uint32_t seq) noexcept {
    seq_ = seq;
    unsaved_ = false;
  }

  // Changes, judged by the store (param_store.hpp); on none the values are unsaved.
  protocol::NackReason set(std::uint16_t id, double value, std::uint8_t mode_bit) noexcept {
    return changed(store_.set(id, value, mode_bit));
  }
  protocol::NackReason reset(std::uint16_t id, std::uint8_t mode_bit) noexcept {
    return changed(store_.reset(id, mode_bit));
  }
  protocol::NackReason set_calibration(const std::uint16_t (&retracted)[params::kFastChannels],
                                       const std::uint16_t (&extended)[params::kFastChannels]) noexcept {
    return changed(store_.set_calibration(retracted, extended));
  }

  // param_list's page (bad_argument for a count of 0 or beyond a page, or a first row past
  // the table) and a parameter's value, as payloads of message number `seq`: their length,
  // 0 when `size` is too small.
  static protocol::NackReason check_list(const protocol::Command& c) noexcept {
    return c.param_count == 0 || c.param_count > protocol::kParamPageEntries || c.param_first >= params::kParamCount
               ? protocol::NackReason::bad_argument
               : protocol::NackReason::none;
  }
  std::size_t encode_page(const protocol::Command& c, std::uint16_t seq, std::uint8_t* out,
                          std::size_t size) const noexcept;
  std::size_t encode_value(const protocol::Command& c, const params::ParamInfo& row, std::uint16_t seq,
                           std::uint8_t* out, std::size_t size) const noexcept;

 private:
  protocol::NackReason changed(protocol::NackReason r) noexcept {
    if (r == protocol::NackReason::none) unsaved_ = true;
    return r;
  }

  ParamStore store_;
  ImageLoad load_ = ImageLoad::missing;
  std::uint32_t seq_ = 0;
  bool unsaved_ = false;
};

}  // namespace stewart::runtime
