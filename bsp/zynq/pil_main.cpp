// Zynq processor-in-the-loop entry point (the zynq-pil build). QEMU does not emulate the PL
// I/O block, so the host plant takes its place on UART1: each SensorFrame (ADC codes and
// the IMU bytes of one millisecond) is one tick, answered by one ActuatorFrame (duties,
// status, the step costs), both as link frames beside the ordinary link messages.
//
// The shell runs in lockstep with the host, in the order bsp/host's shell uses:
//   on_tick, IMU bytes, link bytes, run_pending, outgoing link bytes, ActuatorFrame.
// The slow step thus completes inside the tick it became due in, as in SIL, and the host
// waits for it. The costs are the firmware's own TaskStats on the private timer: under
// QEMU with -icount shift=0, ten instructions per count.
#include <cstddef>
#include <cstdint>

#include "exceptions.hpp"
#include "gic.hpp"
#include "params/profile.hpp"
#include "timers.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/pil_frames.hpp"
#include "runtime/firmware.hpp"
#include "uart.hpp"

namespace {

using namespace stewart;
using bsp::zynq::PrivateTimer;

// QEMU's private timer: 100 counts per microsecond of virtual time.
constexpr std::uint32_t kTimerCountsPerUs = 100;
// 921600 baud from the 100 MHz UART reference clock the first-stage boot loader sets up:
// 100 MHz / (18 * 6) = 925.9 kbaud, 0.5 % off. QEMU ignores the rate.
constexpr bsp::zynq::UartDivisors kLinkBaud{18, 5};
// Link bytes that arrive in a tick's burst ahead of its SensorFrame, handed to the firmware
// after on_tick; more than this goes to the firmware at once.
constexpr std::size_t kPendingLinkBytes = 1024;

std::uint32_t timer_now(void*) { return PrivateTimer::now(); }

runtime::Firmware g_firmware(params::kDefault, runtime::Clock{timer_now, nullptr, kTimerCountsPerUs});

class PilShell {
 public:
  explicit PilShell(runtime::Firmware& fw) : fw_(fw), uart_(bsp::zynq::kUart1Base) {}

  // Ready once the receiver is on: QEMU holds back what the host sent before (and a reset of
  // the FIFO would drop it), so the host waits for this one delimiter, an empty link frame.
  void start() noexcept {
    uart_.configure(kLinkBaud);
    const std::uint8_t ready = 0;
    uart_.write(&ready, 1);
  }

  // Reads what UART1 holds; runs a tick for each complete SensorFrame.
  void poll() noexcept {
    std::uint8_t buf[64];
    const std::size_t n = uart_.read(buf, sizeof buf);
    for (std::size_t i = 0; i < n; ++i) take(buf[i]);
  }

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
      if (splitter_.push(raw_[i]) &&
          protocol::decode_sensor_frame(splitter_.payload(), splitter_.payload_size(), frame_) ==
              protocol::PilDecode::ok) {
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
    for (std::size_t n; (n = fw_.take_link_bytes(bytes, sizeof bytes)) > 0;) uart_.write(bytes, n);

    protocol::ActuatorFrame a{};
    a.tick = frame_.tick;
    for (int i = 0; i < 6; ++i) a.duty_q15[i] = out.duty_q15[i];
    a.status = protocol::pil_status(out.faults, static_cast<std::uint8_t>(fw_.mode()), out.drives_enabled);
    a.fast_tick_cost = fast_cost;
    a.slow_step_cost = slow_cost;
    std::uint8_t payload[protocol::kActuatorFrameSize];
    std::uint8_t frame[protocol::kLinkMaxFrame];
    const std::size_t len = protocol::encode_actuator_frame(a, payload, sizeof payload);
    uart_.write(frame, protocol::encode_link_frame(payload, len, frame, sizeof frame));
  }

  runtime::Firmware& fw_;
  bsp::zynq::Uart uart_;
  protocol::LinkDecoder splitter_;
  protocol::SensorFrame frame_{};
  std::uint8_t raw_[protocol::kLinkMaxFrame] = {};
  std::size_t raw_len_ = 0;
  std::uint8_t pending_[kPendingLinkBytes] = {};
  std::size_t pending_len_ = 0;
};

PilShell g_shell(g_firmware);

}  // namespace

// No interrupt is enabled in the PIL image: the host paces it. One that arrives anyway is
// acknowledged and ended so that it cannot repeat.
extern "C" void zynq_irq() {
  const std::uint32_t iar = bsp::zynq::Gic::acknowledge();
  if ((iar & 0x3FFU) != bsp::zynq::kIrqSpurious) bsp::zynq::Gic::end(iar);
}

// Nothing drives anything here: the host stops getting ActuatorFrames and says so.
extern "C" void zynq_drives_off() {}

extern "C" int main() {
  PrivateTimer::start_free_running();
  g_shell.start();
  for (;;) g_shell.poll();
}
