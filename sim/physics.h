// MuJoCo physics of the robot in a world: the compiled model (constant) and its data (state).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "fusion/extrinsics.h"
#include "sim/robot_config.h"
#include "worlds/world.h"

namespace sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// The compiled MuJoCo model plus the ids the simulator needs. Built once per world.
struct PhysicsModel {
  MjModelPtr model;
  // The same model with MuJoCo's noslip post-solver, stepped while the parking brake holds the
  // robot (ParkingBrake). BuildPhysicsModel makes both or neither.
  MjModelPtr parked;
  int base_body = -1;
  int imu_site = -1;
  int accel_adr = -1;  // sensordata address of the accelerometer (3 values, IMU frame)
  int gyro_adr = -1;   // sensordata address of the gyro (3 values, IMU frame)
  int actuator[4] = {-1, -1, -1, -1};  // front left, rear left, front right, rear right
};

// Compiles BuildMjcf(world, robot, extrinsics) from memory (MJCF and heightfield through a
// MuJoCo VFS). Returns an empty model and fills `error` if MuJoCo rejects it.
PhysicsModel BuildPhysicsModel(const worlds::World& world,
                               const RobotConfig& robot,
                               const fusion::Extrinsics& extrinsics,
                               std::string* error);

// Physics state: mjData at the initial pose (mj_forward done), wheels at rest.
MjDataPtr MakePhysicsData(const PhysicsModel& physics);

// Kinematic and sensor state of one physics step, all at time t_s (MuJoCo computes sensors and
// kinematics of the state at the start of mj_step; this is that state).
struct PhysicsSnapshot {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  // orchard frame
  Eigen::Vector3d v_world_body_mps = Eigen::Vector3d::Zero();      // body origin velocity
  Eigen::Vector3d omega_body_radps = Eigen::Vector3d::Zero();      // in body axes
  Eigen::Vector3d accel_imu_mps2 = Eigen::Vector3d::Zero();        // specific force, IMU frame
  Eigen::Vector3d gyro_imu_radps = Eigen::Vector3d::Zero();        // IMU frame
};

// The parking brake of the standstill. A braked vehicle on soil does not move: the tyres'
// static friction (traction coefficients 0.5-1 on soil and grass, ASABE D497) holds it on any
// slope of an orchard floor (under 10 %, tan < 0.1). MuJoCo's soft contacts and the wheels'
// velocity servos do not: left to them, the standing robot crept at 0.2-2.8 mm/s and turned at
// up to 90 deg/h (ten times an MTi-630's in-run bias stability, 8 deg/h), which the core's static
// IMU calibration took for gyro bias. Modelled as that friction: a stiff critically damped
// spring (5 Hz, of the robot's mass and yaw inertia) holds the chassis' horizontal position and
// yaw where the brake engaged; its steady lean under a 10 % slope is about 1 mm. Its roll and
// pitch stay the tyres' on the ground, and a tyre in static friction does not slip; MuJoCo's soft
// friction constraints let the contacts creep inside the friction cone, which tilted the braked
// robot at 0.2-0.6 mrad/s (standard, seed 8: 0.8 mrad in roll and 1.2 in pitch over the 3 s
// static IMU calibration, which took that for the level and the gyro's bias). While the brake is
// on the step therefore runs PhysicsModel::parked, with MuJoCo's noslip post-solver (MuJoCo XML
// reference, option/noslip_iterations: it suppresses "slip/drift in friction dimensions
// resulting from the soft-constraint model"): 0.02 mrad/s. Rolling keeps the soft friction,
// whose slip under load stands for the rolling tyre's; with the post-solver on while driving
// too, the route controller weaved by +-1.5 deg on the field preset's rough ground (+-0.5 deg
// without), a change of the vehicle's dynamics the controller is not tuned to.
struct ParkingBrake {
  bool engaged = false;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double mass_kg = 0.0;
  double yaw_inertia_kgm2 = 0.0;
};

// Sets the four wheel speed commands (rad/s, order of PhysicsModel::actuator), advances one
// timestep and returns the state at the step's start time. `brake` (may be null): on while
// `brake_on`, engaging at the pose of its first step.
PhysicsSnapshot StepPhysics(const PhysicsModel& physics,
                            const double wheel_radps[4],
                            mjData* d,
                            ParkingBrake* brake = nullptr,
                            bool brake_on = false);

// Current body pose and body-frame angular rate of mjData (from qpos/qvel, no forward call).
Eigen::Isometry3d BodyPose(const mjData* d);
Eigen::Vector3d BodyAngularRate(const mjData* d);

}  // namespace sim
