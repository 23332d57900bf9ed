#include "board_loop.hpp"

#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "instance_lock.hpp"
#include "myrio_io.hpp"
#include "param_file.hpp"
#include "params/board_myrio.hpp"
#include "params/profile.hpp"
#include "runtime/firmware.hpp"
#include "rt_thread.hpp"
#include "runtime/timing_histogram.hpp"
#include "serial.hpp"
#include "tick_timer.hpp"
#include "udp.hpp"

namespace stewart::bsp::myrio {
namespace {

constexpr long kPeriod_ns = 1'000'000;
constexpr int kPollTimeout_ms = 1;
constexpr std::uint32_t kHeartbeatTicks = 500;

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop.store(true); }

// The image of a param_save, written off the real-time threads.
struct ParamWriter {
  const char* path = kDefaultParamPath;
  std::uint8_t image[runtime::ParamStore::kImageMax] = {};
  std::size_t length = 0;
  std::atomic<int> state{0};  // 0 idle, 1 to write, 2 written (result in ok)
  bool ok = false;
  const char* error = "";
};

struct Shared {
  runtime::Firmware* fw = nullptr;
  ParamWriter writer;
  bool save_submitted = false;
  MyRioIo io;
  SerialPort imu;
  UdpPort link;
  std::atomic<std::uint32_t> ticks{0};
  std::atomic<std::uint32_t> overruns{0};
  std::atomic<std::uint32_t> imu_bytes{0};
  runtime::TimingHistogram tick_late;  // the timing message's (Firmware::attach_tick_lateness)
};

void* tick_thread(void* arg) {
  Shared& s = *static_cast<Shared*>(arg);
  TickTimer timer(kPeriod_ns);
  timer.start();
  while (!g_stop.load(std::memory_order_relaxed)) {
    bool overrun = false;
    s.tick_late.record_ns(timer.wait(overrun));
    if (overrun) s.overruns.fetch_add(1, std::memory_order_relaxed);
    s.io.tick(*s.fw, true);
    s.ticks.fetch_add(1, std::memory_order_release);
  }
  s.io.drives_off();
  return nullptr;
}

// Hands a pending save to the writer, and its result back to the firmware.
void service_save(Shared& s) {
  ParamWriter& w = s.writer;
  if (w.state.load(std::memory_order_acquire) == 2) {
    if (!w.ok) std::fprintf(stderr, "stewart_fw: param_save: %s: %s\n", w.path, w.error);
    s.fw->save_done(w.ok);
    s.save_submitted = false;
    w.state.store(0, std::memory_order_release);
  }
  std::size_t n = 0;
  const std::uint8_t* image = s.fw->save_request(n);
  if (image == nullptr || s.save_submitted || w.state.load(std::memory_order_acquire) != 0) return;
  std::memcpy(w.image, image, n);
  w.length = n;
  s.save_submitted = true;
  w.state.store(1, std::memory_order_release);
}

void* writer_thread(void* arg) {
  ParamWriter& w = static_cast<Shared*>(arg)->writer;
  while (!g_stop.load(std::memory_order_relaxed)) {
    if (w.state.load(std::memory_order_acquire) != 1) {
      usleep(10000);
      continue;
    }
    w.ok = write_param_file(w.path, w.image, w.length, w.error);
    w.state.store(2, std::memory_order_release);
  }
  return nullptr;
}

void* background_thread(void* arg) {
  Shared& s = *static_cast<Shared*>(arg);
  std::uint8_t buf[1024];
  std::uint32_t last_imu = 0;
  while (!g_stop.load(std::memory_order_relaxed)) {
    pollfd fds[2] = {{s.imu.fd(), POLLIN, 0}, {s.link.fd(), POLLIN, 0}};
    poll(fds, 2, kPollTimeout_ms);
    for (long n; (n = s.imu.read(buf, sizeof buf)) > 0;) {
      s.fw->on_imu_bytes(buf, static_cast<std::size_t>(n));
      s.imu_bytes.fetch_add(static_cast<std::uint32_t>(n), std::memory_order_relaxed);
    }
    for (long n; (n = s.link.receive(buf, sizeof buf, 0)) > 0;) {
      const std::uint32_t accepted = s.fw->accepted_commands();
      s.fw->on_link_bytes(buf, static_cast<std::size_t>(n));
      if (s.fw->accepted_commands() != accepted) s.link.adopt_last_sender();
      std::uint8_t answer[protocol::kLinkMaxFrame];
      if (const std::size_t k = s.fw->take_sender_answer(answer, sizeof answer)) s.link.answer_last_sender(answer, k);
    }
    s.fw->run_pending();
    service_save(s);
    for (std::size_t n; (n = s.fw->take_link_bytes(buf, sizeof buf)) > 0;) s.link.write(buf, n);

    const std::uint32_t ticks = s.ticks.load(std::memory_order_acquire);
    const std::uint32_t imu = s.imu_bytes.load(std::memory_order_relaxed);
    std::uint8_t leds = (ticks / kHeartbeatTicks) % 2U == 0U ? kLedHeartbeat : 0U;
    if (s.fw->mode() == runtime::Mode::run) leds |= kLedRun;
    if (s.fw->faults() != 0U) leds |= kLedFault;
    if (imu != last_imu) leds |= kLedImu;
    last_imu = imu;
    s.io.leds(leds);
  }
  return nullptr;
}

int fail(const char* what, const char* why) {
  std::fprintf(stderr, "stewart_fw: %s: %s\n", what, why);
  return 1;
}

Shared g_shared;

}  // namespace

