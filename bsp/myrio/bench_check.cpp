#include "bench_check.hpp"

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "instance_lock.hpp"
#include "myrio_io.hpp"
#include "params/board_myrio.hpp"
#include "params/fastloop.hpp"
#include "params/profile.hpp"
#include "protocol/hfi_a9.hpp"
#include "rt_thread.hpp"
#include "runtime/timing_histogram.hpp"
#include "serial.hpp"
#include "tick_timer.hpp"

namespace stewart::bsp::myrio {
namespace {

constexpr const params::MyRioBoard& kBoard = params::kMyRioBoard;
constexpr const params::MyRioCheck& kCheck = kBoard.check;
constexpr const params::FastLoop& kFast = params::kFastLoop;
constexpr long kPeriod_ns = 1'000'000;
constexpr int kMaxLateness_s = 60;
constexpr int kSettleSamples = 20;  // pot readings averaged before and after a pulse
constexpr int kExitStopped = 130;

// Wiring (docs/bringup.md, "Wiring"): legs 0-2 on MXP A, 3-5 on MXP B.
constexpr const char* kAiName[6] = {"AI A0", "AI A1", "AI A2", "AI A3", "AI B0", "AI B1"};
constexpr const char* kPwmName[6] = {"PWM A0", "PWM A1", "PWM A2", "PWM B0", "PWM B1", "PWM B2"};

std::atomic<int> g_signal{0};
void on_signal(int s) { g_signal.store(s); }

class CheckLog {
 public:
  ~CheckLog() {
    if (file_ != nullptr) std::fclose(file_);
  }
  bool open(const char* path) {
    file_ = std::fopen(path, "a");
    return file_ != nullptr;
  }
  // To stdout and the file; an answer (`echo` false) only to the file, since the terminal
  // shows what the user typed.
  void line(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    va_list ap;
    va_start(ap, fmt);
    write(true, fmt, ap);
    va_end(ap);
  }
  void answer(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    va_list ap;
    va_start(ap, fmt);
    write(false, fmt, ap);
    va_end(ap);
  }

 private:
  void write(bool echo, const char* fmt, va_list ap) {
    char text[512];
    std::vsnprintf(text, sizeof text, fmt, ap);
    if (echo) {
      std::printf("%s\n", text);
      std::fflush(stdout);
    }
    if (file_ == nullptr) return;
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    tm t{};
    gmtime_r(&now.tv_sec, &t);
    std::fprintf(file_, "%04d-%02d-%02dT%02d:%02d:%02d.%03ldZ %s\n", t.tm_year + 1900, t.tm_mon + 1, t.tm_mday,
                 t.tm_hour, t.tm_min, t.tm_sec, now.tv_nsec / 1'000'000L, text);
    std::fflush(file_);
  }

