// How many 100 Hz steps a second the stepped simulation (sil/sil_session.hpp) takes on one
// core, the firmware and the ODE plant in the loop: what the Python package's environment
// can reach at most. The platform moves throughout (a goto of 10 mm every second, up and
// down): a platform at rest costs the plant less (its rest steps).
//
//   bench_sil_session [STEPS]     prints the median of five runs, steps per second
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "protocol/link_messages.hpp"
#include "sil/sil_session.hpp"

using namespace stewart;

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 20000;
  if (steps <= 0) {
    std::fprintf(stderr, "bench_sil_session: STEPS wants a positive number\n");
    return 2;
  }
  std::vector<double> rates;
  for (int run = 0; run < 5; ++run) {
    sim::SilConfig c;
    c.seed = static_cast<std::uint64_t>(run + 1);
    sim::SilSession s(c);
    if (!s.advance_until(runtime::Mode::idle, 10000)) {
      std::fprintf(stderr, "bench_sil_session: no IDLE: %s\n", s.error().c_str());
      return 1;
    }
    s.send(protocol::make_command(protocol::MsgType::arm));
    s.advance(2);
    const model::Vec6 home = s.truth().q;
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      if (k % 100 == 0) {
        protocol::Command g = protocol::make_command(protocol::MsgType::goto_pose);
        for (int i = 0; i < 6; ++i) g.pose[i] = static_cast<float>(home(i));
        g.pose[2] += (k / 100) % 2 == 0 ? 0.01f : 0.0f;
        g.duration_ms = 800;
        s.send(g);
      }
      if (!s.advance(10)) {
        std::fprintf(stderr, "bench_sil_session: %s\n", s.error().c_str());
        return 1;
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s.firmware().faults() != 0U) {
      std::fprintf(stderr, "bench_sil_session: faults 0x%x during the run\n", s.firmware().faults());
      return 1;
    }
    rates.push_back(static_cast<double>(steps) / wall);
  }
  std::sort(rates.begin(), rates.end());
  std::printf("sil session: %.0f steps/s median (min %.0f, max %.0f) of 5 runs of %ld 10-ms steps, one core\n",
              rates[2], rates[0], rates[4], steps);
  return 0;
}
