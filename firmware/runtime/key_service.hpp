// Who may command the platform: its signing key as the store keeps it (KeyRecord), this
// boot's session (protocol/signed_command.hpp), the check of each command's signature, and
// the one answer that only a refused command's own sender can act on.
//
// The Firmware owns one and keeps the policy around it: which counter a refusal raises,
// when the store is written, what is replied. The service never sends and never saves; it
// says what it holds and what it judged.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "runtime/param_store.hpp"

namespace stewart::runtime {

// The small members are inlined into the Firmware's callers, and set_key is kept out of line
// as it was: the firmware then runs the code it ran before this room, and `make pil` counts
// the same instructions (docs/zynq.md).
class KeyService {
 public:
  // A lab flag: commands are taken unsigned and no signature is checked.
  void set_insecure(bool on) noexcept { insecure_ = on; }
  [[gnu::always_inline]] bool insecure() const noexcept { return insecure_; }

  [[gnu::always_inline]] bool has_key() const noexcept { return key_.present; }
  // This boot's session (0 without a key), and whether the store holds it yet.
  [[gnu::always_inline]] std::uint32_t session() const noexcept { return auth_.session(); }
  [[gnu::always_inline]] bool session_stored() const noexcept { return auth_.session_is_stored(); }
  std::uint32_t boots() const noexcept { return key_.boots; }
  // This boot raised the boot count, so its session is new: it may open once the store
  // holds the count (false at the last count, where no session is new any more).
  [[gnu::always_inline]] bool session_fresh() const noexcept { return session_fresh_; }

  // A signed payload (trailer included) judged at `now_ms`; on ok its stamp is recorded.
  [[gnu::always_inline]] protocol::AuthResult verify(const std::uint8_t* p, std::size_t n,
                                                     std::uint32_t now_ms) noexcept {
    return auth_.verify(p, n, now_ms);
  }

  // A new key (a provisioning): the boot count starts again and this boot's session opens
  // from the new salt. The store must then be written for the session to take commands.
  [[gnu::always_inline]] void provision(std::uint8_t key_id, const std::uint8_t (&key)[protocol::kKeySize],
                                        std::uint64_t salt) noexcept {
    key_.boots = 0;
    set_key(key_id, key, salt);
  }

  // The record the parameter image is read into at boot.
  KeyRecord& record_to_load() noexcept { return key_; }
  // After an image loaded: its key (if any) signs again, with the stamps it had, and a new
  // session opens with the boot count raised. True when that count must now be stored.
  [[gnu::always_inline]] bool resume_loaded() noexcept {
    if (!key_.present) return false;
    auth_.set_key(key_.key_id, key_.key, key_.stamp_high_water);
    open_session();
    return session_fresh_;
  }
  // No usable image: no key.
  void forget() noexcept { key_ = KeyRecord{}; }
  // The record as an image must hold it now: with the newest stamp accepted.
  [[gnu::always_inline]] const KeyRecord& record_to_save() noexcept {
    key_.stamp_high_water = auth_.high_water();
    return key_;
  }
  // An image was written: it holds this boot's count, so the session opens.
  [[gnu::always_inline]] void saved() noexcept {
    if (key_.present && session_fresh_) auth_.session_stored();
  }

  // A shell serving several peers over a network sets this: a refusal only the command's
  // own sender can act on (signed for another boot's session, or this boot's session not
  // yet stored) is kept for that sender instead of going to the telemetry's peer.
  void set_sender_answers(bool on) noexcept { sender_answers_ = on; }
  // True if this reply (`payload`, `n`, refusing with `r`) was kept for the sender.
  [[gnu::always_inline]] bool keep_for_sender(protocol::NackReason r, const std::uint8_t* payload,
                                              std::size_t n) noexcept {
    if (!sender_answers_ || (r != protocol::NackReason::other_session && r != protocol::NackReason::session_unsaved))
      return false;
    sender_answer_len_ = protocol::encode_link_frame(payload, n, sender_answer_, sizeof sender_answer_);
    return true;
  }
  // The framed answer kept (0 bytes: none), taken once.
  [[gnu::always_inline]] std::size_t take_sender_answer(std::uint8_t* out, std::size_t size) noexcept {
    const std::size_t n = sender_answer_len_;
    sender_answer_len_ = 0;
    if (out == nullptr || size < n) return 0;
    for (std::size_t i = 0; i < n; ++i) out[i] = sender_answer_[i];
    return n;
  }

 private:
  [[gnu::noinline]] void set_key(std::uint8_t key_id, const std::uint8_t (&key)[protocol::kKeySize],
                                 std::uint64_t salt) noexcept {
    key_.present = true;
    key_.key_id = key_id;
    for (std::size_t i = 0; i < protocol::kKeySize; ++i) key_.key[i] = key[i];
    key_.salt = salt;
    auth_.set_key(key_id, key, auth_.high_water());
    open_session();
  }
  // The boot count raised and the session derived from it (not yet stored). The last count
  // cannot be raised: no session of this key is new any more, so none is taken (a new
  // provisioning, with a new salt, starts the count again).
  [[gnu::always_inline]] void open_session() noexcept {
    if (!key_.present) return;
    session_fresh_ = key_.boots != KeyRecord::kBootsMax;
    if (session_fresh_) ++key_.boots;
    auth_.start_session(key_.salt, key_.boots);
  }

  // The order is the Firmware's layout before this room (its offsets are the code's).
  KeyRecord key_;
  protocol::CommandAuthenticator auth_;
  bool session_fresh_ = false;
  bool sender_answers_ = false;
  std::uint8_t sender_answer_[32] = {};  // one framed reply (12 bytes before framing)
  std::size_t sender_answer_len_ = 0;
  bool insecure_ = false;
};

}  // namespace stewart::runtime
