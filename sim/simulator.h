// The sensor simulator: a constant SimModel (compiled MuJoCo model, Embree scene, sensor models,
// configs, world) and a mutable SimState (mjData, RNG streams, schedulers, pose history), like
// MuJoCo's mjModel/mjData. Next() yields the sensor messages and the ground truth one at a time
// in time order, without look-ahead for the consumer: a message is returned at the time a real
// driver would publish it (a LiDAR sweep when its last column has been fired).
//
//   sim::SimModel model(world, setup);
//   sim::SimState state = sim::MakeSimState(model);
//   while (auto msg = sim::Next(model, &state)) { ... sim::Get<fusion::ImuSample>(*msg) }
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <variant>

#include "feed/sensor_message.h"
#include "fusion/extrinsics.h"
#include "fusion/types.h"
#include "sim/controller.h"
#include "sim/embree_scene.h"
#include "sim/gnss.h"
#include "sim/imu_model.h"
#include "sim/lidar.h"
#include "sim/physics.h"
#include "sim/sim_config.h"
#include "sim/wind.h"
#include "worlds/world.h"

namespace sim {

// Everything the simulator is configured with. extrinsics are the nominal ones (what the fusion
// core is told); the simulator mounts the LiDAR at TrueBodyLidar(setup), which differs from them
// by lidar.extrinsic_error.
struct SimSetup {
  RobotConfig robot;
  LidarConfig lidar;
  ImuConfig imu;
  GnssConfig gnss;
  WindConfig wind;
  fusion::Extrinsics extrinsics;
  double duration_s = 30.0;
  std::uint64_t seed = 1;  // sensor noise and the GNSS constellation
  bool lidar_enabled = true;
  bool gnss_enabled = true;
  // Sway of each tree about its trunk foot (EmbreeScene::PoseTrees); empty: calm, static scene.
  TreeTiltFn tree_tilt_rad;
};

// Ground truth of the robot at one instant (orchard frame).
struct TruthSample {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world_body_mps = Eigen::Vector3d::Zero();  // body origin velocity, world axes
  Eigen::Vector3d omega_body_radps = Eigen::Vector3d::Zero();  // angular rate, body axes
  Eigen::Vector3d antenna_world_m = Eigen::Vector3d::Zero();
  fusion::GnssStatus gnss_status = fusion::GnssStatus::kNone;  // receiver state, last epoch
  int clear_sats = 0;                                          // at the last epoch
};

// Ground truth of one GNSS epoch, at its measurement time t_s on the true clock (follows its
// fusion::GnssFix, both published gnss.latency_s later).
struct GnssTruth {
  double t_s = 0.0;
  Eigen::Vector3d antenna_world_m = Eigen::Vector3d::Zero();
  fusion::GnssStatus state = fusion::GnssStatus::kNone;
  int clear_sats = 0;
  int above_mask_sats = 0;
  double pdop_clear = 0.0;
  Eigen::Vector3d error_enu_m = Eigen::Vector3d::Zero();  // reported minus true (0 if none)
  bool false_fix = false;                                 // reported `fixed` on a wrong integer set
  Eigen::Vector3d false_fix_offset_enu_m = Eigen::Vector3d::Zero();  // part of error_enu_m
  int nlos_sats = 0;                                                 // tracked via a reflector
  Eigen::Vector3d nlos_error_enu_m = Eigen::Vector3d::Zero();        // part of error_enu_m
  double fix_stamp_s = 0.0;  // the stamp of its fusion::GnssFix (gnss.latency_stamp)
  double published_s = 0.0;  // when the fix was published: t_s + gnss.latency_s
};

// One message, published at t_s on the true clock. For a PointCloud t_s is the sweep end (its
// points carry times from PointCloud::t_start_s); the driver stamp is
// LidarModel::DriverStamp(t_start_s). The stamps inside the messages are the sensors' own clocks:
// ImuSample::t_s and PointCloud::t_start_s are shifted by imu/lidar.clock_offset_s + jitter, a
// GnssFix is stamped at its reception or measurement time (gnss.latency_stamp). Truth samples are
// on the true clock.
// The sensor data are the stream the fusion core is fed (feed::SensorMessage); the truth is the
// simulator's side channel beside it, in the same time order.
struct Message {
  double t_s = 0.0;
  std::variant<feed::SensorMessage, GnssTruth, TruthSample> data;
};

// The sensor message, or null for a truth message.
inline const feed::SensorMessage* Sensor(const Message& message) {
  return std::get_if<feed::SensorMessage>(&message.data);
}
inline feed::SensorMessage* Sensor(Message* message) {
  return std::get_if<feed::SensorMessage>(&message->data);
}

// The payload of `message` if it is a T (a sensor type of feed::SensorMessage, GnssTruth or
// TruthSample), else null.
template <typename T>
const T* Get(const Message& message) {
  if constexpr (std::is_same_v<T, GnssTruth> || std::is_same_v<T, TruthSample>) {
    return std::get_if<T>(&message.data);
  } else {
    const feed::SensorMessage* sensor = Sensor(message);
    return sensor != nullptr ? std::get_if<T>(sensor) : nullptr;
  }
}
template <typename T>
T* Get(Message* message) {
  return const_cast<T*>(Get<T>(*static_cast<const Message*>(message)));
}

class SimModel {
 public:
  // Compiles the MuJoCo model and builds the Embree scene and sensor models once. Throws
  // std::runtime_error if MuJoCo rejects the model; configs must pass their Validate().
  SimModel(const worlds::World& world, const SimSetup& setup);

