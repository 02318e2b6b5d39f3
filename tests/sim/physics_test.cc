// Tests the MuJoCo robot model and the route controller (sim/mjcf, sim/physics, sim/controller):
// the generated model loads, the robot rests on the terrain, follows the lane centre lines,
// completes a small serpentine with its headland U-turn and never tips or sinks.
#include "sim/physics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <utility>

#include "common/units.h"
#include "fusion/extrinsics.h"
#include "sim/controller.h"
#include "sim/mjcf.h"
#include "worlds/generate.h"

using glio::units::kPi;

namespace sim {
namespace {

worlds::World SmallWorldAt(double speed_mps) {
  worlds::WorldConfig config;
  config.rows = 3;
  config.row_length_m = 12.0;
  config.headland_m = 5.0;
  worlds::RouteConfig route;
  route.speed_mps = speed_mps;
  return worlds::GenerateWorld(config, route, 7);
}

struct DriveResult {
  double max_tilt_rad = 0.0;
  double max_sink_m = 0.0;  // deepest the body got below its rest height over terrain
  double max_rise_m = 0.0;
  double max_row_cte_m = 0.0;  // cross-track error on straight rows
  bool finished = false;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  double final_speed_mps = 0.0;
};

DriveResult Drive(const worlds::World& world, const RobotConfig& robot, double duration_s) {
  const fusion::Extrinsics extrinsics;
  std::string error;
  PhysicsModel physics = BuildPhysicsModel(world, robot, extrinsics, &error);
  EXPECT_TRUE(physics.model) << error;
  DriveResult run;
  if (!physics.model) return run;
  MjDataPtr d = MakePhysicsData(physics);
  const RobotGeometry g = ComputeRobotGeometry(robot, extrinsics);
  ControllerState ctl;
  const double dt = physics.model->opt.timestep;
  while (d->time < duration_s) {
    const Eigen::Isometry3d T = BodyPose(d.get());
    const WheelCommand cmd = StepController(robot, world.route, d->time, dt, T,
                                            (T.linear() * BodyAngularRate(d.get())).z(), &ctl);
    StepPhysics(physics, cmd.radps, d.get());
    if (d->time < 1.0) continue;  // settling onto the terrain
    const Eigen::Vector3d z_body = T.linear().col(2);
    run.max_tilt_rad = std::max(run.max_tilt_rad, std::acos(std::clamp(z_body.z(), -1.0, 1.0)));
    // Height of the body origin above the terrain under it, against the rest height.
    const Eigen::Vector3d p = T.translation();
    const double h = (p.z() - world.terrain.HeightAt(p.x(), p.y())) / z_body.z();
    run.max_sink_m = std::max(run.max_sink_m, g.ground_below_body_m - h);
    run.max_rise_m = std::max(run.max_rise_m, h - g.ground_below_body_m);
    // Straight rows: route points in a lane, away from the row ends where the U-turn begins.
    const auto& rp = world.route.points[ctl.route_index];
    const double x = rp.xy_m.x();
    if (rp.lane >= 0 && d->time > robot.standstill_s + 2.0 && x > 2.5 &&
        x < world.config.row_length_m - 0.5) {
      run.max_row_cte_m =
          std::max(run.max_row_cte_m,
                   std::abs(CrossTrackError(world.route, p.head<2>(), ctl.route_index, 8)));
    }
  }
  run.finished = ctl.finished;
  run.final_position = BodyPose(d.get()).translation();
  run.final_speed_mps = Eigen::Vector3d(d->qvel[0], d->qvel[1], d->qvel[2]).norm();
  return run;
}

TEST(PhysicsTest, ModelLoadsWithSensorsAndRestsOnTerrain) {
  const worlds::World world = SmallWorldAt(1.0);
  const RobotConfig robot;
  const fusion::Extrinsics extrinsics;
  std::string error;
  PhysicsModel physics = BuildPhysicsModel(world, robot, extrinsics, &error);
  ASSERT_TRUE(physics.model) << error;
  EXPECT_GE(physics.imu_site, 0);
  EXPECT_LE(physics.model->opt.timestep, 0.002);
  // Robot mass as configured; one capsule per trunk plus terrain and robot geoms.
  double mass = 0.0;
  for (int b = 0; b < physics.model->nbody; ++b) {
    if (physics.model->body_rootid[b] == physics.base_body) mass += physics.model->body_mass[b];
  }
  EXPECT_NEAR(mass, robot.mass_kg, 0.1);
  EXPECT_GE(physics.model->ngeom, static_cast<int>(world.trees.size()) + 1);
  // The heightfield reproduces the world's terrain heights.
  MjDataPtr d = MakePhysicsData(physics);
  const mjModel* m = physics.model.get();
  const int hf = 0;
  const int nc = m->hfield_ncol[hf];
  const double zmin = world.terrain.MinHeight();
  for (int k = 0; k < 50; ++k) {
    const int r = (k * 37) % m->hfield_nrow[hf];
    const int c = (k * 91) % nc;
    const double z =
        zmin + m->hfield_size[4 * hf + 2] * m->hfield_data[m->hfield_adr[hf] + r * nc + c];
    EXPECT_NEAR(z, world.terrain.z_m[static_cast<std::size_t>(r * world.terrain.nx + c)], 1e-4)
        << "sample " << k;
  }
  // Standing still: once settled (the body leans with the terrain), it neither sinks nor drifts.
  const double zero[4] = {0, 0, 0, 0};
  while (d->time < 0.5) StepPhysics(physics, zero, d.get());
  const Eigen::Vector3d p0 = BodyPose(d.get()).translation();
  while (d->time < 2.0) StepPhysics(physics, zero, d.get());
  const Eigen::Vector3d p1 = BodyPose(d.get()).translation();
  EXPECT_LT((p1 - p0).head<2>().norm(), 0.01);
  EXPECT_NEAR(p1.z(), p0.z(), 0.02);
}

TEST(PhysicsTest, FollowsRowsAndCompletesSerpentineWithoutTipping) {
  const worlds::World world = SmallWorldAt(1.5);
  RobotConfig robot;
  robot.standstill_s = 1.0;
  const DriveResult run = Drive(world, robot, 40.0);
  EXPECT_TRUE(run.finished);
  EXPECT_LT(run.max_row_cte_m, 0.2);
  EXPECT_LT(run.max_tilt_rad, 10.0 * kPi / 180.0);
  EXPECT_LT(run.max_sink_m, 0.03);
  EXPECT_LT(run.max_rise_m, 0.05);
  // Stopped at the route end.
  EXPECT_LT((run.final_position.head<2>() - world.route.points.back().xy_m).norm(), 0.3);
  EXPECT_LT(run.final_speed_mps, 0.02);
}

TEST(PhysicsTest, WrittenMjcfLoadsFromDiskLikeInMemory) {
  const worlds::World world = SmallWorldAt(1.0);
  const RobotConfig robot;
  const fusion::Extrinsics extrinsics;
  const std::string xml = std::string(GLIO_BINARY_DIR) + "/physics_test_world.xml";
  std::string error;
  ASSERT_TRUE(WriteMjcf(world, robot, extrinsics, xml, &error)) << error;
  char err[1000] = "";
  MjModelPtr disk(mj_loadXML(xml.c_str(), nullptr, err, sizeof(err)));
  ASSERT_TRUE(disk) << err;
  PhysicsModel memory = BuildPhysicsModel(world, robot, extrinsics, &error);
  ASSERT_TRUE(memory.model) << error;
  EXPECT_EQ(disk->ngeom, memory.model->ngeom);
  EXPECT_EQ(disk->nhfielddata, memory.model->nhfielddata);
  for (int i = 0; i < disk->nhfielddata; i += 97) {
    ASSERT_EQ(disk->hfield_data[i], memory.model->hfield_data[i]) << "sample " << i;
  }
  std::remove(xml.c_str());
  std::remove((std::string(GLIO_BINARY_DIR) + "/physics_test_world_terrain.bin").c_str());
}

// Over the standstill (0.5 to 2.9 s) with the parking brake on or off: the chassis' horizontal
// travel (m) and the angle it turned by (rad), about any axis: its tilt is the level the core's
// static IMU calibration takes, its yaw rate the gyro bias.
std::pair<double, double> Standstill(bool braked) {
  const worlds::World world = SmallWorldAt(1.0);
  RobotConfig robot;
  robot.standstill_s = 3.0;
  const fusion::Extrinsics extrinsics;
  std::string error;
  PhysicsModel physics = BuildPhysicsModel(world, robot, extrinsics, &error);
  EXPECT_TRUE(physics.model) << error;
  if (!physics.model) return {1.0, 1.0};
  MjDataPtr d = MakePhysicsData(physics);
  // Settled onto the terrain first, as the simulator does before its streams start.
  const double zero[4] = {0.0, 0.0, 0.0, 0.0};
  while (d->time < 1.0) StepPhysics(physics, zero, d.get());
  d->time = 0.0;
  ControllerState ctl;
  ParkingBrake brake;
  Eigen::Isometry3d T0 = BodyPose(d.get());
  while (d->time < 2.9) {
    if (std::abs(d->time - 0.5) < 1e-6) T0 = BodyPose(d.get());
    const WheelCommand cmd =
        StepController(robot, world.route, d->time, 0.002, BodyPose(d.get()), 0.0, &ctl);
    for (double w : cmd.radps) EXPECT_EQ(w, 0.0);
    StepPhysics(physics, cmd.radps, d.get(), &brake, braked && d->time < robot.standstill_s);
  }
  const Eigen::Isometry3d T1 = BodyPose(d.get());
  return {(T1.translation() - T0.translation()).head<2>().norm(),
          Eigen::AngleAxisd(T0.linear().transpose() * T1.linear()).angle()};
}

TEST(PhysicsTest, StandsStillDuringStandstill) {
  // The parking brake and the tyres' grip hold the robot: it turns, in yaw or in tilt, by less
  // than an MTi-630's in-run bias stability (8 deg/h) over the 2.4 s, so the core's static
  // calibration sees the gyro's bias and the level it stands at, not motion. Soft contacts that
  // creep (no noslip post-solver) tilt it by 0.41 mrad here, four times the bound; braked it
  // turns by 0.045 mrad.
  const auto [travel, turn] = Standstill(true);
  EXPECT_LT(travel, 1e-4);
  EXPECT_LT(turn, 8.0 / 3600.0 * 2.4 * glio::units::kDegToRad);
  // Without the brake the soft contacts and the velocity servos let it creep on this uneven ground
  // (here 0.95 mm and 0.90 mrad, 78 deg/h), ten times more and more.
  const auto [travel_free, turn_free] = Standstill(false);
  EXPECT_GT(turn_free, 10.0 * turn);
  EXPECT_GT(travel_free, 10.0 * travel);
}

}  // namespace
}  // namespace sim
