#include "sil/realtime_twin.hpp"

#include <time.h>

#include <algorithm>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "host_shell.hpp"
#include "key_file.hpp"
#include "param_file.hpp"
#include "random_salt.hpp"
#include "runtime/firmware.hpp"
#include "sil/alloc_counter.hpp"
#include "sil/sim_devices.hpp"
#include "link/telemetry_view.hpp"
#include "udp.hpp"

namespace stewart::sim {
namespace {

constexpr long kPeriod_ns = 1'000'000;
constexpr std::size_t kLateBins = 100'000;  // 1 us bins up to 100 ms; later ones in the last

std::uint32_t steady_ns(void*) {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ULL +
                                    static_cast<std::uint64_t>(t.tv_nsec));
}

long long ns_of(const timespec& t) { return static_cast<long long>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec; }
timespec timespec_of(long long ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1'000'000'000LL);
  t.tv_nsec = static_cast<long>(ns % 1'000'000'000LL);
  return t;
}

// The simulated board with its link on a UDP socket instead of the runner's queue.
class TwinDevices final : public SimDevices {
 public:
  TwinDevices(OdePlant& plant, Potentiometers& pots, ImuSim& imu, bsp::myrio::UdpPort& udp, const TwinConfig& c)
      : SimDevices(plant, pots, imu), udp_(udp), params_file_(c.params_file) {}
  void attach(runtime::Firmware& fw) {
    fw_ = &fw;
    fw.set_sender_answers(true);
  }

  // One datagram per call. Before taking the next, the sender of the last one becomes the
  // peer if the firmware accepted a command from it, as the board's background does.
  std::size_t read_link(std::uint8_t* out, std::size_t size) override {
    adopt_if_accepted();
    answer_sender();
    // Injected link garbage (the runner's queue) first, then the network.
    const std::size_t queued = SimDevices::read_link(out, size);
    if (queued > 0) return queued;
    const long n = udp_.receive(out, size, 0);
    return n > 0 ? static_cast<std::size_t>(n) : 0U;
  }
  void write_link(const std::uint8_t* data, std::size_t n) override {
    adopt_if_accepted();
    answer_sender();
    udp_.write(data, n);
  }
  bool store_params(const std::uint8_t* image, std::size_t n) override {
    if (params_file_.empty()) return SimDevices::store_params(image, n);
    const char* error = "";
    if (bsp::myrio::write_param_file(params_file_.c_str(), image, n, error)) return true;
    std::fprintf(stderr, "stewart_sim: %s: %s\n", params_file_.c_str(), error);
    return false;
  }

 private:
  void adopt_if_accepted() {
    if (fw_ == nullptr) return;
    const std::uint32_t accepted = fw_->accepted_commands();
    if (accepted != accepted_seen_) udp_.adopt_last_sender();
    accepted_seen_ = accepted;
  }

  // The last datagram's answer for its sender alone (runtime::Firmware::set_sender_answers).
  void answer_sender() {
    if (fw_ == nullptr) return;
    std::uint8_t answer[protocol::kLinkMaxFrame];
    if (const std::size_t k = fw_->take_sender_answer(answer, sizeof answer)) udp_.answer_last_sender(answer, k);
  }

  bsp::myrio::UdpPort& udp_;
  std::string params_file_;
  runtime::Firmware* fw_ = nullptr;
  std::uint32_t accepted_seen_ = 0;
};

double percentile_us(const std::vector<std::uint32_t>& hist, std::uint64_t total, double q) {
  if (total == 0) return 0.0;
  const std::uint64_t rank = static_cast<std::uint64_t>(q * static_cast<double>(total - 1));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < hist.size(); ++b) {
    seen += hist[b];
    if (seen > rank) return static_cast<double>(b);
  }
  return static_cast<double>(hist.size() - 1);
}

}  // namespace