  std::FILE* file_ = nullptr;
};

void sleep_ms(int ms) {
  const timespec t{ms / 1000, (ms % 1000) * 1'000'000L};
  nanosleep(&t, nullptr);
}

enum class Reply { yes, no, skip, quit };

// The user's answer to a question, read a line at a time; a signal or the end of input is
// quit. `words` are what counts as yes (the first) and no (the second, or null).
Reply ask(CheckLog& log, const char* question, const char* yes_word, const char* no_word) {
  std::printf("%s ", question);
  std::fflush(stdout);
  char line[128];
  std::size_t n = 0;
  while (g_signal.load() == 0) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char c = 0;
    const ssize_t k = read(STDIN_FILENO, &c, 1);
    if (k < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (k <= 0) {
      std::printf("\n");
      log.line("> %s  (end of input: stopping)", question);
      return Reply::quit;
    }
    if (c != '\n') {
      if (n + 1 < sizeof line) line[n++] = c;
      continue;
    }
    line[n] = '\0';
    while (n > 0 && (line[n - 1] == '\r' || line[n - 1] == ' ')) line[--n] = '\0';
    log.answer("> %s %s", question, line);
    if (std::strcmp(line, yes_word) == 0 || (yes_word[0] == '\0' && n == 0)) return Reply::yes;
    if (no_word != nullptr && std::strcmp(line, no_word) == 0) return Reply::no;
    if (std::strcmp(line, "s") == 0 || std::strcmp(line, "skip") == 0) return Reply::skip;
    if (std::strcmp(line, "q") == 0 || std::strcmp(line, "quit") == 0) return Reply::quit;
    std::printf("(answer %s%s%s, s to skip or q to stop) %s ", yes_word[0] != '\0' ? yes_word : "Enter",
                no_word != nullptr ? " or " : "", no_word != nullptr ? no_word : "", question);
    std::fflush(stdout);
    n = 0;
  }
  std::printf("\n");
  log.line("> %s  (signal %d: stopping)", question, g_signal.load());
  return Reply::quit;
}

struct PotReading {
  double mean = 0.0;
  int min = 0, max = 0;
};

// Durations in 1 us bins up to 2 ms (the last bin holds everything longer), with the exact
// maximum: p50 and p99 to the microsecond, in 8 KiB whatever the run's length.
struct MicrosecondHistogram {
  static constexpr int kBins = 2001;
  std::uint32_t bin[kBins] = {};
  std::uint32_t count = 0;
  std::uint32_t max_ns = 0;
  void record(std::uint32_t ns) {
    const std::uint32_t us = ns / 1000U;
    ++bin[us < kBins - 1 ? us : kBins - 1];
    ++count;
    if (ns > max_ns) max_ns = ns;
  }
  // The p-quantile in us (the lower edge of its bin; kBins - 1 means "2 ms or more").
  int quantile_us(double p) const {
    const double rank = p * count;
    std::uint64_t seen = 0;
    for (int k = 0; k < kBins; ++k) {
      seen += bin[k];
      if (seen > 0 && static_cast<double>(seen) >= rank) return k;
    }
    return kBins - 1;
  }
};

// The tick of the board (pots in, on_tick, outputs forced off) in the firmware's real-time
// thread, for the lateness measurement.
struct TickRun {
  MyRioIo* io = nullptr;
  runtime::Firmware* fw = nullptr;
  int ticks = 0;
  int done = 0;
  std::uint32_t overruns = 0;
  MicrosecondHistogram late_fine, work;
  runtime::TimingHistogram late;  // the timing message's buckets, as telemetry will show them
};

std::uint32_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ULL +
                                    static_cast<std::uint64_t>(t.tv_nsec));
}

void* tick_run_thread(void* arg) {
  TickRun& r = *static_cast<TickRun*>(arg);
  TickTimer timer(kPeriod_ns);
  timer.start();
  for (int k = 0; k < r.ticks && g_signal.load(std::memory_order_relaxed) == 0; ++k) {
    bool overrun = false;
    const std::uint32_t late = timer.wait(overrun);
    const std::uint32_t t0 = now_ns();
    r.io->tick(*r.fw, false);  // the check never drives from the firmware
    r.work.record(now_ns() - t0);
    r.late_fine.record(late);
    r.late.record_ns(late);
    if (overrun) ++r.overruns;
    r.done = k + 1;
  }
  return nullptr;
}

TickRun g_tick_run;

class BenchCheck {
 public:
  BenchCheck(const CheckOptions& o, runtime::Firmware& fw) : o_(o), fw_(fw) {}

  int run() {
    if (!log_.open(o_.log_path)) {
      std::fprintf(stderr, "stewart_fw: --check: cannot open the log %s: %s (--log PATH)\n", o_.log_path,
                   std::strerror(errno));
      return 1;
    }
    const int rc = steps();
    io_.stop();
    log_.line("outputs off, FPGA session closed");
    if (rc == kExitStopped) {
      log_.line("STOPPED%s: %d failed, %d not confirmed before the stop", g_signal.load() != 0 ? " by a signal" : "",
                failed_, unconfirmed_);
      return rc;
    }
    log_.line("RESULT: %s (%d failed, %d not confirmed); log in %s",
              failed_ == 0 && unconfirmed_ == 0 && rc == 0 ? "PASS" : "CHECK FAILED", failed_, unconfirmed_,
              o_.log_path);
    return failed_ == 0 && unconfirmed_ == 0 && rc == 0 ? 0 : 1;
  }