  const worlds::World& world() const { return world_; }
  const SimSetup& setup() const { return setup_; }
  const PhysicsModel& physics() const { return physics_; }
  const ImuNoiseParams& imu_noise() const { return imu_noise_; }
  // Null when both the LiDAR and GNSS are disabled.
  const EmbreeScene* scene() const { return scene_.get(); }
  const LidarModel* lidar() const { return lidar_.get(); }
  const GnssModel* gnss() const { return gnss_.get(); }
  // Null when the wind is calm (setup.wind).
  const WindModel* wind() const { return wind_.get(); }
  // Where the LiDAR really sits on the body: TrueBodyLidar(setup).
  const Eigen::Isometry3d& T_body_lidar_true() const { return T_body_lidar_true_; }

 private:
  worlds::World world_;
  SimSetup setup_;
  PhysicsModel physics_;
  ImuNoiseParams imu_noise_;
  std::unique_ptr<EmbreeScene> scene_;
  std::unique_ptr<LidarModel> lidar_;
  std::unique_ptr<GnssModel> gnss_;
  std::unique_ptr<WindModel> wind_;
  Eigen::Isometry3d T_body_lidar_true_ = Eigen::Isometry3d::Identity();
};

// Mutable state of one simulated run.
struct SimState {
  MjDataPtr data;
  ControllerState controller;
  ImuState imu;
  GnssState gnss;
  Rng imu_rng, lidar_rng, gnss_rng;
  Rng imu_clock_rng, lidar_clock_rng;  // the stamp jitter of the IMU and LiDAR clocks
  // Next event of each stream, as sample counters (time = counter / rate).
  std::int64_t imu_k = 0, truth_k = 0, gnss_k = 0, sweep_k = 0;
  fusion::GnssStatus last_gnss_status = fusion::GnssStatus::kNone;
  int last_clear_sats = 0;
  std::deque<PhysicsSnapshot> history;  // the last ~1.2 sweep periods of physics steps
  std::deque<Message> pending;          // messages of one event not yet returned
  // GNSS fixes (each followed by its truth) measured but not yet published (gnss.latency_s),
  // in publication order; Message::t_s is the publication time.
  std::deque<std::pair<Message, Message>> delayed_gnss;
  // Moving trees (setup.tree_tilt_rad set): this run's own scene, re-posed per sweep and epoch.
  std::unique_ptr<EmbreeScene> moving_scene;
  WindState wind;      // tree sway (SimModel::wind())
  ParkingBrake brake;  // on during robot.standstill_s (sim/physics.h)
};

// Random stream ids derived from the seed (worlds::Rng::Derive): one per sensor.
enum class SimStream : std::uint64_t {
  kImu = 101,
  kLidar = 102,
  kGnss = 103,
  kSky = 104,
  kLidarCalibration = 105,  // per-beam intrinsic errors, drawn once
  kImuCalibration = 106,    // axis misalignment, drawn once
  kImuClock = 107,          // IMU stamp jitter
  kGnssEvents = 108,        // wrong integer fixes
  kLidarClock = 109,        // LiDAR stamp jitter
  kWind = 110,              // gust field
};

// The LiDAR's true mount: setup.extrinsics.T_body_lidar * T_error, with T_error from
// setup.lidar.extrinsic_error (R = Rz(yaw) Ry(pitch) Rx(roll), then the translation, in the
// nominal LiDAR frame).
Eigen::Isometry3d TrueBodyLidar(const SimSetup& setup);

SimState MakeSimState(const SimModel& model);

// The next message in time order, or nullopt after duration_s.
std::optional<Message> Next(const SimModel& model, SimState* state);

// Body pose interpolated between physics steps (translation linear, rotation slerp); clamps to
// the history held in the state.
Eigen::Isometry3d InterpolateBodyPose(const SimState& state, double t_s);

}  // namespace sim
