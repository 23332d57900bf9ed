// The firmware side of processor in the loop, for any board: the host plant takes the
// place of the board's I/O. Each SensorFrame (ADC codes and the IMU bytes of one
// millisecond) is one tick, answered by one ActuatorFrame (duties, status, the step
// costs), both as link frames beside the ordinary link messages (docs/protocol.md).
//
// The order within a tick is bsp/host's: on_tick, IMU bytes, link bytes, run_pending,
// outgoing link bytes, ActuatorFrame. The slow step thus completes inside the tick it
// became due in, as in SIL, and the host waits for it.
//
// Port is the board's byte stream to the host: write(const std::uint8_t*, std::size_t).
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_frame.hpp"
#include "protocol/pil_frames.hpp"
#include "runtime/firmware.hpp"

namespace stewart::bsp {

template <class Port>
class PilShell {
 public:
  // Link bytes that arrive in a tick's burst ahead of its SensorFrame, handed to the
  // firmware after on_tick; more than this goes to the firmware at once.
  static constexpr std::size_t kPendingLinkBytes = 1024;

  PilShell(runtime::Firmware& fw, Port& port) noexcept : fw_(fw), port_(port) {}

  // Tells the host the board is listening: one delimiter, an empty link frame.
  void announce() noexcept {
    const std::uint8_t ready = 0;
    port_.write(&ready, 1);
  }

  // Bytes from the host, in any pieces; a tick runs for each complete SensorFrame.
  void take(const std::uint8_t* data, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) take(data[i]);
  }

  std::uint32_t ticks() const noexcept { return ticks_; }

 private:
  void take(std::uint8_t byte) noexcept {
    if (raw_len_ == sizeof raw_) {
      keep(raw_, raw_len_);  // no delimiter in a whole frame's length: the firmware counts it
      raw_len_ = 0;
    }
    raw_[raw_len_++] = byte;
    if (byte != 0) return;
    bool tick = false;
    for (std::size_t i = 0; i < raw_len_; ++i) {
      if (splitter_.push(raw_[i]) && protocol::decode_sensor_frame(splitter_.payload(), splitter_.payload_size(),
                                                                   frame_) == protocol::PilDecode::ok) {
        tick = true;
      }
    }
    if (!tick) keep(raw_, raw_len_);
    raw_len_ = 0;
    if (tick) run_tick();
  }

  void keep(const std::uint8_t* p, std::size_t n) noexcept {
    if (pending_len_ + n > sizeof pending_) flush_pending();
    if (n > sizeof pending_) {
      fw_.on_link_bytes(p, n);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) pending_[pending_len_++] = p[i];
  }
  void flush_pending() noexcept {
    if (pending_len_ > 0) fw_.on_link_bytes(pending_, pending_len_);
    pending_len_ = 0;
  }

  void run_tick() noexcept {
    runtime::TickInputs in{};
    for (int i = 0; i < 6; ++i) in.adc_code[i] = frame_.adc_code[i];
    const runtime::TickOutputs out = fw_.on_tick(in);
    const std::uint32_t fast_cost = fw_.fast_stats().last;
    fw_.on_imu_bytes(frame_.imu, frame_.imu_len);
    flush_pending();
    const std::uint32_t slow_runs = fw_.slow_stats().runs;
    fw_.run_pending();
    const std::uint32_t slow_cost = fw_.slow_stats().runs != slow_runs ? fw_.slow_stats().last : 0U;
    std::uint8_t bytes[256];
    // No storage behind a PIL image: a save is answered storage_failed.
    if (std::size_t n = 0; fw_.save_request(n) != nullptr) fw_.save_done(false);
    for (std::size_t n; (n = fw_.take_link_bytes(bytes, sizeof bytes)) > 0;) port_.write(bytes, n);

    protocol::ActuatorFrame a{};
    a.tick = frame_.tick;
    for (int i = 0; i < 6; ++i) a.duty_q15[i] = out.duty_q15[i];
    a.status = protocol::pil_status(out.faults, static_cast<std::uint8_t>(fw_.mode()), out.drives_enabled);
    a.fast_tick_cost = fast_cost;
    a.slow_step_cost = slow_cost;
    std::uint8_t payload[protocol::kActuatorFrameSize];
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t len = protocol::encode_actuator_frame(a, payload, sizeof payload);
    port_.write(frame, protocol::encode_link_frame(payload, len, frame, sizeof frame));
    ++ticks_;
  }

  runtime::Firmware& fw_;
  Port& port_;
  protocol::LinkDecoder splitter_;
  protocol::SensorFrame frame_{};
  std::uint8_t raw_[protocol::kLinkMaxFrame] = {};
  std::size_t raw_len_ = 0;
  std::uint8_t pending_[kPendingLinkBytes] = {};
  std::size_t pending_len_ = 0;
  std::uint32_t ticks_ = 0;
};

}  // namespace stewart::bsp
