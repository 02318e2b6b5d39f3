// Event scheduling of the simulator: physics is stepped ahead just far enough for the next
// event (an IMU sample, a truth record, a GNSS epoch or a sweep end), then the event is turned
// into messages. Ties at the same time are broken in a fixed order (IMU, truth, GNSS, LiDAR,
// delayed GNSS publication).
//
// Clocks: every measurement is taken at the true time; the sensors' stamps are shifted by their
// clock offsets and jitter, GNSS fixes are published gnss.latency_s after their measurement.
#include "sim/simulator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/pose_interpolation.h"
#include "common/units.h"

using glio::units::kDegToRad;

namespace sim {
namespace {

constexpr double kSettle_s = 1.0;  // physics pre-roll before the stream starts

enum Event {
  kImuEvent = 0,
  kTruthEvent = 1,
  kGnssEvent = 2,
  kSweepEvent = 3,
  kGnssPublishEvent = 4,
  kNumEvents = 5
};

// Clock offset plus jitter: Gaussian of sigma jitter_s truncated at 3 sigma (redrawn beyond),
// drawn only when jitter_s > 0 so that a jitter-free clock draws nothing.
double ClockError(double offset_s, double jitter_s, Rng* rng) {
  if (!(jitter_s > 0.0)) return offset_s;
  double z = rng->Normal();
  while (std::abs(z) > 3.0) z = rng->Normal();
  return offset_s + jitter_s * z;
}

// Advances physics (controller + one MuJoCo step) until the history covers t_s.
void SimulateUntil(const SimModel& model, SimState* s, double t_s) {
  const RobotConfig& robot = model.setup().robot;
  const double dt = model.physics().model->opt.timestep;
  while (s->history.empty() || s->history.back().t_s < t_s) {
    mjData* d = s->data.get();
    const Eigen::Isometry3d T = BodyPose(d);
    const double yaw_rate = (T.linear() * BodyAngularRate(d)).z();
    const WheelCommand cmd =
        StepController(robot, model.world().route, d->time, dt, T, yaw_rate, &s->controller);
    s->history.push_back(
        StepPhysics(model.physics(), cmd.radps, d, &s->brake, d->time < robot.standstill_s));
  }
}

// Index i with history[i].t_s <= t < history[i + 1].t_s, clamped to the held range.
std::size_t Bracket(const std::deque<PhysicsSnapshot>& h, double t_s) {
  if (h.size() < 2 || t_s <= h.front().t_s) return 0;
  const auto it = std::upper_bound(h.begin(), h.end(), t_s,
                                   [](double t, const PhysicsSnapshot& p) { return t < p.t_s; });
  const auto i = static_cast<std::size_t>(it - h.begin());
  return std::min(i == 0 ? 0 : i - 1, h.size() - 2);
}

double Weight(const PhysicsSnapshot& a, const PhysicsSnapshot& b, double t_s) {
  const double span = b.t_s - a.t_s;
  return span > 0.0 ? std::clamp((t_s - a.t_s) / span, 0.0, 1.0) : 0.0;
}

// The mean over (t0, t1] of a snapshot's rate, each snapshot's value held over its physics step
// [t_k, t_k + dt) (MuJoCo's Euler step: v_k+1 = v_k + dt a_k, so the mean specific force is the
// step's velocity change): what an IMU with strapdown integration outputs, the velocity and
// angle increments over its sample interval from internal sampling far above its output rate
// (Xsens MTi-300 data sheet, Movella 2023: "Strapdown Integration (SDI): Yes", accelerometer
// bandwidth 375 Hz; ADIS16475 (Linux IIO driver documentation): delta velocity and delta angle
// "between each sample update"). A point sample of the physics at the output rate aliased the
// contact vibration into the band the odometry integrates: standard, seed 8, the IMU's
// specific force over 5 s windows disagreed with the truth's own motion by 0.2-0.6 mrad of
// gravity, 10 times its white noise.
Eigen::Vector3d MeanOverInterval(const std::deque<PhysicsSnapshot>& h,
                                 double step_s,
                                 double t0,
                                 double t1,
                                 Eigen::Vector3d PhysicsSnapshot::*rate) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double covered = 0.0;
  for (std::size_t k = Bracket(h, t0); k < h.size() && h[k].t_s < t1; ++k) {
    const double begin = std::max(t0, h[k].t_s);
    const double end = std::min(t1, k + 1 < h.size() ? h[k + 1].t_s : h[k].t_s + step_s);
    if (end > begin) {
      sum += (end - begin) * (h[k].*rate);
      covered += end - begin;
    }
  }
  return covered > 0.0 ? Eigen::Vector3d(sum / covered) : h[Bracket(h, t1)].*rate;
}

Eigen::Isometry3d Interpolate(const PhysicsSnapshot& a, const PhysicsSnapshot& b, double w) {
  return glio::InterpolatePose(
      a.T_world_body.translation(), Eigen::Quaterniond(a.T_world_body.linear()),
      b.T_world_body.translation(), Eigen::Quaterniond(b.T_world_body.linear()), w,
      glio::SlerpResult::kNormalized);
}

double EventTime(const SimModel& model, const SimState& s, int e) {
  const SimSetup& setup = model.setup();
  switch (e) {
    case kImuEvent:
      return static_cast<double>(s.imu_k) / setup.imu.rate_hz;
    case kTruthEvent:
      return static_cast<double>(s.truth_k) / setup.robot.truth_rate_hz;
    case kGnssEvent:
      return model.gnss() ? static_cast<double>(s.gnss_k) / setup.gnss.rate_hz
                          : std::numeric_limits<double>::infinity();
    case kSweepEvent:
      return model.lidar() ? static_cast<double>(s.sweep_k + 1) / setup.lidar.rate_hz
                           : std::numeric_limits<double>::infinity();
    case kGnssPublishEvent:
      return s.delayed_gnss.empty() ? std::numeric_limits<double>::infinity()
                                    : s.delayed_gnss.front().first.t_s;
    default:
      return std::numeric_limits<double>::infinity();
  }
}

// The trees' tilt up to t_s: the wind model's sway (advanced to t_s) plus the setup's own
// tilt function (tests), either of which may be absent.
TreeTiltFn TreeTilt(const SimModel& model, SimState* s, double t_s) {
  const WindModel* wind = model.wind();
  if (wind != nullptr) AdvanceWind(*wind, t_s, &s->wind);
  const TreeTiltFn& extra = model.setup().tree_tilt_rad;
  const WindState* state = &s->wind;
  return [wind, state, &extra](int tree, double t) {
    Eigen::Vector2d tilt = Eigen::Vector2d::Zero();
    if (wind != nullptr) tilt += TreeTiltRad(*wind, *state, tree, t);
    if (extra) tilt += extra(tree, t);
    return tilt;
  };
}

}  // namespace

