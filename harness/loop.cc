// The loop: one simulator, N fusion cores. Sensor messages are handed to the cores by the feeder
// (feed/feeder.h) the moment the simulator publishes them (sim::Next returns them in time order as
// a driver would), so no core can see the future. Truth and GNSS-truth messages go to the
// recorder only.
#include "harness/loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>
#include <variant>

#include "common/input_error.h"
#include "common/seconds_since.h"
#include "feed/core_counts.h"
#include "feed/feeder.h"
#include "harness/fault_scores.h"
#include "harness/simulation.h"
#include "metrics/metrics_anchor.h"
#include "metrics/mode_traits.h"
#include "replay/gnss_frame.h"

namespace harness {

namespace {

using Clock = std::chrono::steady_clock;

reports::Trajectory ToTrajectory(const std::vector<fusion::StampedPose>& poses,
                                 const Eigen::Isometry3d& T_frame_world) {
  reports::Trajectory out;
  out.Reserve(poses.size());
  for (const fusion::StampedPose& p : poses) {
    const Eigen::Isometry3d T = T_frame_world * p.T_world_body;
    out.Push(p.t_s, T.translation(), Eigen::Quaterniond(T.linear()));
  }
  return out;
}

}  // namespace

fusion::Mode ParseMode(const std::string& name) {
  if (std::optional<fusion::Mode> mode = FindMode(name)) return *mode;
  throw glio::InputError(
      fmt::format("unknown fusion mode '{}' (expected glio, lio, lo or gnss)", name));
}

std::optional<fusion::Mode> FindMode(const std::string& name) {
  for (const fusion::Mode mode :
       {fusion::Mode::kGlio, fusion::Mode::kLio, fusion::Mode::kLo, fusion::Mode::kGnss}) {
    if (name == fusion::ToString(mode)) return mode;
  }
  return std::nullopt;
}

namespace {

// One estimator of the loop and its result so far.
struct Core {
  std::unique_ptr<feed::Estimator> estimator;
  ModeRun run;
  std::unique_ptr<FaultTally> tally;  // GLIO cores with injected faults: counts in windows
};

// One GLIO core per mode, each with the scenario's fusion config in its own mode, then the
// in-process estimators of the user.
std::vector<Core> MakeCores(const Scenario& scenario,
                            const LoopOptions& options,
                            const fusion::Extrinsics& extrinsics) {
  std::vector<Core> cores;
  for (const fusion::Mode mode : options.modes) {
    fusion::Config config = scenario.fusion;
    config.mode = mode;
    Core core;
    // The core is told the nominal extrinsics; the simulator mounts the LiDAR with
    // lidar.extrinsic_error on top (sim::TrueBodyLidar) and stamps on the sensors' clocks.
    core.estimator = std::make_unique<feed::OdometryEstimator>(config, extrinsics);
    core.run.mode = fusion::ToString(mode);
    core.run.core_mode = mode;
    core.tally = std::make_unique<FaultTally>(scenario.faults, config.mode);
    cores.push_back(std::move(core));
  }
  for (const feed::InProcessEstimator& user : options.in_process) {
    Core core;
    core.estimator = user.make();
    core.run.mode = user.name;
    cores.push_back(std::move(core));
  }
  return cores;
}

// The truth of the epoch whose fix was just published: clear satellites for the scores, the
// reported position in the orchard frame for the plots (the orchard frame is ENU).
void RecordGnssTruth(const sim::GnssTruth& gt, std::vector<Core>* cores, LoopResult* result) {
  for (Core& c : *cores) {
    if (!c.run.gnss.empty()) c.run.gnss.back().clear_sats = gt.clear_sats;
  }
  if (gt.state != fusion::GnssStatus::kNone) {
    reports::GnssPoint p;
    p.t_s = gt.t_s;
    p.position_m = gt.antenna_world_m + gt.error_enu_m;
    p.state = fusion::ToString(gt.state);
    // (A fault may have dropped or held the fix: no epoch to take the decision from.)
    if (!cores->empty() && !cores->front().run.gnss.empty() &&
        cores->front().run.gnss.back().accepted.has_value()) {
      p.accepted = *cores->front().run.gnss.back().accepted ? 1 : 0;
    }
    result->fixes.push_back(p);
  }
  result->gnss_truth.push_back(gt);
}

// The estimator's records and estimate once the stream has ended.
void FinishCore(const reports::Trajectory& truth,
                const worlds::GeodeticOrigin& world_origin,
                Core* c) {
  c->estimator->Flush();
  const fusion::Odometry* core = c->estimator->Core();
  if (core != nullptr) {
    c->run.records = core->Records();
    c->run.scan_ms = feed::ScanTimesMs(c->run.records);
    c->run.faults = core->Faults();
    c->run.gnss_counts = core->GnssCounts();
  }
  if (c->tally) c->run.faults_detected = c->tally->detected();
  const std::vector<fusion::StampedPose> poses = c->estimator->Poses();
  c->run.estimate_world = ToTrajectory(poses, Eigen::Isometry3d::Identity());
  c->run.T_orchard_world =
      metrics::AnchorToTruth(truth, c->run.estimate_world,
                             metrics::DefaultAnchor(metrics::TraitsOf(c->run.mode).uses_imu));
  c->run.estimate_orchard = ToTrajectory(poses, c->run.T_orchard_world);
  if (core != nullptr && c->run.core_mode && metrics::TraitsOf(c->run.mode).uses_gnss) {
    if (const std::optional<fusion::Geodetic> origin = core->GnssOrigin()) {
      c->run.estimate_gnss_frame = replay::EstimateInGnssFrame(
          poses, c->run.records, *origin,
          fusion::Geodetic{world_origin.lat_deg, world_origin.lon_deg, world_origin.alt_m});
    }
  }
}

// The feeder of the cores: with injected faults each GLIO core's counters are tallied per
// fault window.
void AddToFeeder(bool tally, std::vector<Core>* cores, feed::Feeder* feeder) {
  for (Core& c : *cores) {
    feed::FeedTarget target{c.estimator.get(), &c.run.gnss, &c.run.fusion_wall_s, {}};
    if (tally && c.tally) {
      FaultTally* fault_tally = c.tally.get();
      target.observe_faults = [fault_tally](double t_s, const feed::CoreCounters& before,
                                            const feed::CoreCounters& after) {
        fault_tally->Observe(t_s, before, after);
      };
    }
    feeder->Add(std::move(target));
  }
}

}  // namespace

LoopResult RunLoop(const Scenario& scenario, const LoopOptions& options) {
  const Clock::time_point t0 = Clock::now();
  LoopResult result;
  Simulation simulation = MakeSimulation(scenario);
  const sim::SimModel& model = *simulation.model;
  result.world = model.world();
  std::vector<Core> cores = MakeCores(scenario, options, model.setup().extrinsics);

  // The injector filters the simulator's stream (faults.h); an empty fault list passes every
  // message unchanged.
  FaultInjector injector(scenario.faults, scenario.seed);
  const bool tally = !injector.empty();
  feed::Feeder feeder;
  AddToFeeder(tally, &cores, &feeder);
  double last_progress_t = -1.0;
  const auto feed = [&](const sim::Message& msg) {
    result.sim_s = std::max(result.sim_s, msg.t_s);
    if (const feed::SensorMessage* sensor = sim::Sensor(msg)) {
      if (std::holds_alternative<fusion::ImuSample>(*sensor)) ++result.imu_messages;
      if (std::holds_alternative<fusion::PointCloud>(*sensor)) ++result.scans;
      feeder.Feed(*sensor, msg.t_s);
    } else if (const auto* gt = sim::Get<sim::GnssTruth>(msg)) {
      RecordGnssTruth(*gt, &cores, &result);
    } else if (const auto* truth = sim::Get<sim::TruthSample>(msg)) {
      result.truth.Push(truth->t_s, truth->T_world_body.translation(),
                        Eigen::Quaterniond(truth->T_world_body.linear()));
    }
    if (options.on_progress && msg.t_s - last_progress_t >= 0.5) {
      last_progress_t = msg.t_s;
      options.on_progress(msg.t_s, glio::SecondsSince(t0));
    }
  };
  std::vector<sim::Message> batch;
  while (std::optional<sim::Message> msg = sim::Next(model, &simulation.state)) {
    if (!tally) {  // no faults: no copy of the sweeps
      feed(*msg);
      continue;
    }
    batch.clear();
    injector.Push(*msg, &batch);
    for (const sim::Message& m : batch) feed(m);
  }
  batch.clear();
  injector.Flush(&batch);
  for (const sim::Message& m : batch) feed(m);
  result.injected = injector.Injected();
  result.fault_events = injector.events();

  for (Core& c : cores) {
    FinishCore(result.truth, result.world.origin, &c);
    result.modes.push_back(std::move(c.run));
  }
  result.wall_s = glio::SecondsSince(t0);
  result.sim_only_wall_s = result.wall_s - feeder.fusion_s();
  return result;
}

}  // namespace harness
