// Builds the MuJoCo model from memory and steps it, reading back truth and IMU sensor values.
#include "sim/physics.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "common/heading.h"
#include "common/units.h"
#include "sim/mjcf.h"

namespace sim {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

bool AddVfsFile(mjVFS* vfs, const std::string& name, const char* data, std::size_t size) {
  if (mj_makeEmptyFileVFS(vfs, name.c_str(), static_cast<int>(size)) != 0) return false;
  const int id = mj_findFileVFS(vfs, name.c_str());
  if (id < 0) return false;
  std::memcpy(vfs->filedata[id], data, size);
  return true;
}

}  // namespace

PhysicsModel BuildPhysicsModel(const worlds::World& world,
                               const RobotConfig& robot,
                               const fusion::Extrinsics& extrinsics,
                               std::string* error) {
  PhysicsModel p;
  // mjVFS is about 2 MB: on the heap.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string xml = BuildMjcf(world, robot, extrinsics, "terrain.bin");
  const std::vector<char> hfield = HeightfieldFileBytes(world.terrain);
  if (!AddVfsFile(vfs.get(), "world.xml", xml.data(), xml.size()) ||
      !AddVfsFile(vfs.get(), "terrain.bin", hfield.data(), hfield.size())) {
    *error = "MuJoCo VFS: cannot hold the model files";
    return p;
  }
  char err[1000] = "";
  p.model.reset(mj_loadXML("world.xml", vfs.get(), err, sizeof(err)));
  if (!p.model) {
    *error = std::string("MuJoCo rejected the generated model: ") + err;
    return p;
  }
  mjModel* m = p.model.get();
  p.base_body = mj_name2id(m, mjOBJ_BODY, kBaseBody);
  p.imu_site = mj_name2id(m, mjOBJ_SITE, kImuSite);
  p.accel_adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, kAccelSensor)];
  p.gyro_adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, kGyroSensor)];
  for (int i = 0; i < 4; ++i) p.actuator[i] = mj_name2id(m, mjOBJ_ACTUATOR, kWheelActuators[i]);
  // The post-solver converges within its tolerance in under 4 iterations here.
  p.parked.reset(mj_copyModel(nullptr, m));
  if (!p.parked) {
    *error = "MuJoCo cannot copy the model";
    p.model.reset();
    return p;
  }
  p.parked->opt.noslip_iterations = 10;
  return p;
}

MjDataPtr MakePhysicsData(const PhysicsModel& physics) {
  MjDataPtr d(mj_makeData(physics.model.get()));
  mj_forward(physics.model.get(), d.get());
  return d;
}

Eigen::Isometry3d BodyPose(const mjData* d) {
  // The free joint is the first joint: qpos = (x, y, z, qw, qx, qy, qz).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]);
  T.linear() = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6])
                   .normalized()
                   .toRotationMatrix();
  return T;
}

Eigen::Vector3d BodyAngularRate(const mjData* d) {
  // Free joint qvel: linear velocity in world axes, angular velocity in body axes.
  return Eigen::Vector3d(d->qvel[3], d->qvel[4], d->qvel[5]);
}

namespace {

// The brake's generalised forces on the free joint (qfrc_applied: world-axes force, body-axes
// torque), or none when it is off.
void ApplyParkingBrake(const PhysicsModel& physics, mjData* d, ParkingBrake* brake, bool on) {
  if (!on) {
    if (brake->engaged) {
      for (int i = 0; i < 6; ++i) d->qfrc_applied[i] = 0.0;
      brake->engaged = false;
    }
    return;
  }
  const mjModel* m = physics.model.get();
  const Eigen::Isometry3d T = BodyPose(d);
  if (!brake->engaged) {
    brake->engaged = true;
    brake->xy = T.translation().head<2>();
    brake->yaw_rad = glio::HeadingRad(T.linear());
    brake->mass_kg = m->body_subtreemass[physics.base_body];
    // The yaw inertia of the whole robot about its vertical: the free joint's rotational block
    // of the joint-space inertia (qM, filled by the last mj_forward), turned into W's axes.
    std::vector<mjtNum> M(static_cast<std::size_t>(m->nv) * m->nv);
    mj_fullM(m, M.data(), d->qM);
    Eigen::Matrix3d I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = M[static_cast<std::size_t>(3 + r) * m->nv + 3 + c];
    brake->yaw_inertia_kgm2 = (T.linear() * I * T.linear().transpose())(2, 2);
  }
  constexpr double kOmega = 2.0 * glio::units::kPi * 5.0;  // 5 Hz
  const Eigen::Vector2d v(d->qvel[0], d->qvel[1]);
  const Eigen::Vector2d f =
      brake->mass_kg *
      (kOmega * kOmega * (brake->xy - T.translation().head<2>()) - 2.0 * kOmega * v);
  const double yaw_rate = (T.linear() * BodyAngularRate(d)).z();
  const double yaw_error =
      std::remainder(brake->yaw_rad - glio::HeadingRad(T.linear()), 2.0 * glio::units::kPi);
  const double tz =
      brake->yaw_inertia_kgm2 * (kOmega * kOmega * yaw_error - 2.0 * kOmega * yaw_rate);
  const Eigen::Vector3d torque_body = T.linear().transpose() * Eigen::Vector3d(0.0, 0.0, tz);
  d->qfrc_applied[0] = f.x();
  d->qfrc_applied[1] = f.y();
  d->qfrc_applied[2] = 0.0;
  for (int i = 0; i < 3; ++i) d->qfrc_applied[3 + i] = torque_body[i];
}

}  // namespace

PhysicsSnapshot StepPhysics(const PhysicsModel& physics,
                            const double wheel_radps[4],
                            mjData* d,
                            ParkingBrake* brake,
                            bool brake_on) {
  const mjModel* m = physics.model.get();
  for (int i = 0; i < 4; ++i) d->ctrl[physics.actuator[i]] = wheel_radps[i];
  const bool braked = brake != nullptr && brake_on;
  if (brake != nullptr) ApplyParkingBrake(physics, d, brake, brake_on);
  PhysicsSnapshot s;
  s.t_s = d->time;
  s.T_world_body = BodyPose(d);
  s.v_world_body_mps = Eigen::Vector3d(d->qvel[0], d->qvel[1], d->qvel[2]);
  s.omega_body_radps = BodyAngularRate(d);
  // Both models have the same structure, so either steps the same mjData.
  mj_step(braked ? physics.parked.get() : m, d);
  // mj_step ran mj_forward on the state above before integrating: the sensors belong to s.t_s.
  const mjtNum* a = d->sensordata + physics.accel_adr;
  const mjtNum* w = d->sensordata + physics.gyro_adr;
  s.accel_imu_mps2 = Eigen::Vector3d(a[0], a[1], a[2]);
  s.gyro_imu_radps = Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

}  // namespace sim