Eigen::Isometry3d TrueBodyLidar(const SimSetup& setup) {
  const LidarExtrinsicError& e = setup.lidar.extrinsic_error;
  const Eigen::Isometry3d T_error =
      fusion::MakePose({e.x_m, e.y_m, e.z_m}, e.roll_deg * kDegToRad, e.pitch_deg * kDegToRad,
                       e.yaw_deg * kDegToRad);
  return setup.extrinsics.T_body_lidar * T_error;
}

SimModel::SimModel(const worlds::World& world, const SimSetup& setup)
    : world_(world), setup_(setup) {
  std::string error;
  physics_ = BuildPhysicsModel(world_, setup_.robot, setup_.extrinsics, &error);
  if (!physics_.model) throw std::runtime_error(error);
  imu_noise_ = ResolveImuNoise(setup_.imu);
  if (setup_.lidar_enabled || setup_.gnss_enabled) scene_ = std::make_unique<EmbreeScene>(world_);
  if (setup_.lidar_enabled) {
    Rng calibration =
        Rng::Derive(setup_.seed, static_cast<std::uint64_t>(SimStream::kLidarCalibration));
    lidar_ = std::make_unique<LidarModel>(setup_.lidar, &calibration);
  }
  T_body_lidar_true_ = TrueBodyLidar(setup_);
  if (setup_.gnss_enabled) {
    Rng sky = Rng::Derive(setup_.seed, static_cast<std::uint64_t>(SimStream::kSky));
    gnss_ = std::make_unique<GnssModel>(setup_.gnss, world_.origin, &sky);
  }
  const WindModel wind(
      setup_.wind, world_.trees, setup_.duration_s,
      Rng::Derive(setup_.seed, static_cast<std::uint64_t>(SimStream::kWind)).NextU64());
  if (!wind.calm() && !world_.trees.empty()) wind_ = std::make_unique<WindModel>(wind);
}

