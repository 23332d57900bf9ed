#include "pil/qemu_target.hpp"

#include <chrono>
#include <fstream>

#include "pil/qemu_process.hpp"
#include "pil/qemu_user_udp.hpp"

#include "protocol/pil_frames.hpp"
#include "runtime/faults.hpp"

namespace stewart::sim {
namespace {

// Booting takes QEMU well under a second; a slow step under icount a few milliseconds of
// wall time. Ten seconds without an answer is a dead target, not a slow one.
constexpr int kAnswerTimeout_ms = 10000;

// True for a Linux executable (it names a program interpreter), false for a bare-metal image.
bool is_linux_executable(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[52] = {};
  if (!f.read(reinterpret_cast<char*>(h), sizeof h) || h[0] != 0x7F || h[1] != 'E' || h[4] != 1) return false;
  const auto u16 = [](const unsigned char* p) { return static_cast<unsigned>(p[0] | (p[1] << 8)); };
  const auto u32 = [](const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
  };
  const std::uint32_t phoff = u32(h + 28);
  const unsigned phentsize = u16(h + 42), phnum = u16(h + 44);
  for (unsigned i = 0; i < phnum && i < 64; ++i) {
    unsigned char ph[4] = {};
    f.seekg(static_cast<std::streamoff>(phoff + i * phentsize));
    if (!f.read(reinterpret_cast<char*>(ph), sizeof ph)) return false;
    if (u32(ph) == 3U) return true;  // PT_INTERP
  }
  return false;
}

}  // namespace

QemuTarget::QemuTarget(const std::string& image, bsp::HostDevices& devices, const protocol::Telemetry& telemetry)
    : dev_(devices), telemetry_(telemetry) {
  if (is_linux_executable(image)) {
    auto udp = std::make_unique<QemuUserUdp>();
    if (!udp->start(image)) fail(udp->error());
    link_ = std::move(udp);
  } else {
    auto system = std::make_unique<QemuProcess>();
    if (!system->start(image, true)) fail(system->error() + " (the PIL image: cmake --build --preset zynq-pil)");
    link_ = std::move(system);
    counts_insns_ = true;
  }
}

bool QemuTarget::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool QemuTarget::wait_ready() {
  // The image announces itself with one delimiter once its UART receives.
  for (;;) {
    std::uint8_t b = 1;
    const long n = link_->receive(&b, 1, kAnswerTimeout_ms);
    if (n == 0) return fail("the PIL image did not come up within 10 s");
    if (n < 0) return fail("the emulator exited before the PIL image came up: " + link_->error());
    if (b == 0) return true;
  }
}

bool QemuTarget::run_tick(bool run_background) {
  if (!error_.empty()) return false;
  if (tick_ == 0 && !ready_ && !(ready_ = wait_ready())) return false;
  if (!run_background) return fail("a PIL target cannot hold its background back (no slow_overrun fault in PIL)");
  std::uint8_t buf[protocol::kLinkMaxFrame];
  for (std::size_t n; (n = dev_.read_link(buf, sizeof buf)) > 0;) {
    if (!link_->send(buf, n)) return fail(link_->error());
  }
  protocol::SensorFrame f{};
  f.tick = tick_;
  dev_.sample_adc(f.adc_code);
  f.imu_len = static_cast<std::uint8_t>(dev_.read_imu(f.imu, protocol::kPilMaxImuBytes));
  std::uint8_t payload[protocol::kSensorFrameHeader + protocol::kPilMaxImuBytes];
  const std::size_t len = protocol::encode_sensor_frame(f, payload, sizeof payload);
  const std::size_t flen = protocol::encode_link_frame(payload, len, buf, sizeof buf);
  if (len == 0 || flen == 0) return fail("cannot encode the SensorFrame of tick " + std::to_string(tick_));
  if (!link_->send(buf, flen)) return fail(link_->error());

  bool answered = false;
  protocol::ActuatorFrame a{};
  // A deadline for the whole answer, not only for silence: an image that talks without
  // answering (the board image, say) must not keep the runner waiting either.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kAnswerTimeout_ms);
  while (!answered) {
    if (std::chrono::steady_clock::now() > deadline) {
      return fail("no ActuatorFrame from the PIL target within 10 s at tick " + std::to_string(tick_));
    }
    const long n = link_->receive(buf, sizeof buf, kAnswerTimeout_ms);
    if (n == 0) return fail("no ActuatorFrame from the PIL target within 10 s at tick " + std::to_string(tick_));
    if (n < 0) return fail("the PIL target closed its UART (QEMU exited) at tick " + std::to_string(tick_));
    std::string problem;
    decoder_.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* pl, std::size_t pn) {
      if (pn > 0 && pl[0] == protocol::kActuatorFrameType) {
        const protocol::PilDecode d = protocol::decode_actuator_frame(pl, pn, a);
        if (d != protocol::PilDecode::ok) {
          problem = std::string("bad ActuatorFrame: ") + protocol::to_string(d);
        } else if (a.tick != tick_) {
          problem = "ActuatorFrame of tick " + std::to_string(a.tick) + " while waiting for " + std::to_string(tick_);
        } else {
          answered = true;
        }
        return;
      }
      // Replies and telemetry: to the devices, framed again as they came off the wire.
      std::uint8_t frame[protocol::kLinkMaxFrame];
      const std::size_t fl = protocol::encode_link_frame(pl, pn, frame, sizeof frame);
      dev_.write_link(frame, fl);
    });
    if (!problem.empty()) return fail(problem);
  }

  runtime::TickOutputs out{};
  for (int i = 0; i < 6; ++i) out.duty_q15[i] = a.duty_q15[i];
  out.drives_enabled = (a.status & protocol::kPilStatusDrives) != 0U;
  out.faults = protocol::pil_status_faults(a.status);
  dev_.apply(out);
  faults_ = out.faults;
  mode_ = static_cast<runtime::Mode>(protocol::pil_status_mode(a.status));
  if (a.fast_tick_cost > fast_max_counts_) fast_max_counts_ = a.fast_tick_cost;
  if (a.slow_step_cost > slow_max_counts_) slow_max_counts_ = a.slow_step_cost;
  ++tick_;
  return true;
}

model::Vec12 QemuTarget::estimate() const {
  model::Vec12 x;
  for (int i = 0; i < 12; ++i) x(i) = static_cast<double>(telemetry_.estimate[i]);
  return x;
}

model::Vec6 QemuTarget::legs_measured_m() const {
  model::Vec6 l;
  for (int i = 0; i < 6; ++i) l(i) = static_cast<double>(telemetry_.legs_m[i]);
  return l;
}

model::Vec6 QemuTarget::force_n() const {
  model::Vec6 f;
  for (int i = 0; i < 6; ++i) f(i) = static_cast<double>(telemetry_.force_n[i]);
  return f;
}

std::uint32_t QemuTarget::slow_overruns() const { return telemetry_.counters[runtime::kSlowOverruns]; }

}  // namespace stewart::sim
