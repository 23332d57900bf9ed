// The simulated devices of a board (the ADC and actuators on the plant, the IMU's UART,
// the link) as bsp/host's shell sees them, and the fault injection that acts on them. The
// lockstep runner (sil_run.cpp) queues its commands here; the real-time twin
// (realtime_twin.cpp) replaces the link with a UDP socket.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "devices/sensors.hpp"
#include "host_shell.hpp"
#include "plant/ode_plant.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "sil/fault_spec.hpp"
#include "link/command_signer.hpp"
#include "link/link_tap.hpp"

namespace stewart::sim {

// The key every simulated platform is provisioned with, locally, before it boots (the
// runner signs with it as sender 0; the stamps run on simulated time).
inline constexpr std::uint8_t kSimKeyId = 1;
inline constexpr std::uint8_t kSimKey[protocol::kKeySize] = {
    0x73, 0x69, 0x6d, 0x2d, 0x6b, 0x65, 0x79, 0x2d, 0x6e, 0x6f, 0x74, 0x2d, 0x61, 0x2d, 0x73, 0x65,
    0x63, 0x72, 0x65, 0x74, 0x2d, 0x75, 0x73, 0x65, 0x64, 0x2d, 0x69, 0x6e, 0x2d, 0x73, 0x69, 0x6c};
// A fixed salt: a simulated run is the same for the same seed (a board's is random).
inline constexpr std::uint64_t kSimSalt = 0x73696d2d73616c74ULL;
inline constexpr std::uint64_t kSimStampBase = 100000ULL * 3600 * 24 * 365 * 10;  // ten years after 2015

// The devices of a board, simulated: ADC and actuators on the plant, the IMU's UART, the
// link (commands queued by the run, replies and telemetry decoded).
class SimDevices : public bsp::HostDevices {
 public:
  SimDevices(OdePlant& plant, Potentiometers& pots, ImuSim& imu) : plant_(plant), pots_(pots), imu_(imu) {}

  void sample_adc(std::uint16_t codes[6]) override { pots_.sample(plant_.state().legs_m, codes); }
  void apply(const runtime::TickOutputs& out) override {
    model::Vec6 duty;
    for (int i = 0; i < 6; ++i) duty(i) = out.duty_q15[i] / 32768.0;
    duty_ = duty;
    plant_.set_duties(duty, stalled);
  }
  std::size_t read_imu(std::uint8_t* out, std::size_t size) override { return imu_.take(t_s, out, size); }
  std::size_t read_link(std::uint8_t* out, std::size_t size) override {
    std::size_t n = 0;
    while (n < size && link_in_pos_ < link_in_.size()) out[n++] = link_in_[link_in_pos_++];
    if (link_in_pos_ == link_in_.size()) {
      link_in_.clear();
      link_in_pos_ = 0;
    }
    return n;
  }
  void write_link(const std::uint8_t* data, std::size_t n) override {
    if (tap != nullptr) tap->on_bytes(station::Direction::from_platform, data, n, tap_ns());
    host_.feed(data, n, [this](const std::uint8_t* p, std::size_t len) {
      if (tap != nullptr) tap->on_payload(station::Direction::from_platform, p, len, tap_ns());
      protocol::Reply r{};
      if (protocol::decode_reply(p, len, r) == protocol::LinkDecode::ok) {
        replies.push_back(r);
        signer_.set_session(r.session);
      }
      // The runner signs for the session the platform announces, as a host tool does.
      if (protocol::decode_telemetry(p, len, telemetry) == protocol::LinkDecode::ok)
        signer_.set_session(telemetry.session);
    });
  }

  bool store_params(const std::uint8_t* image, std::size_t n) override {
    stored_params.assign(image, image + n);
    return true;
  }

  // Returns the command's seq, which its reply echoes.
  std::uint16_t send_command(protocol::Command c) {
    c.seq = next_seq_++;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::uint64_t stamp = kSimStampBase + static_cast<std::uint64_t>(std::llround(t_s * 1e5));
    const std::size_t n = signer_.encode(c, stamp, payload, sizeof payload);
    const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
    link_in_.insert(link_in_.end(), frame, frame + len);
    if (tap != nullptr) {
      tap->on_payload(station::Direction::to_platform, payload, n, tap_ns());
      tap->on_bytes(station::Direction::to_platform, frame, len, tap_ns());
    }
    return c.seq;
  }
  // The reply to the command numbered `seq`, nullptr while there is none.
  const protocol::Reply* reply_to(std::uint16_t seq) const {
    for (const protocol::Reply& r : replies) {
      if (r.command_seq == seq) return &r;
    }
    return nullptr;
  }
  void send_garbage(std::mt19937_64& rng, std::size_t n) {
    const std::size_t from = link_in_.size();
    for (std::size_t i = 0; i < n; ++i) link_in_.push_back(static_cast<std::uint8_t>(rng()));
    link_in_.push_back(0);
    if (tap != nullptr) tap->on_bytes(station::Direction::to_platform, link_in_.data() + from, n + 1, tap_ns());
  }
  const model::Vec6& duty() const { return duty_; }

  double t_s = 0.0;
  std::uint8_t stalled = 0;
  // Sees the link's bytes and payloads (stewart_sim --out's run.mcap), stamped with the
  // simulated time: a lockstep run's recording is the same for the same seed.
  station::LinkTap* tap = nullptr;
  std::vector<protocol::Reply> replies;
  protocol::Telemetry telemetry{};          // the last one decoded
  std::vector<std::uint8_t> stored_params;  // the board's parameter storage

 protected:
  std::int64_t tap_ns() const { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }
  OdePlant& plant_;
  Potentiometers& pots_;
  ImuSim& imu_;
  std::vector<std::uint8_t> link_in_;
  std::size_t link_in_pos_ = 0;
  std::uint16_t next_seq_ = 1;
  station::CommandSigner signer_{kSimKey, kSimKeyId, 0};
  protocol::LinkDecoder host_;
  model::Vec6 duty_ = model::Vec6::Zero();
};

// Applies the faults active at scenario time `ts` (tick k) to the devices; false when the
// firmware's main loop is to be left out this tick (slow_overrun).
inline bool apply_faults(const std::vector<FaultEvent>& faults, double ts, std::uint64_t k, ImuSim& imu,
                         Potentiometers& pots, SimDevices& dev, std::mt19937_64& garbage_rng) {
  bool background = true;
  imu.dropout = imu.corrupt = false;
  pots.open_mask = pots.spike_mask = 0;
  dev.stalled = 0;
  for (const FaultEvent& e : faults) {
    if (!e.active(ts)) continue;
    const std::uint8_t bit = static_cast<std::uint8_t>(e.channel >= 0 ? (1U << e.channel) : 0U);
    switch (e.kind) {
      case FaultKind::imu_dropout: imu.dropout = true; break;
      case FaultKind::imu_corrupt: imu.corrupt = true; break;
      case FaultKind::adc_spike: pots.spike_mask |= bit; break;
      case FaultKind::open_pot: pots.open_mask |= bit; break;
      case FaultKind::stall: dev.stalled |= bit; break;
      case FaultKind::slow_overrun: background = false; break;
      case FaultKind::link_garbage:
        if (k % 100 == 0) dev.send_garbage(garbage_rng, 64);
        break;
    }
  }
  return background;
}

}  // namespace stewart::sim
