// Benchmarks the GNSS filter's per-message work (fusion/gnss_filter.h, 22 states, every
// reference on: the gyro heading and the accelerometer levelling) on a straight drive at 1 m/s:
//   ./glio_bench --benchmark_filter=BM_GnssFilter --benchmark_repetitions=10
// BM_GnssFilterFix: one fix (Update: both gates and the Kalman update; a 10 Hz receiver).
// BM_GnssFilterKeyframe: what a keyframe adds (AddDrift, the gyro's propagation and heading
// comparison, a levelling window). The odometry's AddScan calls both; BM_FusionScan times it
// whole.
#include <benchmark/benchmark.h>

#include <cmath>

#include "common/units.h"
#include "fusion/gnss_filter.h"
#include "fusion/odometry.h"

namespace {

// The filter as the odometry starts it with its default configuration (fusion/config.h: the
// gyro heading and the levelling on, MTi-630 gyro and accelerometer), at t = 0.
fusion::GnssFilter StartedFilter() {
  fusion::GnssFilter f(fusion::GnssFilterConfigOf(fusion::Config{}));
  f.Initialize(0.0);
  f.StartGyro(3.0, 0.0, 1e-8, Eigen::Vector3d::Zero());
  f.StartLevel(Eigen::Matrix3d::Identity(), Eigen::Vector2d::Zero());
  return f;
}

Eigen::Matrix<double, 6, 6> KeyframeDrift() {
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 0.002, 0.002, 0.002, 1e-4, 1e-4, 2e-4;  // m, rad: a registration's covariance
  return sigma.cwiseAbs2().asDiagonal();
}

// A fixed fix of an honest receiver at 1 m/s along x, with a few millimetres of noise that
// does not repeat (deterministic), so the gates and the adaptive noise do their usual work.
Eigen::Vector3d FixAt(double t) {
  return {t + 0.004 * std::sin(7.1 * t), 0.004 * std::cos(5.3 * t), 0.006 * std::sin(3.7 * t)};
}

void BM_GnssFilterFix(benchmark::State& state) {
  fusion::GnssFilter f = StartedFilter();
  const Eigen::Matrix3d reg_cov = Eigen::Matrix3d::Identity() * 1e-6;
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  double t = 0.0;
  int accepted = 0;
  for (auto _ : state) {
    t += 0.1;
    const Eigen::Vector3d p(t, 0.0, 0.0);
    const fusion::GnssDecision d =
        f.Update(t, FixAt(t), p, v, fusion::GnssStatus::kFixed, 0.01, reg_cov);
    accepted += d == fusion::GnssDecision::kAccepted;
    benchmark::DoNotOptimize(d);
    // A keyframe every metre keeps the state's uncertainty where a drive has it.
    if (std::fmod(t + 1e-6, 1.0) < 0.1) f.AddDrift(KeyframeDrift(), p);
  }
  state.counters["accepted"] = benchmark::Counter(accepted, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_GnssFilterFix);

void BM_GnssFilterKeyframe(benchmark::State& state) {
  fusion::GnssFilter f = StartedFilter();
  fusion::LevelSample level;
  level.r = std::pow(0.01 * glio::units::kDegToRad, 2);
  level.duration_s = 5.0;
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0;
    const Eigen::Vector3d p(t, 0.0, 0.0);
    f.AddDrift(KeyframeDrift(), p);
    f.PropagateGyro(1.0, 0.0);
    benchmark::DoNotOptimize(f.UpdateHeading(1e-5 * std::sin(t), 1e-8));
    level.z = Eigen::Vector2d(2e-5 * std::sin(1.3 * t), 2e-5 * std::cos(0.7 * t));
    benchmark::DoNotOptimize(f.UpdateLevel(level, p));
  }
}
BENCHMARK(BM_GnssFilterKeyframe);

}  // namespace
