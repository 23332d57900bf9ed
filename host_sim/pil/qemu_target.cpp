#include "pil/qemu_target.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "protocol/pil_frames.hpp"
#include "runtime/faults.hpp"

extern char** environ;

namespace stewart::sim {
namespace {

// Booting takes QEMU well under a second; a slow step under icount a few milliseconds of
// wall time. Ten seconds without an answer is a dead target, not a slow one.
constexpr int kAnswerTimeout_ms = 10000;

}  // namespace

QemuTarget::QemuTarget(const std::string& image, bsp::HostDevices& devices, const protocol::Telemetry& telemetry)
    : dev_(devices), telemetry_(telemetry) {
  if (access(image.c_str(), R_OK) != 0) {
    fail("cannot read the PIL image '" + image + "' (build it: cmake --build --preset zynq-pil)");
    return;
  }
  int in[2], out[2];
  if (pipe(in) != 0 || pipe(out) != 0) {
    fail(std::string("pipe: ") + std::strerror(errno));
    return;
  }
  // A write to a QEMU that has exited must become an error here, not kill the runner.
  signal(SIGPIPE, SIG_IGN);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  for (int fd : {in[0], in[1], out[0], out[1]}) posix_spawn_file_actions_addclose(&fa, fd);
  // UART0 (the IMU's on the board) is not used in PIL: the IMU bytes travel in the frames.
  const char* argv[] = {"qemu-system-arm", "-M", "xilinx-zynq-a9", "-display", "none", "-monitor", "none",
                        "-serial", "null", "-serial", "chardev:pil", "-chardev", "stdio,id=pil,signal=off",
                        "-icount", "shift=0", "-kernel", image.c_str(), nullptr};
  const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(in[0]);
  close(out[1]);
  to_qemu_ = in[1];
  from_qemu_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    fail(std::string("cannot start qemu-system-arm: ") + std::strerror(rc));
  }
}

QemuTarget::~QemuTarget() {
  if (to_qemu_ >= 0) close(to_qemu_);
  if (from_qemu_ >= 0) close(from_qemu_);
  if (pid_ > 0) {
    kill(pid_, SIGKILL);  // nothing to save, and SIGTERM makes QEMU print a notice
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

bool QemuTarget::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool QemuTarget::send(const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t k = write(to_qemu_, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return fail("the PIL target stopped reading (QEMU exited?)");
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool QemuTarget::wait_ready() {
  // The image announces itself with one delimiter once its UART receives.
  for (;;) {
    pollfd p{from_qemu_, POLLIN, 0};
    const int ready = poll(&p, 1, kAnswerTimeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return fail("the PIL image did not come up within 10 s");
    std::uint8_t b = 1;
    const ssize_t n = read(from_qemu_, &b, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail("QEMU exited before the PIL image came up");
    if (b == 0) return true;
  }
}

bool QemuTarget::run_tick(bool run_background) {
  if (!error_.empty()) return false;
  if (tick_ == 0 && !ready_ && !(ready_ = wait_ready())) return false;
  if (!run_background) return fail("a PIL target cannot hold its background back (no slow_overrun fault in PIL)");
  std::uint8_t buf[protocol::kLinkMaxFrame];
  for (std::size_t n; (n = dev_.read_link(buf, sizeof buf)) > 0;) {
    if (!send(buf, n)) return false;
  }
  protocol::SensorFrame f{};
  f.tick = tick_;
  dev_.sample_adc(f.adc_code);
  f.imu_len = static_cast<std::uint8_t>(dev_.read_imu(f.imu, protocol::kPilMaxImuBytes));
  std::uint8_t payload[protocol::kSensorFrameHeader + protocol::kPilMaxImuBytes];
  const std::size_t len = protocol::encode_sensor_frame(f, payload, sizeof payload);
  const std::size_t flen = protocol::encode_link_frame(payload, len, buf, sizeof buf);
  if (len == 0 || flen == 0) return fail("cannot encode the SensorFrame of tick " + std::to_string(tick_));
  if (!send(buf, flen)) return false;

  bool answered = false;
  protocol::ActuatorFrame a{};
  while (!answered) {
    pollfd p{from_qemu_, POLLIN, 0};
    const int ready = poll(&p, 1, kAnswerTimeout_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return fail("no ActuatorFrame from the PIL target within 10 s at tick " + std::to_string(tick_));
    const ssize_t n = read(from_qemu_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail("the PIL target closed its UART (QEMU exited) at tick " + std::to_string(tick_));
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
