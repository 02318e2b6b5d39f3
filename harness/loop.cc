// The loop: one simulator, N fusion cores. Messages are handed to the cores the moment the
// simulator publishes them (sim::Next returns them in time order as a driver would), so no core
// can see the future. Truth and GNSS-truth messages go to the recorder only.
#include "harness/loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "common/input_error.h"
#include "harness/fault_scores.h"
#include "worlds/generate.h"

namespace harness {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

std::vector<double> ScanTimesMs(const std::vector<fusion::ScanRecord>& records) {
  std::vector<double> out;
  out.reserve(records.size());
  for (const fusion::ScanRecord& r : records) out.push_back(r.times.total_ms);
  return out;
}

reports::MemoryBlock MemoryFromRecords(const std::vector<fusion::ScanRecord>& records) {
  constexpr double kMb = 1024.0 * 1024.0;
  reports::MemoryBlock m;
  for (const fusion::ScanRecord& r : records) {
    m.local_map_mb_max = std::max(m.local_map_mb_max, static_cast<double>(r.local_map_bytes) / kMb);
  }
  if (!records.empty()) {
    m.local_map_mb_final = static_cast<double>(records.back().local_map_bytes) / kMb;
    m.keyframe_map_mb = static_cast<double>(records.back().keyframe_map_bytes) / kMb;
    m.keyframes = static_cast<int>(records.back().keyframes);
  }
  return m;
}

fusion::Mode ParseMode(const std::string& name) {
  if (name == "glio") return fusion::Mode::kGlio;
  if (name == "lio") return fusion::Mode::kLio;
  if (name == "lo") return fusion::Mode::kLo;
  if (name == "gnss") return fusion::Mode::kGnss;
  throw glio::InputError(
      fmt::format("unknown fusion mode '{}' (expected glio, lio, lo or gnss)", name));
}

sim::SimSetup MakeSimSetup(const Scenario& scenario) {
  sim::SimSetup setup;
  setup.robot = scenario.robot;
  setup.lidar = scenario.lidar;
  setup.imu = scenario.imu;
  setup.wind = scenario.wind;
  setup.gnss = scenario.gnss;
  setup.duration_s = scenario.duration_s;
  setup.seed = scenario.seed;
  return setup;
}

Eigen::Isometry3d InterpolatePose(const reports::Trajectory& trajectory, double t_s) {
  const std::size_t n = trajectory.size();
  if (n == 0) return Eigen::Isometry3d::Identity();
  if (t_s <= trajectory.t_s.front()) return trajectory.Pose(0);
  if (t_s >= trajectory.t_s.back()) return trajectory.Pose(n - 1);
  const auto it = std::upper_bound(trajectory.t_s.begin(), trajectory.t_s.end(), t_s);
  const std::size_t j = static_cast<std::size_t>(it - trajectory.t_s.begin());
  const std::size_t i = j - 1;
  const double span = trajectory.t_s[j] - trajectory.t_s[i];
  const double a = span > 0.0 ? (t_s - trajectory.t_s[i]) / span : 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (1.0 - a) * trajectory.position_m[i] + a * trajectory.position_m[j];
  T.linear() = trajectory.rotation[i].slerp(a, trajectory.rotation[j]).toRotationMatrix();
  return T;
}

reports::Trajectory TransformTrajectory(const Eigen::Isometry3d& T_a_b,
                                        const reports::Trajectory& in) {
  reports::Trajectory out;
  out.Reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Isometry3d T = T_a_b * in.Pose(i);
    out.Push(in.t_s[i], T.translation(), Eigen::Quaterniond(T.linear()));
  }
  return out;
}

Eigen::Isometry3d AnchorToTruth(const reports::Trajectory& truth,
                                const reports::Trajectory& estimate_world) {
  if (truth.empty() || estimate_world.empty()) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T_orchard_body = InterpolatePose(truth, estimate_world.t_s.front());
  return T_orchard_body * estimate_world.Pose(0).inverse();
}