SimState MakeSimState(const SimModel& model) {
  const std::uint64_t seed = model.setup().seed;
  SimState s;
  s.data = MakePhysicsData(model.physics());
  // Settle the robot onto the terrain before t = 0 (it is placed just above it), so the stream
  // starts at rest: no touch-down jolt in the IMU's calibration window.
  const double zero[4] = {0.0, 0.0, 0.0, 0.0};
  while (s.data->time < kSettle_s) StepPhysics(model.physics(), zero, s.data.get());
  s.data->time = 0.0;
  s.imu_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kImu));
  s.lidar_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kLidar));
  s.gnss_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kGnss));
  s.imu_clock_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kImuClock));
  s.lidar_clock_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kLidarClock));
  s.imu = InitImuState(model.imu_noise(), &s.imu_rng);
  Rng imu_calibration = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kImuCalibration));
  DrawImuMisalignment(model.imu_noise(), &imu_calibration, &s.imu);
  s.gnss.event_rng = Rng::Derive(seed, static_cast<std::uint64_t>(SimStream::kGnssEvents));
  if (model.wind() != nullptr) s.wind = MakeWindState(*model.wind());
  if ((model.setup().tree_tilt_rad || model.wind() != nullptr) && model.scene() != nullptr) {
    s.moving_scene = std::make_unique<EmbreeScene>(model.world(), true);
  }
  return s;
}

Eigen::Isometry3d InterpolateBodyPose(const SimState& s, double t_s) {
  if (s.history.empty()) return BodyPose(s.data.get());
  if (s.history.size() == 1) return s.history.front().T_world_body;
  const std::size_t i = Bracket(s.history, t_s);
  const PhysicsSnapshot& a = s.history[i];
  const PhysicsSnapshot& b = s.history[i + 1];
  return Interpolate(a, b, Weight(a, b, t_s));
}

namespace {

// A GNSS epoch measured at t: the fix and its truth, returned now or, with gnss.latency_s, held
// until published.
std::optional<Message> GnssEvent(const SimModel& model, SimState* s, double t, Message msg) {
  const SimSetup& setup = model.setup();
  const Eigen::Isometry3d& T_body_antenna = setup.extrinsics.T_body_antenna;
  const Eigen::Vector3d antenna = InterpolateBodyPose(*s, t) * T_body_antenna.translation();
  if (s->moving_scene) s->moving_scene->PoseTrees(TreeTilt(model, s, t), t, t);
  const EmbreeScene& scene = s->moving_scene ? *s->moving_scene : *model.scene();
  const GnssEpoch epoch =
      SimulateGnssEpoch(*model.gnss(), scene, t, antenna, &s->gnss, &s->gnss_rng);
  s->last_gnss_status = epoch.true_state;
  s->last_clear_sats = epoch.clear_sats;
  GnssTruth truth;
  truth.t_s = t;
  truth.antenna_world_m = antenna;
  truth.state = epoch.true_state;
  truth.clear_sats = epoch.clear_sats;
  truth.above_mask_sats = epoch.above_mask_sats;
  truth.pdop_clear = epoch.pdop_clear;
  truth.error_enu_m = epoch.error_enu_m;
  truth.false_fix = epoch.false_fix;
  truth.false_fix_offset_enu_m = epoch.false_fix_offset_enu_m;
  truth.nlos_sats = epoch.nlos_sats;
  truth.nlos_error_enu_m = epoch.nlos_error_enu_m;
  // Published latency_s after the measurement, stamped at reception or measurement.
  const double published_s = t + setup.gnss.latency_s;
  truth.fix_stamp_s = setup.gnss.latency_stamp == GnssStamp::kReception ? published_s : t;
  truth.published_s = published_s;
  fusion::GnssFix fix = epoch.fix;
  fix.t_s = truth.fix_stamp_s;
  msg.data = feed::SensorMessage(fix);
  Message truth_msg;
  truth_msg.data = truth;
  ++s->gnss_k;
  if (setup.gnss.latency_s > 0.0) {
    msg.t_s = truth_msg.t_s = published_s;
    s->delayed_gnss.emplace_back(std::move(msg), std::move(truth_msg));
    return Next(model, s);
  }
  truth_msg.t_s = t;
  s->pending.push_back(std::move(truth_msg));
  return msg;
}

// LiDAR sweep k, published at t (its end).
Message SweepEvent(const SimModel& model, SimState* s, Message msg) {
  const SimSetup& setup = model.setup();
  // Sweep k spans [k, k + 1) / rate; physics is already simulated up to its end.
  const double t_start = static_cast<double>(s->sweep_k) / setup.lidar.rate_hz;
  // The LiDAR's true mount (the core is told setup.extrinsics.T_body_lidar).
  const Eigen::Isometry3d T_body_lidar = model.T_body_lidar_true();
  const SimState& cs = *s;
  const LidarPoseFn pose_at = [&cs, &T_body_lidar](double tq) {
    return InterpolateBodyPose(cs, tq) * T_body_lidar;
  };
  if (s->moving_scene) {
    const double t_end = t_start + 1.0 / setup.lidar.rate_hz;
    s->moving_scene->PoseTrees(TreeTilt(model, s, t_end), t_start, t_end);
  }
  const EmbreeScene& scene = s->moving_scene ? *s->moving_scene : *model.scene();
  fusion::PointCloud cloud = SimulateSweep(*model.lidar(), scene, pose_at, t_start, &s->lidar_rng);
  // Fired from t_start on, stamped by the LiDAR's clock.
  cloud.t_start_s +=
      ClockError(setup.lidar.clock_offset_s, setup.lidar.clock_jitter_s, &s->lidar_clock_rng);
  msg.data = feed::SensorMessage(std::move(cloud));
  ++s->sweep_k;
  return msg;
}

}  // namespace

