// Benchmarks one whole fusion::Odometry::AddScan (mode glio) on simulated orchard scans: the
// real simulator (MuJoCo robot, Embree LiDAR, IMU and GNSS models) drives the standard 6-row x
// 100 m orchard; the core is warmed up on the first seconds (3 s standstill calibration, then
// driving), the following scans are recorded with the IMU/GNSS messages between them, and only
// the AddScan calls are timed (steady state, warm map).
//   ./glio_bench --benchmark_filter=BM_FusionScan --benchmark_repetitions=10
// BM_FusionScan/128: RS-Ruby-Plus-like (128 rings, 1800 columns, 10 Hz, ~230 000 points);
// BM_FusionScan/16: VLP-16-like. Counters: per-scan p50/p95 (ms) over the run and the mean of
// each stage of the core's ScanRecord (preprocess, deskew, subsample, icp, map), ICP iterations
// and registration points. Goals on one core: <= 10 ms median (128), <= 3 ms (16).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fusion/odometry.h"
#include "harness/loop.h"
#include "harness/scenario_loader.h"
#include "harness/simulation.h"
#include "sim/simulator.h"

namespace {

constexpr double kWarmUpS = 10.0;  // 3 s calibration, 2 s acceleration, 5 s at cruise speed
constexpr int kRecordedScans = 40;

// The messages between two scans (time order) and the scan itself.
struct Step {
  std::vector<std::variant<fusion::ImuSample, fusion::GnssFix>> before;
  fusion::PointCloud scan;
};

struct Recording {
  std::unique_ptr<fusion::Odometry> warm;
  std::vector<Step> steps;
  double mean_points = 0.0;
};

// The standard scenario (scenarios/standard.yaml: 6 rows x 100 m, 3.5 m rows) with the given
// LiDAR preset, built from the embedded quick.yaml with overrides so no file path is needed.
harness::Scenario BenchScenario(const std::string& preset) {
  return harness::LoadScenario(
      "", {"world.rows=6", "world.row_length_m=100", "lidar.preset=" + preset, "lidar.rate_hz=10"},
      std::uint64_t{1});
}

void Feed(fusion::Odometry* odo, const std::variant<fusion::ImuSample, fusion::GnssFix>& m) {
  if (const auto* imu = std::get_if<fusion::ImuSample>(&m)) {
    odo->AddImu(*imu);
  } else {
    odo->AddGnss(std::get<fusion::GnssFix>(m));
  }
}

double EndTime(const fusion::PointCloud& c) {
  double t = c.t_start_s;
  for (float dt : c.time_offset_s) t = std::max(t, c.t_start_s + static_cast<double>(dt));
  return t;
}

Recording Record(const std::string& preset) {
  harness::Scenario scenario = BenchScenario(preset);
  scenario.duration_s = kWarmUpS + 0.1 * (kRecordedScans + 3);
  harness::Simulation simulation = harness::MakeSimulation(scenario);
  const sim::SimModel& model = *simulation.model;
  const sim::SimSetup& setup = model.setup();
  fusion::Config config = scenario.fusion;
  config.mode = fusion::Mode::kGlio;
  Recording rec;
  rec.warm = std::make_unique<fusion::Odometry>(config, setup.extrinsics);
  Step step;
  std::optional<fusion::PointCloud> waiting;  // a scan waiting for the IMU sample at its end
  double waiting_end = 0.0;
  double points = 0.0;
  while (std::optional<sim::Message> msg = sim::Next(model, &simulation.state)) {
    const bool warm_up = msg->t_s < kWarmUpS;
    if (const auto* imu = sim::Get<fusion::ImuSample>(*msg)) {
      if (warm_up) {
        rec.warm->AddImu(*imu);
      } else {
        step.before.emplace_back(*imu);
      }
    } else if (const auto* fix = sim::Get<fusion::GnssFix>(*msg)) {
      if (warm_up) {
        rec.warm->AddGnss(*fix);
      } else {
        step.before.emplace_back(*fix);
      }
    } else if (const auto* cloud = sim::Get<fusion::PointCloud>(*msg)) {
      if (warm_up) {
        rec.warm->AddScan(*cloud);
      } else if (!waiting) {
        waiting = *cloud;
        waiting_end = EndTime(*cloud);
      }
    }
    // A scan is handed over once the IMU covers it, so the timed AddScan processes it at once
    // (in the loop the same work happens in the AddImu call that completes it).
    if (waiting && !step.before.empty()) {
      const auto* last = std::get_if<fusion::ImuSample>(&step.before.back());
      if (last != nullptr && last->t_s >= waiting_end) {
        step.scan = std::move(*waiting);
        waiting.reset();
        points += static_cast<double>(step.scan.size());
        rec.steps.push_back(std::move(step));
        step = Step{};
        if (static_cast<int>(rec.steps.size()) == kRecordedScans) break;
      }
    }
  }
  rec.warm->Flush();
  rec.mean_points = rec.steps.empty() ? 0.0 : points / static_cast<double>(rec.steps.size());
  return rec;
}

const Recording& CachedRecording(int beams) {
  static std::map<int, Recording> cache;
  auto it = cache.find(beams);
  if (it == cache.end()) {
    it = cache.emplace(beams, Record(beams == 16 ? "vlp16" : "rs_ruby_plus_128")).first;
  }
  return it->second;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[k];
}

void RunFusionScan(benchmark::State& state, int threads) {
  const Recording& rec = CachedRecording(static_cast<int>(state.range(0)));
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(threads));
  if (rec.steps.empty()) {
    state.SkipWithError("the simulator produced no scans");
    return;
  }
  auto odo = std::make_unique<fusion::Odometry>(*rec.warm);
  std::size_t k = 0;
  std::vector<double> scan_ms;
  fusion::StageTimes sum;
  double iterations = 0.0, reg_points = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    if (k == rec.steps.size()) {
      odo = std::make_unique<fusion::Odometry>(*rec.warm);
      k = 0;
    }
    for (const auto& m : rec.steps[k].before) Feed(odo.get(), m);
    const std::size_t records_before = odo->Records().size();
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    odo->AddScan(rec.steps[k].scan);
    const auto t1 = std::chrono::steady_clock::now();
    state.PauseTiming();
    if (odo->Records().size() != records_before + 1) {
      state.SkipWithError("AddScan did not process the scan at once");
      break;
    }
    const fusion::ScanRecord& r = odo->LastRecord();
    scan_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    sum.preprocess_ms += r.times.preprocess_ms;
    sum.deskew_ms += r.times.deskew_ms;
    sum.subsample_ms += r.times.subsample_ms;
    sum.icp_ms += r.times.icp_ms;
    sum.map_ms += r.times.map_ms;
    iterations += r.icp_iterations;
    reg_points += static_cast<double>(r.points_registration);
    ++k;
    state.ResumeTiming();
  }
  const double n = std::max<double>(1.0, static_cast<double>(scan_ms.size()));
  state.counters["p50_ms"] = Quantile(scan_ms, 0.5);
  state.counters["p95_ms"] = Quantile(scan_ms, 0.95);
  state.counters["preprocess_ms"] = sum.preprocess_ms / n;
  state.counters["deskew_ms"] = sum.deskew_ms / n;
  state.counters["subsample_ms"] = sum.subsample_ms / n;
  state.counters["icp_ms"] = sum.icp_ms / n;
  state.counters["map_ms"] = sum.map_ms / n;
  state.counters["icp_iter"] = iterations / n;
  state.counters["reg_points"] = reg_points / n;
  state.counters["points"] = rec.mean_points;
}
double P95(const std::vector<double>& v) { return Quantile(v, 0.95); }

// One core.
void BM_FusionScan(benchmark::State& state) { RunFusionScan(state, 1); }
BENCHMARK(BM_FusionScan)
    ->Arg(128)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("p95", P95);

// ICP on two TBB threads (the machine's cores).
void BM_FusionScanParallel(benchmark::State& state) { RunFusionScan(state, 2); }
BENCHMARK(BM_FusionScanParallel)
    ->Arg(128)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("p95", P95);

}  // namespace
