#include "harness/dataset_record.h"

#include <optional>
#include <variant>

#include "harness/faults.h"
#include "harness/simulation.h"
#include "sim/simulator.h"

namespace harness {

datasets::DatasetMetadata RecordMetadata(const Scenario& scenario, datasets::CloudLayout layout) {
  datasets::DatasetMetadata metadata;
  metadata.cloud_layout = layout;
  metadata.lidar_model = scenario.lidar.preset;
  metadata.lidar_rate_hz = scenario.lidar.rate_hz;
  metadata.source = scenario.name + " seed " + std::to_string(scenario.seed);
  metadata.extrinsics = MakeSimSetup(scenario).extrinsics;
  const worlds::OriginConfig& origin = scenario.world.origin;  // the truth's ENU frame
  metadata.truth_origin = fusion::Geodetic{origin.lat_deg, origin.lon_deg, origin.alt_m};
  return metadata;
}

RecordSummary RecordScenario(
    const Scenario& scenario,
    datasets::DatasetWriter* writer,
    const std::function<void(double sim_t_s, std::size_t scans)>& on_progress) {
  // The world and simulator exactly as RunLoop builds them.
  Simulation simulation = MakeSimulation(scenario);
  RecordSummary summary;
  double last_progress_t = -1.0;
  FaultInjector injector(scenario.faults, scenario.seed);  // as the loop feeds the cores
  const auto write = [&](const sim::Message& msg) {
    summary.sim_s = msg.t_s;
    if (const feed::SensorMessage* sensor = sim::Sensor(msg)) {
      writer->Write(*sensor);
      if (const auto* cloud = std::get_if<fusion::PointCloud>(sensor)) {
        ++summary.scans;
        summary.points += cloud->size();
      }
      if (std::holds_alternative<fusion::ImuSample>(*sensor)) ++summary.imu;
      if (std::holds_alternative<fusion::GnssFix>(*sensor)) ++summary.gnss;
    } else if (const auto* truth = sim::Get<sim::TruthSample>(msg)) {
      writer->WriteTruth({truth->t_s, truth->T_world_body});
      ++summary.truth;
    }
    if (on_progress && msg.t_s - last_progress_t >= 0.5) {
      last_progress_t = msg.t_s;
      on_progress(msg.t_s, summary.scans);
    }
  };
  std::vector<sim::Message> batch;
  while (std::optional<sim::Message> msg = sim::Next(*simulation.model, &simulation.state)) {
    batch.clear();
    injector.Push(*msg, &batch);
    for (const sim::Message& m : batch) write(m);
  }
  batch.clear();
  injector.Flush(&batch);
  for (const sim::Message& m : batch) write(m);
  writer->Close();
  summary.messages = writer->num_messages();
  return summary;
}

}  // namespace harness