std::optional<Message> Next(const SimModel& model, SimState* s) {
  if (!s->pending.empty()) {
    Message m = std::move(s->pending.front());
    s->pending.pop_front();
    return m;
  }
  const SimSetup& setup = model.setup();
  // The earliest event (fixed order on ties).
  int event = kImuEvent;
  double t = EventTime(model, *s, kImuEvent);
  for (int e = 1; e < kNumEvents; ++e) {
    const double te = EventTime(model, *s, e);
    if (te < t) {
      t = te;
      event = e;
    }
  }
  if (t > setup.duration_s + 1e-9) return std::nullopt;

  SimulateUntil(model, s, t);
  // Keep a bit more than one sweep of history for the LiDAR's column poses.
  const double keep_s = (model.lidar() ? model.lidar()->sweep_period_s() : 0.0) + 0.05;
  while (s->history.size() > 2 && s->history[1].t_s < t - keep_s) s->history.pop_front();

  const Eigen::Isometry3d& T_body_antenna = setup.extrinsics.T_body_antenna;
  Message msg;
  msg.t_s = t;
  switch (event) {
    case kImuEvent: {
      // The increments over the sample interval ending at t (MeanOverInterval).
      const double period_s = 1.0 / setup.imu.rate_hz;
      const double step_s = model.physics().model->opt.timestep;
      const Eigen::Vector3d accel =
          MeanOverInterval(s->history, step_s, t - period_s, t, &PhysicsSnapshot::accel_imu_mps2);
      const Eigen::Vector3d gyro =
          MeanOverInterval(s->history, step_s, t - period_s, t, &PhysicsSnapshot::gyro_imu_radps);
      fusion::ImuSample sample =
          SampleImu(model.imu_noise(), t, period_s, accel, gyro, &s->imu, &s->imu_rng);
      // Measured at t, stamped by the IMU's clock.
      sample.t_s +=
          ClockError(setup.imu.clock_offset_s, setup.imu.clock_jitter_s, &s->imu_clock_rng);
      msg.data = feed::SensorMessage(sample);
      ++s->imu_k;
      return msg;
    }
    case kTruthEvent: {
      const std::size_t i = Bracket(s->history, t);
      const PhysicsSnapshot& a = s->history[i];
      const PhysicsSnapshot& b = s->history[std::min(i + 1, s->history.size() - 1)];
      const double w = Weight(a, b, t);
      TruthSample truth;
      truth.t_s = t;
      truth.T_world_body = Interpolate(a, b, w);
      truth.v_world_body_mps = (1.0 - w) * a.v_world_body_mps + w * b.v_world_body_mps;
      truth.omega_body_radps = (1.0 - w) * a.omega_body_radps + w * b.omega_body_radps;
      truth.antenna_world_m = truth.T_world_body * T_body_antenna.translation();
      truth.gnss_status = s->last_gnss_status;
      truth.clear_sats = s->last_clear_sats;
      msg.data = truth;
      ++s->truth_k;
      return msg;
    }
    case kGnssEvent:
      return GnssEvent(model, s, t, std::move(msg));
    case kGnssPublishEvent: {
      msg = std::move(s->delayed_gnss.front().first);
      s->pending.push_back(std::move(s->delayed_gnss.front().second));
      s->delayed_gnss.pop_front();
      return msg;
    }
    default:
      return SweepEvent(model, s, std::move(msg));
  }
}

}  // namespace sim
