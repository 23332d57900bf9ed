// A host tool's session with the platform over one transport: frames and signs commands,
// keeps the heartbeat going, decodes what comes back (replies, telemetry, parameter pages
// and values) and keeps the link's health as the operator needs to see it: the age of the
// last frame, CRC errors, telemetry lost (sequence gaps), round-trip times.
//
// Single-threaded: the caller pumps it (poll), and every wait (request) pumps it too, so
// the heartbeat never stops while a verb waits. A LinkTap sees every byte and every
// decoded payload in both directions, with the host's time, for recordings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "link/command_signer.hpp"
#include "link/link_tap.hpp"
#include "link/link_transport.hpp"

namespace stewart::station {

struct LinkHealth {
  std::int64_t last_frame_ns = 0;  // host time of the last good frame (0: none yet)
  std::int64_t last_telemetry_ns = 0;
  std::uint32_t telemetry = 0;       // telemetry frames received
  std::uint32_t telemetry_lost = 0;  // messages lost: gaps in the platform's numbering
  std::uint32_t heartbeats_sent = 0;
  std::uint32_t heartbeat_acks = 0;
  protocol::NackReason heartbeat_nack = protocol::NackReason::none;  // the last refusal
  double rtt_last_ms = -1.0;                                         // command to its answer; -1: none measured yet
  double rtt_median_ms = -1.0;                                       // over the last kRttWindow answers
  protocol::LinkCounters frames;  // the decoder's: frames, CRC errors, malformed, oversized
  std::string transport_error;    // the last failure of the transport, if any
};

struct Outcome {
  enum class Kind { ack, nack, timeout, send_failed };
  Kind kind = Kind::timeout;
  protocol::NackReason reason = protocol::NackReason::none;
  std::uint16_t seq = 0;
  double rtt_ms = -1.0;                      // of the last send
  std::vector<protocol::ParamValue> values;  // param_get, param_set
  std::vector<protocol::ParamPage> pages;    // param_list
  bool acked() const { return kind == Kind::ack; }
};

// Host time for recordings and ages: CLOCK_REALTIME in ns (MCAP's log time is wall time).
std::int64_t host_now_ns();

class LinkSession {
 public:
  static constexpr int kHeartbeatPeriodMs = 100;  // a fifth of the default link-loss timeout
  static constexpr std::size_t kRttWindow = 32;

  // `signer` nullptr: commands go unsigned (a platform started --insecure).
  LinkSession(Transport& transport, CommandSigner* signer) : transport_(transport), signer_(signer) {}

  void set_tap(LinkTap* tap) { tap_ = tap; }
  LinkTap* tap() const { return tap_; }
  // Heartbeats every kHeartbeatPeriodMs while on (from the next poll).
  void set_heartbeat(bool on) { heartbeat_ = on; }
  bool heartbeat() const { return heartbeat_; }

  // Numbers, signs (unless provision_key, which is never signed) and sends `c`. Its seq is
  // returned through `seq`. False when the transport refused it.
  bool send(protocol::Command c, std::uint16_t& seq);
  // Sends and pumps until the answer to it, or `timeout_ms`. A command refused for another
  // boot session (the platform restarted) is sent once more, signed for the session its
  // nack carried; one refused while the platform stores its session is sent again every
  // kSessionWaitMs.
  Outcome request(const protocol::Command& c, int timeout_ms);
  static constexpr int kSessionWaitMs = 50;
  // Receives for up to `timeout_ms` (returns early after a read that brought bytes), and
  // sends a heartbeat when one is due. False when the transport has failed.
  bool poll(int timeout_ms);
  // Pumps until `done()` or `timeout_ms`; true if done.
  template <class Pred>
  bool wait_until(Pred done, int timeout_ms) {
    const std::int64_t end = host_now_ns() + static_cast<std::int64_t>(timeout_ms) * 1000000;
    while (!done()) {
      const std::int64_t left_ms = (end - host_now_ns()) / 1000000;
      if (left_ms <= 0) return false;
      if (!poll(static_cast<int>(left_ms < 20 ? left_ms : 20))) return false;
    }
    return true;
  }

  // The answer to command `seq` among the last commands sent: nullptr while none came (or it
  // is no longer kept). For a caller that sends without waiting (offboard control's setpoints).
  const protocol::Reply* answer(std::uint16_t seq) const;
  // The whole answer to command `seq` (the reply, and the pages and values before it), moved
  // out once it came: for a relay that hands answers on (shared/shared_link.hpp).
  enum class Answer { waiting, answered, gone };
  Answer take_answer(std::uint16_t seq, Outcome& out);

  bool have_telemetry() const { return health_.telemetry > 0; }
  const protocol::Telemetry& telemetry() const { return telemetry_; }
  // The last timing message (once a second: tick lateness and slow-step histograms).
  bool have_timing() const { return have_timing_; }
  // A frames report has come (ten a second): telemetry's frames are the platform's, not the
  // defaults it starts with. A relative move and the status screen wait for it.
  bool have_frames() const { return have_frames_; }
  const protocol::Timing& timing() const { return timing_; }
  // Milliseconds since the last telemetry (a large number when there was none).
  double telemetry_age_ms() const;
  const LinkHealth& health() const { return health_; }
  Transport& transport() { return transport_; }
  // Called for every telemetry frame, after telemetry() holds it.
  void set_telemetry_sink(void (*sink)(const protocol::Telemetry&, void*), void* ctx) {
    sink_ = sink;
    sink_ctx_ = ctx;
  }

 private:
  struct Pending {
    protocol::MsgType type = protocol::MsgType::heartbeat;
    std::uint16_t seq = 0;
    std::int64_t sent_ns = 0;
    bool answered = false;
    protocol::Reply reply{};
    std::int64_t answered_ns = 0;
    std::vector<protocol::ParamValue> values;
    std::vector<protocol::ParamPage> pages;
  };
  Outcome request_once(const protocol::Command& c, int timeout_ms);
  void handle(const std::uint8_t* p, std::size_t n, std::int64_t now_ns);
  Pending* find(std::uint16_t seq);
  void note_rtt(double ms);
  void note_seq(std::uint16_t seq, bool telemetry);

  Transport& transport_;
  CommandSigner* signer_;
  LinkTap* tap_ = nullptr;
  bool heartbeat_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint16_t next_seq_ = 1;
  protocol::LinkDecoder decoder_;
  protocol::Telemetry telemetry_{};
  protocol::Timing timing_{};
  bool have_timing_ = false;
  float frames_[15] = {};  // the latest frames report's (protocol::Frames), into every telemetry frame
  bool have_frames_ = false;
  bool have_seq_ = false;
  bool counting_ = false;  // from the first telemetry frame on (note_seq)
  std::uint16_t last_seq_ = 0;
  LinkHealth health_;
  std::deque<Pending> pending_;  // the last few commands sent, newest at the back
  std::deque<double> rtts_;
  void (*sink_)(const protocol::Telemetry&, void*) = nullptr;
  void* sink_ctx_ = nullptr;
};

// Words for an operator: "ack", "nack: wrong_mode (not allowed in this mode)", "timeout".
std::string describe(const Outcome& o);

}  // namespace stewart::station
