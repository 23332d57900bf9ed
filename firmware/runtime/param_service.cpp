#include "runtime/param_service.hpp"

#include <cstring>

namespace stewart::runtime {

using protocol::NackReason;

ImageLoad ParamService::load(const std::uint8_t* image, std::size_t n, KeyRecord& key) noexcept {
  std::uint32_t seq = 0;
  load_ = store_.load_image(image, n, key, seq);
  if (load_ == ImageLoad::ok) seq_ = seq;
  unsaved_ = false;
  return load_;
}

void ParamService::load_defaults(ImageLoad why) noexcept {
  KeyRecord none;
  std::uint32_t seq = 0;
  store_.load_image(nullptr, 0, none, seq);  // the defaults
  load_ = why == ImageLoad::ok ? ImageLoad::missing : why;
  unsaved_ = false;
}

std::size_t ParamService::encode_page(const protocol::Command& c, std::uint16_t seq, std::uint8_t* out,
                                      std::size_t size) const noexcept {
  protocol::ParamPage page{};
  page.seq = seq;
  page.command_seq = c.seq;
  page.total = static_cast<std::uint16_t>(params::kParamCount);
  page.first = c.param_first;
  const params::RuntimeParams defaults = store_.defaults();
  for (std::size_t k = 0; k < protocol::kParamPageEntries && k < c.param_count; ++k) {
    const std::size_t index = static_cast<std::size_t>(c.param_first) + k;
    if (index >= params::kParamCount) break;
    const params::ParamInfo& row = params::kParamTable[index];
    protocol::ParamEntry& e = page.entry[k];
    e.id = row.id;
    e.type = static_cast<std::uint8_t>(row.type);
    e.modes = row.modes;
    e.value = row.get(store_.values());
    e.default_value = row.get(defaults);
    e.min = row.min;
    e.max = row.max;
    e.modified = store_.modified(row) ? 1U : 0U;
    std::strncpy(e.name, row.name, protocol::kParamNameField - 1);
    std::strncpy(e.unit, row.unit, protocol::kParamUnitField - 1);
    ++page.count;
  }
  return protocol::encode_param_page(page, out, size);
}

std::size_t ParamService::encode_value(const protocol::Command& c, const params::ParamInfo& row, std::uint16_t seq,
                                       std::uint8_t* out, std::size_t size) const noexcept {
  const protocol::ParamValue v{seq, c.seq, row.id, row.get(store_.values()),
                               static_cast<std::uint8_t>(store_.modified(row) ? 1U : 0U)};
  return protocol::encode_param_value(v, out, size);
}

}  // namespace stewart::runtime
