// The one save in flight: the image (parameters and key record, param_store.hpp) the board's
// shell is asked to write, and the command that waits for it to be written (param_save, a
// provisioning over the link). A newer request replaces an image not yet written; the
// command waiting for the older one is still answered when the write ends.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_messages.hpp"
#include "runtime/param_store.hpp"

namespace stewart::runtime {

class SaveRequest {
 public:
  // What a finished write answers: the command that waited for it, if one did.
  struct Finished {
    bool was_pending = false;
    bool answer = false;
    protocol::MsgType command = protocol::MsgType::param_save;
    std::uint16_t command_seq = 0;
    std::uint32_t seq = 0;  // the image's sequence number
  };

  // Asks for image `seq` of these values and this key record; false (nothing asked) when
  // the image cannot be made. `answer`: `command` waits for the write.
  bool request(const ParamStore& store, const KeyRecord& key, std::uint32_t seq, bool answer, protocol::MsgType command,
               std::uint16_t command_seq) noexcept;
  // The shell's write ended (ok or not).
  Finished finish() noexcept;

  bool pending() const noexcept { return pending_; }
  // The image to write, nullptr (n = 0) when none is asked.
  const std::uint8_t* image(std::size_t& n) const noexcept {
    n = pending_ ? len_ : 0U;
    return pending_ ? image_ : nullptr;
  }

 private:
  bool pending_ = false;
  bool answer_ = false;
  protocol::MsgType command_ = protocol::MsgType::param_save;
  std::uint16_t command_seq_ = 0;
  std::uint32_t seq_ = 0;
  std::size_t len_ = 0;
  std::uint8_t image_[ParamStore::kImageMax] = {};
};

}  // namespace stewart::runtime
