#include "link/link_session.hpp"

#include <time.h>

#include <algorithm>
#include <iterator>

namespace stewart::station {

using protocol::MsgType;
using protocol::NackReason;

namespace {

// How many commands are remembered for their answers; a verb waits for one at a time, the
// heartbeats run alongside.
constexpr std::size_t kPendingKept = 64;

}  // namespace

std::int64_t host_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

bool LinkSession::send(protocol::Command c, std::uint16_t& seq) {
  c.seq = next_seq_++;
  if (next_seq_ == 0) next_seq_ = 1;
  seq = c.seq;
  std::uint8_t payload[protocol::kLinkMaxPayload];
  const bool sign = signer_ != nullptr && c.type != MsgType::provision_key;
  const std::size_t n = sign ? signer_->encode(c, CommandSigner::wall_stamp(), payload, sizeof payload)
                             : protocol::encode_command(c, payload, sizeof payload);
  if (n == 0) {
    health_.transport_error = "the command does not encode";
    return false;
  }
  std::uint8_t frame[protocol::kLinkMaxFrame];
  const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
  const std::int64_t now = host_now_ns();
  if (tap_ != nullptr) {
    tap_->on_payload(Direction::to_platform, payload, n, now);
    tap_->on_bytes(Direction::to_platform, frame, len, now);
  }
  Pending pending;
  pending.type = c.type;
  pending.seq = c.seq;
  pending.sent_ns = now;
  pending_.push_back(std::move(pending));
  if (pending_.size() > kPendingKept) pending_.pop_front();
  if (!transport_.write(frame, len)) {
    health_.transport_error = transport_.error();
    return false;
  }
  return true;
}

Outcome LinkSession::request(const protocol::Command& c, int timeout_ms) {
  const std::int64_t end = host_now_ns() + static_cast<std::int64_t>(timeout_ms) * 1000000;
  bool resent_for_session = false;
  for (;;) {
    const int left_ms = static_cast<int>(std::max<std::int64_t>(0, (end - host_now_ns()) / 1000000));
    Outcome o = request_once(c, left_ms);
    if (o.kind != Outcome::Kind::nack || signer_ == nullptr) return o;
    // The platform restarted (or this host never spoke to it): the nack taught the signer
    // this boot's session, so the same command goes once more, signed for it.
    if (o.reason == NackReason::other_session && !resent_for_session) {
      resent_for_session = true;
      continue;
    }
    // The platform is still storing its new session (a boot's first moments).
    if (o.reason == NackReason::session_unsaved && (end - host_now_ns()) / 1000000 > kSessionWaitMs) {
      wait_until([] { return false; }, kSessionWaitMs);
      continue;
    }
    return o;
  }
}

Outcome LinkSession::request_once(const protocol::Command& c, int timeout_ms) {
  Outcome o;
  if (!send(c, o.seq)) {
    o.kind = Outcome::Kind::send_failed;
    return o;
  }
  const std::uint16_t seq = o.seq;
  wait_until(
      [&] {
        const Pending* p = find(seq);
        return p == nullptr || p->answered;
      },
      timeout_ms);
  Pending* p = find(seq);
  if (p == nullptr || !p->answered) return o;  // timeout
  o.kind = p->reply.type == MsgType::ack ? Outcome::Kind::ack : Outcome::Kind::nack;
  o.reason = p->reply.reason;
  o.rtt_ms = static_cast<double>(p->answered_ns - p->sent_ns) * 1e-6;
  o.values = std::move(p->values);
  o.pages = std::move(p->pages);
  return o;
}

bool LinkSession::poll(int timeout_ms) {
  const std::int64_t now = host_now_ns();
  if (heartbeat_ && now >= next_heartbeat_ns_) {
    next_heartbeat_ns_ = now + static_cast<std::int64_t>(kHeartbeatPeriodMs) * 1000000;
    protocol::Command hb{};
    hb.type = MsgType::heartbeat;
    std::uint16_t seq = 0;
    if (send(hb, seq)) ++health_.heartbeats_sent;
  }
  if (heartbeat_) {
    const std::int64_t to_next = (next_heartbeat_ns_ - host_now_ns()) / 1000000;
    timeout_ms = std::max(0, std::min<int>(timeout_ms, static_cast<int>(to_next)));
  }
  std::uint8_t buf[2048];
  const long n = transport_.read(buf, sizeof buf, timeout_ms);
  if (n < 0) {
    health_.transport_error = transport_.error();
    return false;
  }
  if (n == 0) return true;
  const std::int64_t at = host_now_ns();
  if (tap_ != nullptr) tap_->on_bytes(Direction::from_platform, buf, static_cast<std::size_t>(n), at);
  decoder_.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* p, std::size_t len) {
    if (tap_ != nullptr) tap_->on_payload(Direction::from_platform, p, len, at);
    handle(p, len, at);
  });
  health_.frames = decoder_.counters();
  return true;
}