 private:
  int steps() {
    log_.line("== stewart_fw --check: bench check of a myRIO before the first motion");
    log_.line("FPGA: %s, bitfile %s, signature %s, resource %s", o_.fpga_library, bitfile(), kBoard.signature,
              kBoard.resource);
    log_.line("Every output stays off except during a direction test; Ctrl-C stops with every output off.");
    const char* error = "";
    if (!lock_.take(o_.lock_path != nullptr ? o_.lock_path : kBoard.lock_path, error)) {
      log_.line("FAIL FPGA: %s", error);
      ++failed_;
      return 1;
    }
    if (!io_.start(o_.fpga_library, bitfile(), error)) {
      log_.line("FAIL FPGA: %s", error);
      ++failed_;
      return 1;
    }
    log_.line("FPGA open (NoRun, reset, run, SYSRDY); select registers 0x%02X; every output off",
              kBoard.sysselect_pwm_bits);
    if (ask(log_, "1. Is the motor supply OFF? Type 'off' when it is:", "off", nullptr) != Reply::yes)
      return kExitStopped;
    if (!check_pots()) return faulted_ ? 1 : kExitStopped;
    const Reply on =
        ask(log_, "2. Switch the motor supply ON and type 'on' ('s' skips the motion tests):", "on", nullptr);
    if (on == Reply::quit) return kExitStopped;
    if (on == Reply::skip) {
      log_.line("SKIPPED direction tests (not confirmed)");
      unconfirmed_ += 2 * 6;
    } else if (!check_directions()) {
      return faulted_ ? 1 : kExitStopped;
    }
    if (g_signal.load() != 0) return kExitStopped;
    check_imu();
    if (g_signal.load() != 0) return kExitStopped;
    if (!check_lateness()) return faulted_ ? 1 : kExitStopped;
    return 0;
  }

  const char* bitfile() const { return o_.bitfile != nullptr ? o_.bitfile : kBoard.bitfile; }

  bool io_failed(std::uint32_t errors_before) {
    if (io_.io_errors() == errors_before) return false;
    io_.drives_off();
    log_.line("FAULT: an FPGA register access failed (status %d): every output off, the check stops",
              static_cast<int>(io_.last_status()));
    faulted_ = true;
    ++failed_;
    return true;
  }

  // Every pot, `samples` readings 1 ms apart.
  void sample_pots(int samples, PotReading (&r)[6]) {
    long sum[6] = {};
    for (PotReading& p : r) {
      p.min = 0x7FFFFFFF;
      p.max = 0;
    }
    for (int k = 0; k < samples; ++k) {
      std::uint16_t codes[6];
      io_.read_codes(codes);
      for (int i = 0; i < 6; ++i) {
        sum[i] += codes[i];
        r[i].min = std::min<int>(r[i].min, codes[i]);
        r[i].max = std::max<int>(r[i].max, codes[i]);
      }
      sleep_ms(1);
    }
    for (int i = 0; i < 6; ++i) r[i].mean = static_cast<double>(sum[i]) / samples;
  }