TwinStats run_twin(const SilConfig& c, const TwinConfig& t, const volatile std::sig_atomic_t& stop,
                   void (*ready)(std::uint16_t, void*), void* ctx) {
  TwinStats s;
  const params::Profile& p = *c.profile;
  std::mt19937_64 seeds(c.seed);
  OdePlant plant(p, c.plant, c.payload, model::home_pose(p.geometry));
  Potentiometers pots(p, c.sensors, seeds());
  ImuSim imu(c.sensors, p.mass.gravity_m_s2, seeds());
  std::mt19937_64 garbage_rng(seeds());

  bsp::myrio::UdpPort udp;
  const char* error = "";
  if (!udp.listen(t.bind_host.c_str(), t.port, t.peer_host.empty() ? nullptr : t.peer_host.c_str(), t.peer_port,
                  error)) {
    s.error = std::string(error) + " (" + t.bind_host + ":" + std::to_string(t.port) + ")";
    return s;
  }
  s.port = udp.local_port();

  auto fw = std::make_unique<runtime::Firmware>(p, runtime::Clock{steady_ns, nullptr, 1000});
  // The tick's lateness as a board measures it, for the timing message (its own finer
  // histogram below gives the twin's summary).
  auto tick_late = std::make_unique<runtime::TimingHistogram>();
  fw->attach_tick_lateness(tick_late.get());
  TwinDevices dev(plant, pots, imu, udp, t);
  dev.attach(*fw);
  // The board's start: the stored parameters, then (the local step) the key.
  if (!t.params_file.empty()) {
    std::uint8_t image[runtime::ParamStore::kImageMax];
    std::size_t n = 0;
    const bsp::myrio::ParamFileRead r =
        bsp::myrio::read_param_file(t.params_file.c_str(), image, sizeof image, n, error);
    if (r == bsp::myrio::ParamFileRead::error) {
      s.error = t.params_file + ": " + error;
      return s;
    }
    fw->load_params(r == bsp::myrio::ParamFileRead::ok ? image : nullptr, n);
  } else {
    fw->load_params(nullptr, 0);
  }
  if (!t.key_file.empty()) {
    std::uint8_t key[protocol::kKeySize];
    if (!bsp::read_key_file(t.key_file.c_str(), key, error)) {
      s.error = t.key_file + ": " + error;
      return s;
    }
    std::uint64_t salt = 0;
    if (!bsp::random_salt(salt, error)) {
      s.error = error;
      return s;
    }
    fw->provision_key(t.key_id, key, salt);
  }
  fw->set_insecure(t.insecure);
  // On loopback the link is as local as the Zynq's serial cable (only this machine reaches
  // it): a twin started without a key takes provision_key, as a new board does.
  fw->set_local_provisioning(t.bind_host.rfind("127.", 0) == 0 || t.bind_host == "localhost");
  bsp::HostShell shell(*fw, dev, &allocation_count);
  if (ready != nullptr) ready(s.port, ctx);

  std::vector<std::uint32_t> late(kLateBins, 0U);
  std::uint64_t max_late_ns = 0;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const long long start_ns = ns_of(now);
  long long next_ns = start_ns;
  const std::uint64_t limit =
      t.duration_s > 0.0 ? static_cast<std::uint64_t>(std::llround(t.duration_s * 1000.0)) : ~std::uint64_t{0};
  for (std::uint64_t k = 0; k < limit && stop == 0; ++k) {
    next_ns += kPeriod_ns;
    const timespec deadline = timespec_of(next_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR && stop == 0) {
    }
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long late_ns = std::max(0LL, ns_of(now) - next_ns);
    late[std::min(kLateBins - 1, static_cast<std::size_t>(late_ns / 1000))] += 1U;
    max_late_ns = std::max<std::uint64_t>(max_late_ns, static_cast<std::uint64_t>(late_ns));
    tick_late->record_ns(static_cast<std::uint32_t>(std::min<long long>(late_ns, 0xFFFFFFFFLL)));
    if (late_ns > kPeriod_ns) {
      ++s.slips;
      next_ns = ns_of(now);
    }
    // Faults at wall-clock time since the start.
    const double ts = static_cast<double>(ns_of(now) - start_ns) * 1e-9;
    const double sim_t = static_cast<double>(k) * 1e-3;
    dev.t_s = sim_t;
    const bool background = apply_faults(c.faults, ts, k, imu, pots, dev, garbage_rng);
    imu.advance(sim_t, plant.state());
    shell.run_tick(background);
    plant.step(1e-3);
    ++s.ticks;
  }
  s.late_p50_us = percentile_us(late, s.ticks, 0.50);
  s.late_p99_us = percentile_us(late, s.ticks, 0.99);
  s.late_max_us = static_cast<double>(max_late_ns) * 1e-3;
  s.faults = fw->faults();
  s.final_mode = runtime::to_string(fw->mode());
  s.fw_heap_allocs = shell.fw_heap_allocs();
  s.ok = true;
  return s;
}

std::string twin_json(const TwinConfig& c, const TwinStats& s) {
  nlohmann::ordered_json j;
  j["target"] = "twin";
  j["ok"] = s.ok;
  if (!s.ok) j["error"] = s.error;
  j["link"] = c.bind_host + ":" + std::to_string(s.port);
  j["ticks"] = s.ticks;
  j["slips"] = s.slips;
  j["late_us"] = {{"p50", s.late_p50_us}, {"p99", s.late_p99_us}, {"max", s.late_max_us}};
  j["faults"] = station::fault_names(s.faults);
  j["final_mode"] = s.final_mode;
  j["fw_heap_allocs"] = s.fw_heap_allocs;
  return j.dump();
}

}  // namespace stewart::sim
