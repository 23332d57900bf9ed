// Cost of the 100 Hz step on this machine: EKF predict and update (all three blocks),
// FL-LQR (dynamics and the force solve), the actuator map; one forward-kinematics solve
// from the home guess; and the user's frames' conversion of a reference (model/frames.hpp),
// which a slow step adds once a frame is set, and the estimate's conversion back for
// telemetry. Run with repetitions and read the medians:
//   build/host/bin/bench_slow_loop --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// (`make bench` does this). The budget that matters is on the Cortex-A9 (a later issue
// measures instructions under QEMU); these numbers show where the time goes.
#include <benchmark/benchmark.h>

#include <random>

#include "control/actuator_map.hpp"
#include "control/fl_lqr.hpp"
#include "control/reference.hpp"
#include "estimation/ekf.hpp"
#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "model/rotation.hpp"

namespace {

using namespace stewart;

struct SlowLoop {
  model::DynamicsModel model = model::make_dynamics_model(params::kDefault);
  control::FlLqrConfig ctrl = control::make_fl_lqr_config(params::kDefault, control::design_lqr(params::kDefault).K);
  control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  control::CommandState command;
  estimation::Ekf ekf{estimation::make_ekf_config(params::kDefault)};
  control::ReferenceGenerator ref;
  estimation::Measurements z;
  model::Vec6 accel = model::Vec6::Zero();
  double t = 0.0;

  SlowLoop() {
    ref.start(control::Scenario::sine, model::home_pose(params::kDefault.geometry));
    model::Vec6 q = model::home_pose(params::kDefault.geometry);
    q(3) = 0.05;
    model::Legs legs;
    model::inverse_kinematics(model.geometry, q, legs);
    z.legs_m = legs.length_m;
    z.euler_rad = q.tail<3>();
    z.body_rate_rad_s = model::Vec3(0.01, -0.02, 0.005);
    z.has_legs = z.has_euler = z.has_rates = true;
    ekf.init(z.legs_m, z.euler_rad);
  }

  control::LegCommand step() {
    ekf.predict(accel);
    ekf.update(z);
    const control::Reference r = ref.sample(t);
    t += params::kDefault.dt_s;
    model::Legs legs;
    model::inverse_kinematics(model.geometry, ekf.state().head<6>(), legs);
    const control::ForceCommand f = control::fl_lqr(ctrl, model, ekf.state(), r, legs);
    accel = f.accel_cmd;
    return control::legs_for_command(map, command, ekf.state(), f.accel_cmd, f.force_n);
  }
};

void BM_SlowStep(benchmark::State& state) {
  SlowLoop loop;
  for (auto _ : state) benchmark::DoNotOptimize(loop.step());
}
BENCHMARK(BM_SlowStep);

void BM_EkfPredict(benchmark::State& state) {
  SlowLoop loop;
  for (auto _ : state) {
    loop.ekf.predict(model::Vec6::Zero());
    benchmark::DoNotOptimize(loop.ekf.state());
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfUpdate(benchmark::State& state) {
  SlowLoop loop;
  for (auto _ : state) {
    loop.ekf.update(loop.z);
    benchmark::DoNotOptimize(loop.ekf.state());
  }
}
BENCHMARK(BM_EkfUpdate);

void BM_FlLqr(benchmark::State& state) {
  SlowLoop loop;
  const control::Reference r = loop.ref.sample(1.0);
  model::Legs legs;
  model::inverse_kinematics(loop.model.geometry, loop.ekf.state().head<6>(), legs);
  for (auto _ : state) benchmark::DoNotOptimize(control::fl_lqr(loop.ctrl, loop.model, loop.ekf.state(), r, legs));
}
BENCHMARK(BM_FlLqr);

void BM_ForwardKinematics(benchmark::State& state) {
  const model::JointGeometry g = model::make_geometry(params::kDefault.geometry);
  const model::Vec6 home = model::home_pose(params::kDefault.geometry);
  model::Vec6 q;
  q << 0.03, -0.02, 0.40, 0.1, -0.08, 0.15;
  model::Legs legs;
  model::inverse_kinematics(g, q, legs);
  for (auto _ : state) {
    benchmark::DoNotOptimize(model::forward_kinematics(g, params::kDefault.fk, legs.length_m, home));
  }
}
BENCHMARK(BM_ForwardKinematics);

// A reference through a work frame, a tool frame and a pivot: what a step adds with frames set.
void BM_FramesToPlatform(benchmark::State& state) {
  model::FrameParams p;
  p.work_m[2] = 0.02;
  p.work_rad[2] = 0.3;
  p.tool_m[2] = 0.1;
  p.tool_rad[0] = 0.1;
  p.pivot_m[0] = 0.1;
  const model::UserFrames frames(p);
  SlowLoop loop;
  const control::Reference r = loop.ref.sample(1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(control::to_platform(frames, r));
    benchmark::DoNotOptimize(frames.to_user(r.q));
  }
}
BENCHMARK(BM_FramesToPlatform);

}  // namespace

BENCHMARK_MAIN();