  bool check_pots() {
    const std::uint32_t errors = io_.io_errors();
    PotReading r[6];
    sample_pots(kCheck.pot_samples, r);
    if (io_failed(errors)) return false;
    log_.line("pots: %d readings each, 1 ms apart (0-5 V, 12 bit; plausible: %d < code < %d, noise <= %d codes)",
              kCheck.pot_samples, kFast.adc_open_low_code, kFast.adc_open_high_code, kCheck.pot_noise_max_codes);
    for (int i = 0; i < 6; ++i) {
      const double volts = r[i].mean * kBoard.ai_full_scale_v / kFast.adc_max_code;
      const char* verdict = "plausible";
      if (r[i].min <= kFast.adc_open_low_code) {
        verdict = "IMPLAUSIBLE: at the bottom rail (wiper open, or no 5 V across the pot)";
      } else if (r[i].max >= kFast.adc_open_high_code) {
        verdict = "IMPLAUSIBLE: at the top rail (ground open, or the wiper on 5 V)";
      } else if (r[i].max - r[i].min > kCheck.pot_noise_max_codes) {
        verdict = "IMPLAUSIBLE: noisy (a loose wiper or an unshielded run)";
      }
      pot_ok_[i] = std::strcmp(verdict, "plausible") == 0;
      if (!pot_ok_[i]) ++failed_;
      log_.line("  leg %d pot (%s): code %.1f (min %d, max %d), %.3f V: %s", i + 1, kAiName[i], r[i].mean, r[i].min,
                r[i].max, volts, verdict);
    }
    return g_signal.load() == 0;
  }

  // Leg `leg` driven with `sign` for the pulse; false on a stop or a fault.
  bool pulse(int leg, int sign, double& moved_codes) {
    const std::uint32_t errors = io_.io_errors();
    PotReading before[6], after[6];
    sample_pots(kSettleSamples, before);
    runtime::TickOutputs out{};
    out.drives_enabled = true;
    out.duty_q15[leg] = static_cast<std::int16_t>(sign * kCheck.pulse_duty_q15);
    const int bit = MyRioIo::direction_line(leg, sign);
    log_.line("  output: %s compare %u of %u (%.0f %%), DIO %c%d high, the other lines low, for %d ms", kPwmName[leg],
              static_cast<unsigned>(MyRioIo::compare_value(out.duty_q15[leg])), kBoard.pwm_max + 1U,
              100.0 * kCheck.pulse_duty_q15 / 32768.0, leg < 3 ? 'A' : 'B', bit, kCheck.pulse_ms);
    io_.apply(out);
    int ms = 0;
    for (; ms < kCheck.pulse_ms && g_signal.load() == 0 && io_.io_errors() == errors; ++ms) {
      sleep_ms(1);
      std::uint16_t codes[6];
      io_.read_codes(codes);
      if (codes[leg] <= kFast.adc_open_low_code || codes[leg] >= kFast.adc_open_high_code) {
        log_.line("  leg %d pot reached %u, the end of its range: stopping the pulse", leg + 1,
                  static_cast<unsigned>(codes[leg]));
        break;
      }
    }
    io_.drives_off();
    log_.line("  output: off after %d ms", ms);
    if (io_failed(errors)) return false;
    if (g_signal.load() != 0) return false;
    sample_pots(kSettleSamples, after);
    moved_codes = after[leg].mean - before[leg].mean;
    return !io_failed(errors);
  }