void LinkSession::note_seq(std::uint16_t seq, bool telemetry) {
  // The platform numbers everything it sends (telemetry, replies, pages) from one counter,
  // so a gap in it is a message this end never got. A gap of more than a minute of frames
  // is a reboot, not a loss. Until its first telemetry frame the platform was not yet
  // sending to this end (at an attach it answers the first heartbeat before it adopts its
  // new peer, and numbers what it sends meanwhile to no one): no gap counts before it.
  if (have_seq_ && counting_) {
    const std::uint16_t gap = static_cast<std::uint16_t>(seq - last_seq_ - 1U);
    if (gap < 6000U) health_.telemetry_lost += gap;
  }
  have_seq_ = true;
  if (telemetry) counting_ = true;
  last_seq_ = seq;
}

void LinkSession::handle(const std::uint8_t* p, std::size_t n, std::int64_t now_ns) {
  health_.last_frame_ns = now_ns;
  protocol::Telemetry t{};
  if (protocol::decode_telemetry(p, n, t) == protocol::LinkDecode::ok) {
    note_seq(t.seq, true);
    // The frames come in their own report, once a second: every frame carries the latest.
    std::copy(std::begin(frames_), std::end(frames_), std::begin(t.frames));
    telemetry_ = t;
    // The session the platform announces: a host that hears telemetry signs its first
    // command for this boot without a refusal first.
    if (signer_ != nullptr) signer_->set_session(t.session);
    ++health_.telemetry;
    health_.last_telemetry_ns = now_ns;
    if (sink_ != nullptr) sink_(telemetry_, sink_ctx_);
    return;
  }
  protocol::Reply r{};
  if (protocol::decode_reply(p, n, r) == protocol::LinkDecode::ok) {
    note_seq(r.seq, false);
    Pending* q = find(r.command_seq);
    if (q == nullptr || q->type != r.command || q->answered) return;  // not ours, or a duplicate
    q->answered = true;
    q->reply = r;
    q->answered_ns = now_ns;
    // Only a reply to a command of ours: the session of the boot that answered it.
    if (signer_ != nullptr) signer_->set_session(r.session);
    note_rtt(static_cast<double>(now_ns - q->sent_ns) * 1e-6);
    if (r.command == MsgType::heartbeat) {
      if (r.type == MsgType::ack) {
        ++health_.heartbeat_acks;
        health_.heartbeat_nack = NackReason::none;
      } else {
        health_.heartbeat_nack = r.reason;
      }
    }
    return;
  }
  protocol::ParamValue v{};
  if (protocol::decode_param_value(p, n, v) == protocol::LinkDecode::ok) {
    note_seq(v.seq, false);
    if (Pending* q = find(v.command_seq)) q->values.push_back(v);
    return;
  }
  protocol::ParamPage page{};
  if (protocol::decode_param_page(p, n, page) == protocol::LinkDecode::ok) {
    note_seq(page.seq, false);
    if (Pending* q = find(page.command_seq)) q->pages.push_back(page);
    return;
  }
  protocol::Timing timing{};
  if (protocol::decode_timing(p, n, timing) == protocol::LinkDecode::ok) {
    note_seq(timing.seq, false);
    timing_ = timing;
    have_timing_ = true;
    return;
  }
  protocol::Frames frames{};
  if (protocol::decode_frames(p, n, frames) == protocol::LinkDecode::ok) {
    note_seq(frames.seq, false);
    std::copy(std::begin(frames.frames), std::end(frames.frames), std::begin(frames_));
    have_frames_ = true;
    std::copy(std::begin(frames_), std::end(frames_), std::begin(telemetry_.frames));
  }
}

const protocol::Reply* LinkSession::answer(std::uint16_t seq) const {
  for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
    if (it->seq == seq) return it->answered ? &it->reply : nullptr;
  }
  return nullptr;
}

LinkSession::Answer LinkSession::take_answer(std::uint16_t seq, Outcome& out) {
  Pending* p = find(seq);
  if (p == nullptr) return Answer::gone;
  if (!p->answered) return Answer::waiting;
  out.kind = p->reply.type == MsgType::ack ? Outcome::Kind::ack : Outcome::Kind::nack;
  out.reason = p->reply.reason;
  out.seq = seq;
  out.rtt_ms = static_cast<double>(p->answered_ns - p->sent_ns) * 1e-6;
  out.values = std::move(p->values);
  out.pages = std::move(p->pages);
  p->values.clear();
  p->pages.clear();
  return Answer::answered;
}

LinkSession::Pending* LinkSession::find(std::uint16_t seq) {
  for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
    if (it->seq == seq) return &*it;
  }
  return nullptr;
}

void LinkSession::note_rtt(double ms) {
  health_.rtt_last_ms = ms;
  rtts_.push_back(ms);
  if (rtts_.size() > kRttWindow) rtts_.pop_front();
  std::vector<double> sorted(rtts_.begin(), rtts_.end());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  health_.rtt_median_ms = sorted[sorted.size() / 2];
}

double LinkSession::telemetry_age_ms() const {
  if (health_.last_telemetry_ns == 0) return 1e12;
  return static_cast<double>(host_now_ns() - health_.last_telemetry_ns) * 1e-6;
}

std::string describe(const Outcome& o) {
  switch (o.kind) {
    case Outcome::Kind::ack: return "ack";
    case Outcome::Kind::nack:
      return std::string("nack: ") + protocol::to_string(o.reason) + " (" + meaning(o.reason) + ")";
    case Outcome::Kind::timeout: return "no answer (timeout)";
    case Outcome::Kind::send_failed: return "not sent (the link failed)";
  }
  return "?";
}

}  // namespace stewart::station
