// A test bench for the Firmware object: a quasi-static platform (each leg moves at the
// speed its DC motor reaches against the static load, v = (duty V - R F_load / k_f) / k_e,
// with F_load = H^-1 G the leg forces that hold the platform; the pose is the forward
// kinematics of the legs), ADC codes
// through the nominal calibration, an HFI-A9 IMU streaming attitude and rates every 7 ms,
// and a link through which tests send commands and read replies and telemetry. It calls
// the firmware as a shell does: on_tick, then the bytes, then run_pending, each millisecond.
// The firmware is provisioned with kBenchKey; commands are signed with it for the
// firmware's boot session (sender 0, stamps on the bench's milliseconds), and a heartbeat
// goes every 200 ms unless a test stops it.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/LU>

#include "model/dynamics.hpp"
#include "model/forward_kinematics.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/fastloop.hpp"
#include "protocol/hfi_a9.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/firmware.hpp"
#include "link/command_signer.hpp"
#include "support/alloc_guard.hpp"

namespace stewart::test {

inline constexpr std::uint8_t kBenchKeyId = 3;
inline constexpr std::uint8_t kBenchKey[protocol::kKeySize] = {
    0x10, 0x32, 0x54, 0x76, 0x98, 0xba, 0xdc, 0xfe, 0x01, 0x23, 0x45, 0x67, 0x89, 0xab, 0xcd, 0xef,
    0xf0, 0xe1, 0xd2, 0xc3, 0xb4, 0xa5, 0x96, 0x87, 0x78, 0x69, 0x5a, 0x4b, 0x3c, 0x2d, 0x1e, 0x0f};
inline constexpr std::uint64_t kBenchStampBase = 5'000'000'000ULL;
inline constexpr std::uint64_t kBenchSalt = 0x5eed5a17U;

class FwBench {
 public:
  explicit FwBench(const params::Profile& p = params::kDefault) : FwBench(p, nullptr) {}
  // The next boot of a bench's platform from `image` (what its shell stored): the key from
  // the image, and the save of the new boot session written at once, as a shell's first
  // pass writes it (stored_params then holds it).
  explicit FwBench(const std::vector<std::uint8_t>& image, const params::Profile& p = params::kDefault)
      : FwBench(p, &image) {}

 private:
  FwBench(const params::Profile& p, const std::vector<std::uint8_t>* image)
      : profile(p), geometry(model::make_geometry(p.geometry)), dynamics(model::make_dynamics_model(p)),
        fw(p, runtime::Clock{&FwBench::clock_now, this, 1}) {
    for (int i = 0; i < 6; ++i) {
      pot_retracted[i] = params::kFastLoop.adc_code_retracted[i];
      pot_extended[i] = params::kFastLoop.adc_code_extended[i];
    }
    set_pose(model::home_pose(p.geometry));
    if (image != nullptr) {
      fw.load_params(image->data(), image->size());
    } else {
      fw.provision_key(kBenchKeyId, kBenchKey, kBenchSalt);
    }
    std::size_t n = 0;
    if (const std::uint8_t* saved = fw.save_request(n)) {
      stored_params.assign(saved, saved + n);
      fw.save_done(true);
    }
    // The host signs for the session the platform announces (every reply and telemetry).
    signer.set_session(fw.session());
  }

 public:
  void set_pose(const model::Vec6& q) {
    model::Legs legs;
    model::inverse_kinematics(geometry, q, legs);
    legs_m = legs.length_m;
    pose = q;
  }

  // One millisecond as a shell runs it. Returns the tick's outputs.
  // The ADC codes of the legs now (with the overrides).
  runtime::TickInputs inputs() const {
    runtime::TickInputs in{};
    for (int i = 0; i < 6; ++i)
      in.adc_code[i] = adc_override[i] >= 0 ? static_cast<std::uint16_t>(adc_override[i]) : code(i);
    return in;
  }

