// stewart_soak: hours of simulated operation, random scenarios back to back.
//
//   stewart_soak --hours H [--jobs N] [--seed S] [--faults random|none] [--plant fast|reference]
//
// N worker threads each run SIL scenarios (step, sine or hold, random length and seed)
// until the simulated time is used up; with --faults random every run gets one random
// injected fault. Per simulated hour it prints the errors, overruns, faults raised against
// faults injected, heap allocations and non-finite values; it exits 1 on anything
// unexpected: a fault nobody injected, an injected fault not detected in time (its own
// threshold plus 20 ms), a first fault that is not the injected one, a NaN, an allocation
// or an overrun. The last line is a JSON summary.
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_conventions.hpp"
#include "sil/fault_spec.hpp"
#include "sil/sil_run.hpp"

namespace {

using namespace stewart;

constexpr double kMinRun_s = 5.0;
constexpr double kMaxRun_s = 60.0;

struct Totals {
  double sim_s = 0.0;
  double wall_s = 0.0;
  long runs = 0;
  long injected = 0;
  long detected = 0;
  long problems = 0;
  double worst_e_t_final = 0.0;
  double worst_e_l_final = 0.0;
  std::uint64_t allocs = 0;
  std::uint64_t overruns = 0;           // in runs without an injected slow-step overrun
  std::uint64_t injected_overruns = 0;  // in runs with one (expected there)
  long non_finite = 0;
  double next_report_s = 3600.0;
};

sim::FaultEvent random_fault(std::mt19937_64& rng, double run_s) {
  static const sim::FaultKind kinds[] = {sim::FaultKind::imu_dropout,  sim::FaultKind::imu_corrupt,
                                         sim::FaultKind::adc_spike,    sim::FaultKind::open_pot,
                                         sim::FaultKind::slow_overrun, sim::FaultKind::link_garbage};
  std::uniform_int_distribution<int> pick(0, static_cast<int>(sizeof kinds / sizeof kinds[0]) - 1);
  std::uniform_int_distribution<int> channel(0, 5);
  std::uniform_real_distribution<double> start(1.0, std::fmax(1.5, run_s - 2.0));
  sim::FaultEvent e{kinds[pick(rng)], -1, start(rng), -1.0};
  switch (e.kind) {
    case sim::FaultKind::adc_spike:
      e.channel = channel(rng);
      e.duration_s = 0.002;
      break;
    case sim::FaultKind::open_pot: e.channel = channel(rng); break;
    case sim::FaultKind::imu_corrupt: e.duration_s = 0.05; break;
    case sim::FaultKind::link_garbage: e.duration_s = 1.0; break;
    case sim::FaultKind::slow_overrun: e.duration_s = 0.5; break;
    default: break;
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  double hours = -1.0;
  int jobs = 2;
  std::uint64_t seed = 1;
  std::string fault_mode = "none";
  std::string plant = "fast";
  CLI::App app{"stewart_soak: hours of simulated operation, random scenarios back to back"};
  app.add_option("--hours", hours, "simulated hours")->required()->check(CLI::Range(1e-6, 1000.0));
  app.add_option("--jobs", jobs, "worker threads")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--seed", seed, "the campaign's seed")->capture_default_str();
  app.add_option("--faults", fault_mode, "one random injected fault per run, or none")
      ->check(CLI::IsMember({"random", "none"}))
      ->capture_default_str();
  app.add_option("--plant", plant, "fast, or reference: two bodies per leg, every step solved (make bench-plant)")
      ->check(CLI::IsMember({"fast", "reference"}))
      ->capture_default_str();
  const int rc = apps::parse_command_line(app, argc, argv, "stewart_soak");
  if (rc >= 0) return rc;
  const bool faults = fault_mode == "random";

  const double budget_s = hours * 3600.0;
  std::atomic<double> claimed{0.0};
  std::mutex mu;
  Totals t;
  std::vector<std::thread> workers;
  for (int j = 0; j < jobs; ++j) {
    workers.emplace_back([&, j] {
      std::mt19937_64 rng(seed * 1000003ULL + static_cast<std::uint64_t>(j));
      for (;;) {
        std::uniform_real_distribution<double> length(kMinRun_s, kMaxRun_s);
        const double run_s = length(rng);
        double before = claimed.load();
        while (before < budget_s && !claimed.compare_exchange_weak(before, before + run_s)) {
        }
        if (before >= budget_s) return;
        sim::SilConfig c;
        if (plant == "reference") c.plant = sim::reference_plant(c.plant);
        const control::Scenario scenarios[] = {control::Scenario::step, control::Scenario::sine,
                                               control::Scenario::hold};
        c.scenario = scenarios[rng() % 3];
        c.duration_s = run_s;
        c.seed = rng();
        c.controller = rng() % 4 == 0 ? control::ControllerId::kinematic : control::ControllerId::fl_lqr;
        if (faults) c.faults.push_back(random_fault(rng, run_s));
        const sim::SilResult r = sim::run_sil(c);

        std::string problem;
        if (!r.ok) problem = r.error;
        const sim::FaultJudgment judged =
            sim::judge_faults(r.injected, r.detected_after_s, r.due_after_s, r.first_faults, r.faults_seen);
        for (std::size_t i = 0; i < judged.events.size(); ++i) {
          const sim::EventJudgment& ev = judged.events[i];
          if (!ev.judged()) continue;
          if (!ev.on_time()) {
            problem = std::string(sim::to_string(r.injected[i].kind)) + " not detected within " +
                      std::to_string(ev.deadline_s) + " s";
          } else if (!ev.first) {
            problem = std::string(sim::to_string(r.injected[i].kind)) + " was not the first fault raised";
          }
        }
        if (judged.unexpected_bits != 0U)
          problem = "a fault nobody injected (bits " + std::to_string(judged.unexpected_bits) + ")";
        if (r.non_finite) problem = "non-finite state";
        if (r.fw_heap_allocs != 0U) problem = "firmware heap allocation";
        const bool overrun_injected = !c.faults.empty() && c.faults[0].kind == sim::FaultKind::slow_overrun;
        if (r.deadline_overruns != 0U && !overrun_injected) problem = "slow-step overruns";

        std::lock_guard<std::mutex> lock(mu);
        t.sim_s += r.sim_s + r.boot_s;
        t.wall_s += r.wall_s;
        ++t.runs;
        for (const sim::EventJudgment& ev : judged.events) {
          if (ev.deadline_s > 0.0) {
            ++t.injected;
            if (ev.detected_after_s >= 0.0) ++t.detected;
          }
        }
        t.allocs += r.fw_heap_allocs;
        (overrun_injected ? t.injected_overruns : t.overruns) += r.deadline_overruns;
        t.non_finite += r.non_finite ? 1 : 0;
        if (r.faults_seen == 0U) {
          t.worst_e_t_final = std::fmax(t.worst_e_t_final, r.e_t_final);
          t.worst_e_l_final = std::fmax(t.worst_e_l_final, r.e_l_final);
        }
        if (!problem.empty()) {
          ++t.problems;
          std::fprintf(stderr, "stewart_soak: run %ld (scenario %s, seed %llu%s%s): %s\n", t.runs,
                       control::to_string(c.scenario), static_cast<unsigned long long>(c.seed),
                       c.faults.empty() ? "" : ", fault ", c.faults.empty() ? "" : sim::to_string(c.faults[0].kind),
                       problem.c_str());
        }
        while (t.sim_s >= t.next_report_s) {
          std::printf(
              "hour %.0f: runs %ld, injected %ld detected %ld, worst e_t_final %.4f e_l_final %.4f, "
              "overruns %llu (injected %llu), heap %llu, non-finite %ld, problems %ld\n",
              t.next_report_s / 3600.0, t.runs, t.injected, t.detected, t.worst_e_t_final, t.worst_e_l_final,
              static_cast<unsigned long long>(t.overruns), static_cast<unsigned long long>(t.injected_overruns),
              static_cast<unsigned long long>(t.allocs), t.non_finite, t.problems);
          std::fflush(stdout);
          t.next_report_s += 3600.0;
        }
      }
    });
  }
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::thread& w : workers) w.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::ordered_json j;
  j["sim_hours"] = t.sim_s / 3600.0;
  j["wall_s"] = wall;
  j["sim_hours_per_wall_hour"] = wall > 0.0 ? t.sim_s / wall : 0.0;
  j["jobs"] = jobs;
  j["runs"] = t.runs;
  j["faults_injected"] = t.injected;
  j["faults_detected"] = t.detected;
  j["worst_e_t_final"] = t.worst_e_t_final;
  j["worst_e_l_final"] = t.worst_e_l_final;
  j["overruns"] = t.overruns;
  j["injected_overruns"] = t.injected_overruns;
  j["fw_heap_allocs"] = t.allocs;
  j["non_finite"] = t.non_finite;
  j["problems"] = t.problems;
  std::printf("%s\n", j.dump().c_str());
  return t.problems == 0 ? 0 : 1;
}