  bool check_directions() {
    log_.line("direction tests: each leg out, then back, at %.0f %% duty for %d ms (up to %.1f mm each way, free leg)",
              100.0 * kCheck.pulse_duty_q15 / 32768.0, kCheck.pulse_ms,
              params::kDefault.actuator.max_speed_m_s * 1e3 * kCheck.pulse_duty_q15 / 32768.0 * kCheck.pulse_ms * 1e-3);
    for (int leg = 0; leg < 6; ++leg) {
      if (!pot_ok_[leg]) {
        // Its pot cannot stop a pulse at the end of the stroke, nor show which way it went.
        log_.line("  SKIPPED leg %d: its pot reads implausibly (step 1); fix it first (not confirmed)", leg + 1);
        unconfirmed_ += 2;
        continue;
      }
      for (int sign : {+1, -1}) {
        const char* way = sign > 0 ? "EXTEND" : "RETRACT";
        char q[160];
        std::snprintf(q, sizeof q, "3.%d%c Leg %d should %s: Enter to drive it, 's' to skip:", leg + 1,
                      sign > 0 ? 'a' : 'b', leg + 1, way);
        const Reply go = ask(log_, q, "", nullptr);
        if (go == Reply::quit) return false;
        if (go == Reply::skip) {
          log_.line("  SKIPPED leg %d %s (not confirmed)", leg + 1, way);
          ++unconfirmed_;
          continue;
        }
        double moved = 0.0;
        if (!pulse(leg, sign, moved)) return false;
        const double want = sign * moved;
        const char* pot = "moved the expected way";
        if (want < -kCheck.pot_moved_min_codes) {
          pot = "moved the OTHER way: motor or pot reversed (swap the motor's wires, or the pot's ends)";
          ++failed_;
        } else if (want < kCheck.pot_moved_min_codes) {
          pot = "did NOT move: no motor supply, an open bridge, a stalled leg, or the wrong channel";
          ++failed_;
        }
        // The nominal calibration's codes per mm: the board's own is not known before it is calibrated.
        const double codes_per_mm =
            static_cast<double>(kFast.adc_code_extended[leg] - kFast.adc_code_retracted[leg]) / (kFast.stroke_m * 1e3);
        log_.line("  leg %d pot changed by %+.1f codes (%+.2f mm): %s", leg + 1, moved, moved / codes_per_mm, pot);
        std::snprintf(q, sizeof q, "    Did leg %d %s (and no other leg move)? [y/n]:", leg + 1, way);
        const Reply seen = ask(log_, q, "y", "n");
        if (seen == Reply::quit) return false;
        if (seen != Reply::yes) {
          ++unconfirmed_;
          log_.line("  NOT CONFIRMED: leg %d %s", leg + 1, way);
        }
      }
    }
    return true;
  }

  void check_imu() {
    SerialPort port;
    const char* error = "";
    log_.line("IMU: %s for %d ms (HFI-A9 at 921600 baud)", o_.imu_path, kCheck.imu_window_ms);
    if (!port.open(o_.imu_path, error)) {
      log_.line("FAIL IMU: %s: %s", o_.imu_path, error);
      ++failed_;
      return;
    }
    protocol::HfiA9Decoder decoder;
    int gyro = 0, euler = 0;
    protocol::HfiFrame last_euler{};
    std::uint8_t buf[512];
    const std::uint32_t t0 = now_ns();
    long bytes = 0;
    while (g_signal.load() == 0 && now_ns() - t0 < static_cast<std::uint32_t>(kCheck.imu_window_ms) * 1'000'000U) {
      pollfd p{port.fd(), POLLIN, 0};
      poll(&p, 1, 10);
      for (long n; (n = port.read(buf, sizeof buf)) > 0;) {
        bytes += n;
        decoder.feed(buf, static_cast<std::size_t>(n), [&](const protocol::HfiFrame& f) {
          if (f.type == protocol::HfiFrame::Type::euler) {
            ++euler;
            last_euler = f;
          } else {
            ++gyro;
          }
        });
      }
    }
    const protocol::HfiCounters& c = decoder.counters();
    const double rate = c.frames * 1000.0 / kCheck.imu_window_ms;
    const bool ok = rate >= kCheck.imu_min_frames_per_s && c.crc_errors * 100U <= c.frames;
    if (!ok) ++failed_;
    log_.line(
        "  %ld bytes, %u frames (%d gyro/accel, %d Euler) = %.0f frames/s, %u CRC errors, %u bytes skipped: %s", bytes,
        c.frames, gyro, euler, rate, c.crc_errors, c.bytes_skipped,
        ok ? "ok"
           : (c.frames == 0 ? "FAIL: no frames (cable, port, baud rate or power)" : "FAIL: too few or damaged frames"));
    if (euler > 0) {
      log_.line("  last attitude: roll %.2f, pitch %.2f, yaw %.2f deg (the platform level: roll and pitch near 0)",
                static_cast<double>(last_euler.value[0]), static_cast<double>(last_euler.value[1]),
                static_cast<double>(last_euler.value[2]));
    }
  }