  runtime::TickOutputs tick() {
    {
      AllocGuard g;
      last = fw.on_tick(inputs());
      fw_allocs += g.count();
    }
    ++ms;
    const model::Vec6 load = static_load();
    const params::Actuator& a = profile.actuator;
    for (int i = 0; i < 6; ++i) {
      if (stalled & (1U << i)) continue;
      const double volts = last.duty_q15[i] / 32768.0 * (a.supply_v - a.bridge_drop_v);
      const double v = (volts - a.resistance_ohm * load(i) / a.force_constant_n_a) / a.back_emf_v_s_m;
      legs_m(i) = std::fmin(profile.geometry.leg_max_m, std::fmax(profile.geometry.leg_min_m, legs_m(i) + v * 1e-3));
    }
    update_pose();
    if (imu_enabled && ms % 7 == 0) send_imu();
    if (heartbeats && ms % 200 == 0) command(protocol::make_command(protocol::MsgType::heartbeat));
    if (run_slow) {
      AllocGuard g;
      fw.run_pending();
      fw_allocs += g.count();
    }
    if (drain_link) drain();
    return last;
  }
  void run_ms(int n) {
    for (int k = 0; k < n; ++k) tick();
  }

  // Sends a command; returns the reply that comes back for it (after one slow period at
  // most: replies are immediate, this just collects).
  protocol::Reply command(protocol::Command c) {
    c.seq = next_seq++;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    const std::size_t n = signer.encode(c, stamp_base + ms * protocol::kStampPerMs, payload, sizeof payload);
    return send_payload(payload, n, c.seq);
  }
  // Unsigned, as an intruder or a version-1 host would send it.
  protocol::Reply unsigned_command(protocol::Command c) {
    c.seq = next_seq++;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    const std::size_t n = protocol::encode_command(c, payload, sizeof payload);
    return send_payload(payload, n, c.seq);
  }
  protocol::Reply send_payload(const std::uint8_t* payload, std::size_t n, std::uint16_t seq) {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t len = protocol::encode_link_frame(payload, n, frame, sizeof frame);
    replies.clear();
    {
      AllocGuard g;
      fw.on_link_bytes(frame, len);
      fw_allocs += g.count();
    }
    drain();
    for (const protocol::Reply& r : replies) {
      if (r.command_seq == seq) return r;
    }
    return protocol::Reply{protocol::MsgType::telemetry, 0, protocol::MsgType::telemetry, 0,
                           protocol::NackReason::none,   0};  // no reply: the test fails on type
  }
  protocol::Reply param_set(std::uint16_t id, double value) {
    protocol::Command c = protocol::make_command(protocol::MsgType::param_set);
    c.param_id = id;
    c.param_value = value;
    return command(c);
  }
  protocol::Command goto_cmd(const model::Vec6& q, std::uint32_t ms_) {
    protocol::Command c = protocol::make_command(protocol::MsgType::goto_pose);
    for (int i = 0; i < 6; ++i) c.pose[i] = static_cast<float>(q(i));
    c.duration_ms = ms_;
    return c;
  }

  // Runs until the firmware is IDLE (or `limit_ms` passes); true if it got there.
  bool boot_to_idle(int limit_ms = 3000) {
    for (int k = 0; k < limit_ms; ++k) {
      tick();
      if (fw.mode() == runtime::Mode::idle) return true;
    }
    return false;
  }

  const params::Profile& profile;
  model::JointGeometry geometry;
  model::DynamicsModel dynamics;
  runtime::Firmware fw;
  model::Vec6 legs_m;
  model::Vec6 pose;
  std::uint32_t ms = 0;
  std::uint32_t clock_counts = 0;  // advanced by the clock itself: deterministic
  runtime::TickOutputs last{};
  int adc_override[6] = {-1, -1, -1, -1, -1, -1};
  unsigned stalled = 0;
  // The pots' true end codes (the nominal calibration unless a test moves them).
  double pot_retracted[6] = {};
  double pot_extended[6] = {};
  bool imu_enabled = true;
  bool run_slow = true;
  bool drain_link = true;  // false: leave outgoing bytes for the caller to take
  bool heartbeats = true;  // false: the host has gone (the link-loss failsafe)
  station::CommandSigner signer{kBenchKey, kBenchKeyId, 0};
  std::uint64_t stamp_base = kBenchStampBase;  // the host's clock at the bench's millisecond 0
  std::vector<std::uint8_t> stored_params;
  std::uint16_t next_seq = 1;
  std::uint64_t fw_allocs = 0;  // heap allocations inside firmware calls
  std::vector<protocol::Reply> replies;
  std::vector<protocol::Telemetry> telemetry;
  std::vector<protocol::ParamValue> param_values;
  std::vector<protocol::ParamPage> param_pages;
  std::vector<protocol::Timing> timing;
  std::vector<protocol::Frames> frames;  // the frames reports (model/frames.hpp)
  protocol::LinkDecoder host_link;

