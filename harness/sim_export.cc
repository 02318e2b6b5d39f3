#include "harness/sim_export.h"

#include <chrono>
#include <exception>

#include "common/seconds_since.h"
#include "datasets/dataset.h"
#include "harness/dataset_record.h"

namespace harness {

bool WriteSimOnly(const Scenario& scenario,
                  const std::string& out_dir,
                  const SimProgressFn& progress,
                  SimExportSummary* summary,
                  std::string* error) {
  const auto wall_start = std::chrono::steady_clock::now();
  *summary = SimExportSummary{};
  datasets::WriteOptions options;
  options.format = datasets::DatasetFormat::kKitti;
  RecordSummary recorded;
  try {
    datasets::DatasetWriter writer(out_dir.empty() ? "." : out_dir,
                                   RecordMetadata(scenario, datasets::CloudLayout::kVelodyne),
                                   options);
    recorded = RecordScenario(scenario, &writer, [&](double t_s, std::size_t) {
      if (progress) progress(t_s, scenario.duration_s);
    });
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  summary->imu_samples = static_cast<int>(recorded.imu);
  summary->scans = static_cast<int>(recorded.scans);
  summary->gnss_fixes = static_cast<int>(recorded.gnss);
  summary->truth_samples = static_cast<int>(recorded.truth);
  summary->points = static_cast<long long>(recorded.points);
  summary->sim_s = recorded.sim_s;
  if (progress) progress(scenario.duration_s, scenario.duration_s);
  summary->wall_s = glio::SecondsSince(wall_start);
  return true;
}

}  // namespace harness