  bool check_lateness() {
    const int seconds = o_.lateness_s > 0 ? o_.lateness_s : kCheck.lateness_s;
    TickRun& r = g_tick_run;
    r.io = &io_;
    r.fw = &fw_;
    r.ticks = std::min(seconds, kMaxLateness_s) * 1000;
    log_.line("tick: the board's 1 kHz tick (pots in, on_tick, outputs held off) under SCHED_FIFO %d for %d s",
              kBoard.fast_priority, seconds);
    const std::uint32_t errors = io_.io_errors();
    pthread_t t{};
    const char* error = "";
    if (!start_fifo_thread(t, tick_run_thread, &r, kBoard.fast_priority, error)) {
      log_.line("FAIL tick: %s", error);
      ++failed_;
      return true;
    }
    pthread_join(t, nullptr);
    if (io_failed(errors)) return false;
    if (g_signal.load() != 0) return false;
    const int n = r.done;
    if (n == 0) {
      log_.line("FAIL tick: no tick ran");
      ++failed_;
      return true;
    }
    const runtime::TimingSnapshot h = r.late.snapshot();
    const std::uint32_t late_max = r.late_fine.max_ns, work_max = r.work.max_ns;
    const int late_p99 = r.late_fine.quantile_us(0.99);
    log_.line("  %d ticks, %u a whole period late", n, r.overruns);
    log_.line("  wake-up lateness: p50 %d us, p99 %d us, max %.1f us", r.late_fine.quantile_us(0.50), late_p99,
              late_max * 1e-3);
    log_.line("  tick work (pots, on_tick, outputs): p50 %d us, p99 %d us, max %.1f us", r.work.quantile_us(0.50),
              r.work.quantile_us(0.99), work_max * 1e-3);
    log_.line("  lateness histogram:");
    for (int k = 0; k < runtime::kTimingBuckets; ++k) {
      if (h.bucket[k] == 0) continue;
      char range[32];
      if (k == runtime::kTimingBuckets - 1) {
        std::snprintf(range, sizeof range, ">= %u us", runtime::kTimingBoundUs[k - 1]);
      } else {
        std::snprintf(range, sizeof range, "%u-%u us", k == 0 ? 0U : runtime::kTimingBoundUs[k - 1],
                      runtime::kTimingBoundUs[k]);
      }
      log_.line("    %-14s %7u  %5.1f %%", range, h.bucket[k], 100.0 * h.bucket[k] / n);
    }
    // The tick must finish before the next one is due, even at its worst.
    const bool meets = r.overruns == 0 && static_cast<long>(late_max) + static_cast<long>(work_max) < kPeriod_ns;
    if (!meets) ++failed_;
    log_.line("  %s", meets ? "meets the 1 kHz loop: the latest wake-up plus the longest tick ends before the next tick"
                            : "FAIL: does NOT meet the 1 kHz loop (a tick would still run at the next deadline)");
    if (meets && late_p99 > kCheck.lateness_p99_warn_us) {
      log_.line("  note: p99 lateness above %d us: something else runs at a high priority",
                kCheck.lateness_p99_warn_us);
    }
    return true;
  }

  const CheckOptions& o_;
  runtime::Firmware& fw_;
  CheckLog log_;
  InstanceLock lock_;
  MyRioIo io_;
  int failed_ = 0;
  int unconfirmed_ = 0;
  bool pot_ok_[6] = {};
  bool faulted_ = false;
};

}  // namespace

int run_check(const CheckOptions& o, runtime::Firmware& fw) {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "stewart_fw: --check: mlockall: %s (the lateness figures may include page faults)\n",
                 std::strerror(errno));
  }
  BenchCheck check(o, fw);
  return check.run();
}

}  // namespace stewart::bsp::myrio