 private:
  static std::uint32_t clock_now(void* ctx) {
    auto* b = static_cast<FwBench*>(ctx);
    return b->clock_counts += 3;  // every reading a little later
  }

  std::uint16_t code(int i) const {
    const double x = (legs_m(i) - profile.geometry.leg_min_m) / params::kFastLoop.stroke_m;
    return static_cast<std::uint16_t>(std::lround(pot_retracted[i] + x * (pot_extended[i] - pot_retracted[i])));
  }

  model::Vec6 static_load() const {
    model::Legs legs;
    model::inverse_kinematics(geometry, pose, legs);
    model::Dynamics d;
    model::compute_dynamics(dynamics, model::Vec6::Zero(), legs, d);
    return d.H.partialPivLu().solve(d.G);
  }

  void update_pose() {
    const model::FkResult r = model::forward_kinematics(geometry, profile.fk, legs_m, pose);
    if (r.converged()) {
      rate = (r.pose - pose) / 1e-3;
      pose = r.pose;
    }
  }

  void send_imu() {
    std::uint8_t buf[64];
    protocol::HfiFrame e{};
    e.type = protocol::HfiFrame::Type::euler;
    e.stamp = ms;
    for (int i = 0; i < 3; ++i) e.value[i] = static_cast<float>(pose(3 + i) * model::kRadToDeg);
    std::size_t n = protocol::encode_hfi_frame(e, buf, sizeof buf);
    AllocGuard guard;
    fw.on_imu_bytes(buf, n);
    protocol::HfiFrame g{};
    g.type = protocol::HfiFrame::Type::gyro_accel_mag;
    g.stamp = ms;
    // Small rotations: the body rates are close enough to the Euler rates for the gate.
    for (int i = 0; i < 3; ++i) g.value[i] = static_cast<float>(rate(3 + i));
    g.value[5] = 1.0F;
    n = protocol::encode_hfi_frame(g, buf, sizeof buf);
    fw.on_imu_bytes(buf, n);
    fw_allocs += guard.count();
  }

  void drain() {
    std::uint8_t buf[512];
    for (;;) {
      std::size_t n = 0;
      {
        AllocGuard g;
        n = fw.take_link_bytes(buf, sizeof buf);
        fw_allocs += g.count();
      }
      if (n == 0) break;
      host_link.feed(buf, n, [this](const std::uint8_t* p, std::size_t len) {
        protocol::Reply r{};
        protocol::Telemetry t{};
        protocol::ParamValue v{};
        protocol::ParamPage g{};
        protocol::Timing m{};
        protocol::Frames f{};
        if (protocol::decode_timing(p, len, m) == protocol::LinkDecode::ok) timing.push_back(m);
        if (protocol::decode_frames(p, len, f) == protocol::LinkDecode::ok) frames.push_back(f);
        if (protocol::decode_param_value(p, len, v) == protocol::LinkDecode::ok) param_values.push_back(v);
        if (protocol::decode_param_page(p, len, g) == protocol::LinkDecode::ok) param_pages.push_back(g);
        if (protocol::decode_reply(p, len, r) == protocol::LinkDecode::ok) replies.push_back(r);
        if (protocol::decode_telemetry(p, len, t) == protocol::LinkDecode::ok) telemetry.push_back(t);
      });
    }
    if (telemetry.size() > 2000) telemetry.erase(telemetry.begin(), telemetry.begin() + 1000);
    if (timing.size() > 200) timing.erase(timing.begin(), timing.begin() + 100);
    if (frames.size() > 200) frames.erase(frames.begin(), frames.begin() + 100);
  }

  model::Vec6 rate = model::Vec6::Zero();
};

}  // namespace stewart::test
