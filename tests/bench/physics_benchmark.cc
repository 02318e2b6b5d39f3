// Throughput of the simulator on the default world: physics alone (MuJoCo + controller) and the
// full sensor simulation (IMU, 128-beam LiDAR, GNSS sky view), as real-time factors.
//   ./build/glio_bench --benchmark_filter='BM_Physics|BM_Simulator'
#include <benchmark/benchmark.h>

#include "sim/controller.h"
#include "sim/physics.h"
#include "sim/simulator.h"
#include "worlds/generate.h"

namespace {

const worlds::World& DefaultWorld() {
  static const worlds::World world =
      worlds::GenerateWorld(worlds::WorldConfig{}, worlds::RouteConfig{}, 1);
  return world;
}

// Physics and controller only, range(0) simulated seconds.
void BM_PhysicsRealTimeFactor(benchmark::State& bench) {
  const double duration_s = static_cast<double>(bench.range(0));
  const sim::RobotConfig robot;
  const fusion::Extrinsics extrinsics;
  std::string error;
  const sim::PhysicsModel physics =
      sim::BuildPhysicsModel(DefaultWorld(), robot, extrinsics, &error);
  if (!physics.model) {
    bench.SkipWithError(error.c_str());
    return;
  }
  for (auto _ : bench) {
    sim::MjDataPtr d = sim::MakePhysicsData(physics);
    sim::ControllerState ctl;
    const double dt = physics.model->opt.timestep;
    while (d->time < duration_s) {
      const Eigen::Isometry3d T = sim::BodyPose(d.get());
      const sim::WheelCommand cmd =
          sim::StepController(robot, DefaultWorld().route, d->time, dt, T,
                              (T.linear() * sim::BodyAngularRate(d.get())).z(), &ctl);
      benchmark::DoNotOptimize(sim::StepPhysics(physics, cmd.radps, d.get()));
    }
  }
  bench.counters["sim_s_per_wall_s"] = benchmark::Counter(
      duration_s * static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsRealTimeFactor)
    ->Arg(60)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// All sensors with the given LiDAR preset (0: rs_ruby_plus_128, 1: vlp16), range(1) seconds.
void BM_SimulatorRealTimeFactor(benchmark::State& bench) {
  sim::SimSetup setup;
  setup.lidar.preset = bench.range(0) == 0 ? "rs_ruby_plus_128" : "vlp16";
  setup.duration_s = static_cast<double>(bench.range(1));
  const sim::SimModel model(DefaultWorld(), setup);
  long long points = 0;
  for (auto _ : bench) {
    sim::SimState state = sim::MakeSimState(model);
    while (auto msg = sim::Next(model, &state)) {
      if (const auto* pc = sim::Get<fusion::PointCloud>(*msg)) {
        points += static_cast<long long>(pc->size());
      }
      benchmark::DoNotOptimize(msg);
    }
  }
  bench.counters["sim_s_per_wall_s"] = benchmark::Counter(
      setup.duration_s * static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
  bench.SetItemsProcessed(points);
}
BENCHMARK(BM_SimulatorRealTimeFactor)
    ->Args({0, 60})
    ->Args({1, 60})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
