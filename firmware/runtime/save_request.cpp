#include "runtime/save_request.hpp"

namespace stewart::runtime {

bool SaveRequest::request(const ParamStore& store, const KeyRecord& key, std::uint32_t seq, bool answer,
                          protocol::MsgType command, std::uint16_t command_seq) noexcept {
  seq_ = seq;
  len_ = store.encode_image(seq, key, image_, sizeof image_);
  if (len_ == 0) return false;
  pending_ = true;
  answer_ = answer_ || answer;
  if (answer) {
    command_ = command;
    command_seq_ = command_seq;
  }
  return true;
}

SaveRequest::Finished SaveRequest::finish() noexcept {
  Finished f;
  if (!pending_) return f;
  pending_ = false;
  f.was_pending = true;
  f.seq = seq_;
  f.answer = answer_;
  f.command = command_;
  f.command_seq = command_seq_;
  answer_ = false;
  return f;
}

}  // namespace stewart::runtime