LoopResult RunLoop(const Scenario& scenario, const LoopOptions& options) {
  const Clock::time_point t0 = Clock::now();
  LoopResult result;
  result.world = worlds::GenerateWorld(scenario.world, scenario.route, scenario.seed);
  const sim::SimSetup setup = MakeSimSetup(scenario);
  const sim::SimModel model(result.world, setup);
  sim::SimState state = sim::MakeSimState(model);

  // One estimator per mode, each GLIO core with the scenario's fusion config in its own mode,
  // then the in-process estimators of the user.
  struct Core {
    std::unique_ptr<Estimator> estimator;
    ModeRun run;
    int gnss_accepted_before = 0;
    std::unique_ptr<FaultTally> tally;  // GLIO cores with injected faults: counts in windows
  };
  std::vector<Core> cores;
  for (const std::string& name : options.modes) {
    fusion::Config config = scenario.fusion;
    config.mode = ParseMode(name);
    Core core;
    // The core is told the nominal extrinsics; the simulator mounts the LiDAR with
    // lidar.extrinsic_error on top (sim::TrueBodyLidar) and stamps on the sensors' clocks.
    core.estimator = std::make_unique<OdometryEstimator>(config, setup.extrinsics);
    core.run.mode = name;
    core.tally = std::make_unique<FaultTally>(scenario.faults, config.mode);
    cores.push_back(std::move(core));
  }
  for (const InProcessEstimator& user : options.in_process) {
    Core core;
    core.estimator = user.make();
    core.run.mode = user.name;
    cores.push_back(std::move(core));
  }

  double fusion_s = 0.0;
  double last_progress_t = -1.0;
  // The feeder: the injector filters the simulator's stream (faults.h); an empty fault list
  // passes every message unchanged. Each core call is timed and, with faults, its counters
  // are read before and after so that each fault is credited with what the core counted.
  FaultInjector injector(scenario.faults, scenario.seed);
  const bool tally = !injector.empty();
  const auto call = [&](Core& c, double t_s, const auto& add) {
    const fusion::Odometry* core = c.estimator->Core();
    const bool count = tally && core != nullptr && c.tally;
    fusion::FaultCounters before;
    if (count) before = core->Faults();
    const Clock::time_point f0 = Clock::now();
    add(*c.estimator);
    const double dt = SecondsSince(f0);
    c.run.fusion_wall_s += dt;
    fusion_s += dt;
    if (count) c.tally->Observe(t_s, before, core->Faults());
  };
  const auto feed = [&](const sim::Message& message) {
    const sim::Message* msg = &message;
    result.sim_s = std::max(result.sim_s, msg->t_s);
    if (const auto* imu = std::get_if<fusion::ImuSample>(&msg->data)) {
      ++result.imu_messages;
      for (Core& c : cores) call(c, msg->t_s, [&](Estimator& e) { e.AddImu(*imu); });
    } else if (const auto* cloud = std::get_if<fusion::PointCloud>(&msg->data)) {
      ++result.scans;
      for (Core& c : cores) call(c, msg->t_s, [&](Estimator& e) { e.AddScan(*cloud); });
    } else if (const auto* fix = std::get_if<fusion::GnssFix>(&msg->data)) {
      for (Core& c : cores) {
        call(c, msg->t_s, [&](Estimator& e) { e.AddGnss(*fix); });
        GnssEpochRecord epoch;
        epoch.t_s = fix->t_s;
        epoch.status = fix->status;
        epoch.clear_sats = fix->num_sats;
        if (const fusion::Odometry* core = c.estimator->Core()) {
          const int accepted = core->GnssCounts().accepted;
          if (fusion::UsesGnss(core->config().mode)) {
            epoch.accepted = accepted > c.gnss_accepted_before;
          }
          c.gnss_accepted_before = accepted;
        }
        c.run.gnss.push_back(epoch);
      }
    } else if (const auto* gt = std::get_if<sim::GnssTruth>(&msg->data)) {
      // The truth of the epoch whose fix was just published: clear satellites for the scores,
      // the reported position in the orchard frame for the plots (the orchard frame is ENU).
      for (Core& c : cores) {
        if (!c.run.gnss.empty()) c.run.gnss.back().clear_sats = gt->clear_sats;
      }
      if (gt->state != fusion::GnssStatus::kNone) {
        reports::GnssPoint p;
        p.t_s = gt->t_s;
        p.position_m = gt->antenna_world_m + gt->error_enu_m;
        p.state = fusion::ToString(gt->state);
        // (A fault may have dropped or held the fix: no epoch to take the decision from.)
        if (!cores.empty() && !cores.front().run.gnss.empty() &&
            cores.front().run.gnss.back().accepted.has_value()) {
          p.accepted = *cores.front().run.gnss.back().accepted ? 1 : 0;
        }
        result.fixes.push_back(p);
      }
      result.gnss_truth.push_back(*gt);
    } else if (const auto* truth = std::get_if<sim::TruthSample>(&msg->data)) {
      result.truth.Push(truth->t_s, truth->T_world_body.translation(),
                        Eigen::Quaterniond(truth->T_world_body.linear()));
    }
    if (options.on_progress && msg->t_s - last_progress_t >= 0.5) {
      last_progress_t = msg->t_s;
      options.on_progress(msg->t_s, SecondsSince(t0));
    }
  };
  std::vector<sim::Message> batch;
  while (std::optional<sim::Message> msg = sim::Next(model, &state)) {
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
    c.estimator->Flush();
    if (const fusion::Odometry* core = c.estimator->Core()) {
      c.run.records = core->Records();
      c.run.scan_ms = ScanTimesMs(c.run.records);
      c.run.faults = core->Faults();
      c.run.gnss_counts = core->GnssCounts();
    }
    if (c.tally) c.run.faults_detected = c.tally->detected();
    const std::vector<fusion::StampedPose> poses = c.estimator->Poses();
    c.run.estimate_world = ToTrajectory(poses, Eigen::Isometry3d::Identity());
    c.run.T_orchard_world = AnchorToTruth(result.truth, c.run.estimate_world);
    c.run.estimate_orchard = ToTrajectory(poses, c.run.T_orchard_world);
    c.run.built_in = c.estimator->Core() != nullptr;
    result.modes.push_back(std::move(c.run));
  }
  result.wall_s = SecondsSince(t0);
  result.sim_only_wall_s = result.wall_s - fusion_s;
  return result;
}

}  // namespace harness