int run_board(const BoardOptions& o, runtime::Firmware& fw) {
  const params::MyRioBoard& b = params::kMyRioBoard;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return fail("mlockall", std::strerror(errno));
  const char* error = "";
  Shared& s = g_shared;
  s.fw = &fw;
  fw.attach_tick_lateness(&s.tick_late);
  s.writer.path = o.param_path != nullptr ? o.param_path : kDefaultParamPath;
  static InstanceLock lock;
  if (!lock.take(o.lock_path != nullptr ? o.lock_path : b.lock_path, error)) return fail("FPGA", error);
  if (!s.io.start(o.fpga_library, o.bitfile != nullptr ? o.bitfile : b.bitfile, error)) {
    return fail("FPGA", error);
  }
  if (!s.imu.open(o.imu_path, error)) {
    s.io.stop();
    return fail(o.imu_path, error);
  }
  if (!s.link.listen(nullptr, o.link_port != 0 ? o.link_port : b.link_port, o.peer_host, o.peer_port, error)) {
    s.io.stop();
    return fail("link", error);
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  pthread_t tick{}, background{}, writer{};
  if (pthread_create(&writer, nullptr, writer_thread, &s) != 0) {
    s.io.stop();
    return fail("threads", "cannot start the parameter writer");
  }
  if (!start_fifo_thread(tick, tick_thread, &s, b.fast_priority, error)) {
    g_stop.store(true);
    pthread_join(writer, nullptr);
    s.io.stop();
    return fail("threads", error);
  }
  if (!start_fifo_thread(background, background_thread, &s, b.slow_priority, error)) {
    g_stop.store(true);
    pthread_join(tick, nullptr);
    pthread_join(writer, nullptr);
    s.io.stop();
    return fail("threads", error);
  }
  std::fprintf(stderr, "stewart_fw: running (link on UDP port %u); SIGINT or SIGTERM stops\n",
               static_cast<unsigned>(o.link_port != 0 ? o.link_port : b.link_port));
  pthread_join(tick, nullptr);
  pthread_join(background, nullptr);
  pthread_join(writer, nullptr);
  s.io.stop();
  const runtime::TimingSnapshot late = s.tick_late.snapshot();
  std::fprintf(stderr,
               "stewart_fw: stopped, drives off (%u ticks, %u overruns, tick lateness p99 <= %u us, max %.1f us, "
               "%u FPGA I/O errors)\n",
               s.ticks.load(), s.overruns.load(), runtime::timing_quantile_bound_us(late, 0.99), late.max_ns * 1e-3,
               s.io.io_errors());
  return 0;
}

}  // namespace stewart::bsp::myrio
