// Dataset write and read throughput (MB/s of the written file) per format: ROS1 bag (plain,
// LZ4), ROS 2 MCAP (plain, LZ4, Zstandard). The data is a recording given in GLIO_BENCH_DATASET
// (e.g. 10 s of 128-beam data: glio record scenarios/standard.yaml --set duration_s=10 --out
// x.bag), held in memory; without it, 2 s of synthetic 128 x 1800 sweeps.
//   GLIO_BENCH_DATASET=x.bag ./glio_bench --benchmark_filter=BM_Dataset
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "datasets/dataset.h"
#include "worlds/rng.h"

namespace {

struct Format {
  const char* name;
  datasets::DatasetFormat format;
  bool lz4, zstd;
};

constexpr Format kFormats[] = {{"bag", datasets::DatasetFormat::kBag, false, false},
                               {"bag_lz4", datasets::DatasetFormat::kBag, true, false},
                               {"mcap", datasets::DatasetFormat::kMcap, false, false},
                               {"mcap_lz4", datasets::DatasetFormat::kMcap, true, false},
                               {"mcap_zstd", datasets::DatasetFormat::kMcap, false, true}};

datasets::SensorLog SyntheticLog() {
  datasets::SensorLog log;
  worlds::Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    fusion::PointCloud cloud;
    cloud.t_start_s = 0.1 * k;
    for (int i = 0; i < 128 * 1800; ++i) {
      cloud.points_lidar.emplace_back(rng.Uniform(-30, 30), rng.Uniform(-30, 30),
                                      rng.Uniform(-2, 8));
      cloud.time_offset_s.push_back(static_cast<float>(0.1 * i / (128 * 1800)));
      cloud.ring.push_back(static_cast<std::uint16_t>(i % 128));
      cloud.intensity.push_back(static_cast<float>(rng.Uniform(0, 255)));
    }
    log.messages.push_back(cloud);
  }
  return log;
}

const datasets::SensorLog& Log() {
  static const datasets::SensorLog log = [] {
    const char* path = std::getenv("GLIO_BENCH_DATASET");
    return path != nullptr ? datasets::ReadSensorLog(path, {}) : SyntheticLog();
  }();
  return log;
}

std::string OutPath(const Format& f) {
  return (std::filesystem::temp_directory_path() /
          (std::string("glio_bench_dataset_") + f.name +
           (f.format == datasets::DatasetFormat::kBag ? ".bag" : ".mcap")))
      .string();
}

datasets::WriteOptions Options(const Format& f) {
  datasets::WriteOptions options;
  options.format = f.format;
  options.lz4 = f.lz4;
  options.zstd = f.zstd;
  return options;
}

void BM_DatasetWrite(benchmark::State& state) {
  const Format& f = kFormats[state.range(0)];
  const datasets::SensorLog& log = Log();
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    datasets::WriteDataset(OutPath(f), log, Options(f));
    bytes = std::filesystem::file_size(OutPath(f));
  }
  state.SetLabel(f.name);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

void BM_DatasetRead(benchmark::State& state) {
  const Format& f = kFormats[state.range(0)];
  datasets::WriteDataset(OutPath(f), Log(), Options(f));
  const std::uintmax_t bytes = std::filesystem::file_size(OutPath(f));
  std::size_t messages = 0;
  for (auto _ : state) {
    datasets::ReadDataset(
        OutPath(f), {}, [&](const feed::SensorMessage&) { ++messages; }, nullptr, nullptr);
  }
  benchmark::DoNotOptimize(messages);
  std::filesystem::remove(OutPath(f));
  state.SetLabel(f.name);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

BENCHMARK(BM_DatasetWrite)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_DatasetRead)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
