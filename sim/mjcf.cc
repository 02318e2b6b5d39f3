// MJCF generation: orchard terrain and trunks as static geoms of the world body (canopies stay
// out of the MuJoCo model: they only matter to rays and rendering, and every static geom costs
// collision time each step), plus the four-wheel skid-steer robot with its sensor sites.
#include "sim/mjcf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace sim {
namespace {

constexpr double kMastMass_kg = 2.0;
constexpr double kLidarMass_kg = 1.5;
constexpr double kWheelWidth_m = 0.10;
constexpr double kImuAboveChassis_m = 0.03;  // IMU box centre above the chassis top
constexpr double kAxleBelowChassisCentre_m = 0.05;
constexpr double kTrunkChunk_m = 6.0;  // row stretch of one static trunk body

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string Num(double x) {
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

// MuJoCo quaternion order: w x y z.
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream s;
  s.precision(12);
  s << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

std::string Site(const char* name, const Eigen::Isometry3d& T_body_site, const char* rgba) {
  return std::string("      <site name=\"") + name + "\" pos=\"" + Vec(T_body_site.translation()) +
         "\" quat=\"" + Quat(T_body_site.linear()) + "\" size=\"0.02\" rgba=\"" + rgba + "\"/>\n";
}

}  // namespace

RobotGeometry ComputeRobotGeometry(const RobotConfig& robot, const fusion::Extrinsics& extrinsics) {
  RobotGeometry g;
  // The chassis is under the IMU (Table 1: the IMU sits 0.623 m below the LiDAR, see
  // fusion/extrinsics.h), narrow enough to leave room for the wheels.
  g.chassis_half_m.y() = std::min(0.28, 0.5 * robot.track_width_m - 0.5 * kWheelWidth_m - 0.01);
  g.chassis_half_m.x() = std::max(0.5, 0.5 * robot.wheelbase_m + robot.wheel_radius_m);
  const double chassis_top_z = extrinsics.T_body_imu.translation().z() - kImuAboveChassis_m;
  g.chassis_centre_body_m = {0.0, 0.0, chassis_top_z - g.chassis_half_m.z()};
  g.wheel_centre_z_body_m = g.chassis_centre_body_m.z() - kAxleBelowChassisCentre_m;
  g.ground_below_body_m = robot.wheel_radius_m - g.wheel_centre_z_body_m;
  // Centre of mass from the parts (body origin at the LiDAR, z = 0).
  const double chassis_mass = robot.mass_kg - 4.0 * g.wheel_mass_kg - kMastMass_kg - kLidarMass_kg;
  const double mast_z = 0.5 * chassis_top_z;
  const double com_z = (chassis_mass * g.chassis_centre_body_m.z() +
                        4.0 * g.wheel_mass_kg * g.wheel_centre_z_body_m + kMastMass_kg * mast_z) /
                       robot.mass_kg;
  g.com_below_body_m = -com_z;
  return g;
}

Eigen::Isometry3d InitialBodyPose(const worlds::World& world,
                                  const RobotConfig& robot,
                                  const fusion::Extrinsics& extrinsics) {
  const RobotGeometry g = ComputeRobotGeometry(robot, extrinsics);
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  const auto& pts = world.route.points;
  if (!pts.empty()) {
    start = pts.front().xy_m;
    // Heading from the first point to one about a metre ahead.
    for (const auto& p : pts) {
      if ((p.xy_m - start).norm() > 1.0) {
        yaw = std::atan2(p.xy_m.y() - start.y(), p.xy_m.x() - start.x());
        break;
      }
    }
  }
  const Eigen::Rotation2Dd R(yaw);
  // Highest terrain under the four wheels, so no wheel starts inside the ground.
  double ground_z = world.terrain.HeightAt(start.x(), start.y());
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const Eigen::Vector2d w =
          start + R * Eigen::Vector2d(0.5 * sx * robot.wheelbase_m, 0.5 * sy * robot.track_width_m);
      ground_z = std::max(ground_z, world.terrain.HeightAt(w.x(), w.y()));
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(start.x(), start.y(), ground_z + g.ground_below_body_m + 0.002);
  return T;
}

std::vector<char> HeightfieldFileBytes(const worlds::Heightfield& terrain) {
  const std::int32_t header[2] = {terrain.ny, terrain.nx};
  std::vector<char> bytes(sizeof(header) + terrain.z_m.size() * sizeof(float));
  std::memcpy(bytes.data(), header, sizeof(header));
  std::memcpy(bytes.data() + sizeof(header), terrain.z_m.data(),
              terrain.z_m.size() * sizeof(float));
  return bytes;
}

namespace {

// Wheel names: front left, rear left, front right, rear right.
const char* const kWheelNames[4] = {"fl", "rl", "fr", "rr"};

// The compiler options, the visual settings, the assets (the terrain heightfield file among
// them) and the terrain geom.
void WriteOptionsAndAssets(const worlds::World& world,
                           const RobotConfig& robot,
                           const std::string& hfield_file,
                           std::ostream& x) {
  const worlds::Heightfield& hf = world.terrain;
  const double zmin = hf.MinHeight();
  // MuJoCo needs a positive elevation range even for flat ground; its [0, 1] data then stay 0.
  const double zrange = std::max(hf.MaxHeight() - zmin, 1e-3);
  const double rx = 0.5 * (hf.nx - 1) * hf.resolution_m;
  const double ry = 0.5 * (hf.ny - 1) * hf.resolution_m;
  const double mu = robot.wheel_friction;
  x << "<mujoco model=\"glio_orchard\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    // Implicit-in-velocity integration: the stiff wheel velocity servos (kv) and joint damping
    // are integrated implicitly, so a 2 ms step stays stable and the accelerometer does not
    // jitter (semi-implicit Euler does at larger steps); RK4 costs 4 evaluations per step.
    << "  <option timestep=\"" << Num(robot.physics_dt_s)
    << "\" integrator=\"Euler\" gravity=\"0 0 -9.81\" cone=\"pyramidal\"/>\n"
    << "  <size njmax=\"1000\" nconmax=\"300\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"1920\" offheight=\"1080\" fovy=\"50\"/>\n"
    << "    <quality shadowsize=\"0\" offsamples=\"0\"/>\n"
    << "    <map znear=\"0.02\" zfar=\"60\" fogstart=\"3\" fogend=\"10\"/>\n"
    << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.45 0.45 0.45\" "
       "specular=\"0.05 0.05 0.05\"/>\n"
    << "    <rgba fog=\"0.78 0.86 0.95 1\" haze=\"0.8 0.87 0.95 1\"/>\n"
    << "  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.42 0.62 0.88\" "
       "rgb2=\"0.86 0.91 0.97\" width=\"256\" height=\"256\"/>\n"
    << "    <texture name=\"soil\" type=\"2d\" builtin=\"checker\" rgb1=\"0.44 0.50 0.27\" "
       "rgb2=\"0.40 0.47 0.25\" width=\"256\" height=\"256\"/>\n"
    << "    <material name=\"soil\" texture=\"soil\" texrepeat=\"" << Num(rx) << ' ' << Num(ry)
    << "\" specular=\"0.05\" shininess=\"0.1\"/>\n"
    << "    <material name=\"bark\" rgba=\"0.36 0.26 0.17 1\" specular=\"0.05\"/>\n"
    << "    <material name=\"chassis\" rgba=\"0.85 0.45 0.1 1\" specular=\"0.3\"/>\n"
    << "    <material name=\"tyre\" rgba=\"0.08 0.08 0.08 1\" specular=\"0.1\"/>\n"
    << "    <material name=\"sensor\" rgba=\"0.15 0.15 0.18 1\" specular=\"0.4\"/>\n"
    << "    <hfield name=\"" << kTerrainHfield << "\" file=\"" << hfield_file << "\" size=\""
    << Num(rx) << ' ' << Num(ry) << ' ' << Num(zrange) << " 0.5\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 30\" dir=\"-0.35 0.25 -1\" "
       "diffuse=\"0.65 0.63 0.58\" specular=\"0.1 0.1 0.1\" castshadow=\"false\"/>\n"
    << "    <geom name=\"terrain\" type=\"hfield\" hfield=\"" << kTerrainHfield << "\" pos=\""
    << Num(hf.x0_m + rx) << ' ' << Num(hf.y0_m + ry) << ' ' << Num(zmin)
    << "\" material=\"soil\" friction=\"" << Num(mu) << " 0.005 0.0001\"/>\n";
}

void WriteTrunks(const worlds::World& world, std::ostream& x) {
  // Trunks: static capsules from the foot along the lean axis up to the canopy bottom, grouped
  // into static bodies of one row stretch each (kTrunkChunk_m): the broadphase then prunes
  // whole stretches far from the robot instead of testing every trunk each step.
  std::map<std::pair<int, long>, std::vector<std::size_t>> chunks;
  for (std::size_t i = 0; i < world.trees.size(); ++i) {
    const worlds::Tree& t = world.trees[i];
    chunks[{t.row, std::lround(std::floor(t.base_m.x() / kTrunkChunk_m))}].push_back(i);
  }
  for (const auto& [key, members] : chunks) {
    x << "    <body name=\"trunks_" << key.first << '_' << key.second << "\">\n";
    for (std::size_t i : members) {
      const worlds::Tree& t = world.trees[i];
      const Eigen::Vector3d top = t.base_m + t.axis.normalized() * t.trunk_height_m;
      x << "      <geom name=\"trunk" << i << "\" type=\"capsule\" fromto=\"" << Vec(t.base_m)
        << ' ' << Vec(top) << "\" size=\"" << Num(t.trunk_radius_m)
        << "\" material=\"bark\" contype=\"2\" conaffinity=\"2\"/>\n";
    }
    x << "    </body>\n";
  }
}

void WriteRobot(const worlds::World& world,
                const RobotConfig& robot,
                const fusion::Extrinsics& extrinsics,
                std::ostream& x) {
  const RobotGeometry g = ComputeRobotGeometry(robot, extrinsics);
  const Eigen::Isometry3d T0 = InitialBodyPose(world, robot, extrinsics);
  const double mu = robot.wheel_friction;
  // The robot: free body at the body frame (origin at the LiDAR), mass below it. Collision
  // bits: the wheels touch terrain (bit 1) and trunks (bit 2); the chassis only trunks. The
  // chassis-terrain test costs about a quarter of a step and with 0.1 m ground clearance on
  // gentle orchard ground it never touches (the physics test checks the body height).
  const double chassis_mass = robot.mass_kg - 4.0 * g.wheel_mass_kg - kMastMass_kg - kLidarMass_kg;
  const double chassis_top_z = g.chassis_centre_body_m.z() + g.chassis_half_m.z();
  x << "    <body name=\"" << kBaseBody << "\" pos=\"" << Vec(T0.translation()) << "\" quat=\""
    << Quat(T0.linear()) << "\">\n"
    << "      <freejoint name=\"root\"/>\n"
    << "      <geom name=\"chassis\" type=\"box\" size=\"" << Vec(g.chassis_half_m) << "\" pos=\""
    << Vec(g.chassis_centre_body_m) << "\" mass=\"" << Num(chassis_mass)
    << "\" material=\"chassis\" friction=\"0.5 0.005 0.0001\" contype=\"2\" conaffinity=\"2\"/>\n"
    // Mast and LiDAR head: visual and mass only, they never touch the ground or trunks.
    << "      <geom name=\"mast\" type=\"cylinder\" fromto=\"0 0 " << Num(chassis_top_z)
    << " 0 0 -0.05\" size=\"0.025\" mass=\"" << Num(kMastMass_kg)
    << "\" material=\"sensor\" contype=\"0\" conaffinity=\"0\"/>\n"
    << "      <geom name=\"lidar_head\" type=\"cylinder\" size=\"0.06 0.045\" mass=\""
    << Num(kLidarMass_kg) << "\" material=\"sensor\" contype=\"0\" conaffinity=\"0\"/>\n"
    << "      <geom name=\"imu_box\" type=\"box\" size=\"0.03 0.03 0.015\" pos=\""
    << Vec(extrinsics.T_body_imu.translation())
    << "\" mass=\"0.01\" rgba=\"0.9 0.9 0.2 1\" "
       "contype=\"0\" conaffinity=\"0\"/>\n"
    << "      <geom name=\"antenna_disc\" type=\"cylinder\" size=\"0.06 0.01\" pos=\""
    << Vec(extrinsics.T_body_antenna.translation() + Eigen::Vector3d(0, 0, 0.015))
    << "\" mass=\"0.01\" rgba=\"0.9 0.9 0.9 1\" contype=\"0\" conaffinity=\"0\"/>\n"
    << Site(kLidarSite, extrinsics.T_body_lidar, "0 0.6 1 1")
    << Site(kImuSite, extrinsics.T_body_imu, "1 1 0 1")
    << Site(kAntennaSite, extrinsics.T_body_antenna, "1 0 0 1");
  // Wheels: hinge about the body's y axis; the motor (armature) and bearing (damping) add
  // rotor inertia and losses. Front left, rear left, front right, rear right.
  const double wx[4] = {0.5 * robot.wheelbase_m, -0.5 * robot.wheelbase_m, 0.5 * robot.wheelbase_m,
                        -0.5 * robot.wheelbase_m};
  const double wy[4] = {0.5 * robot.track_width_m, 0.5 * robot.track_width_m,
                        -0.5 * robot.track_width_m, -0.5 * robot.track_width_m};
  for (int i = 0; i < 4; ++i) {
    x << "      <body name=\"wheel_" << kWheelNames[i] << "\" pos=\""
      << Vec(Eigen::Vector3d(wx[i], wy[i], g.wheel_centre_z_body_m)) << "\">\n"
      << "        <joint name=\"wheel_" << kWheelNames[i]
      << "\" type=\"hinge\" axis=\"0 1 0\" damping=\"0.2\" armature=\"0.05\"/>\n"
      << "        <geom name=\"tyre_" << kWheelNames[i] << "\" type=\"cylinder\" size=\""
      << Num(robot.wheel_radius_m) << ' ' << Num(0.5 * kWheelWidth_m)
      << "\" zaxis=\"0 1 0\" mass=\"" << Num(g.wheel_mass_kg) << "\" material=\"tyre\" friction=\""
      << Num(mu) << " 0.005 0.0001\" condim=\"3\" contype=\"1\" conaffinity=\"3\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n";
}

// The wheel velocity servos and the IMU's accelerometer and gyro.
void WriteActuatorsAndSensors(const RobotConfig& robot, std::ostream& x) {
  x << "  <actuator>\n";
  for (int i = 0; i < 4; ++i) {
    x << "    <velocity name=\"" << kWheelActuators[i] << "\" joint=\"wheel_" << kWheelNames[i]
      << "\" kv=\"40\" forcelimited=\"true\" forcerange=\"" << Num(-robot.max_wheel_torque_nm)
      << ' ' << Num(robot.max_wheel_torque_nm) << "\" ctrllimited=\"false\"/>\n";
  }
  x << "  </actuator>\n"
    << "  <sensor>\n"
    << "    <accelerometer name=\"" << kAccelSensor << "\" site=\"" << kImuSite << "\"/>\n"
    << "    <gyro name=\"" << kGyroSensor << "\" site=\"" << kImuSite << "\"/>\n"
    << "  </sensor>\n"
    << "</mujoco>\n";
}

}  // namespace

std::string BuildMjcf(const worlds::World& world,
                      const RobotConfig& robot,
                      const fusion::Extrinsics& extrinsics,
                      const std::string& hfield_file) {
  std::ostringstream x;
  WriteOptionsAndAssets(world, robot, hfield_file, x);
  WriteTrunks(world, x);
  WriteRobot(world, robot, extrinsics, x);
  x << "  </worldbody>\n";
  WriteActuatorsAndSensors(robot, x);
  return x.str();
}

bool WriteMjcf(const worlds::World& world,
               const RobotConfig& robot,
               const fusion::Extrinsics& extrinsics,
               const std::string& xml_path,
               std::string* error) {
  // The heightfield file sits next to the XML; MuJoCo resolves it relative to the XML.
  std::string stem = xml_path;
  const std::size_t slash = stem.find_last_of('/');
  std::string dir = slash == std::string::npos ? "" : stem.substr(0, slash + 1);
  std::string base = slash == std::string::npos ? stem : stem.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  if (dot != std::string::npos) base = base.substr(0, dot);
  const std::string bin_name = base + "_terrain.bin";

  std::ofstream xml(xml_path, std::ios::binary);
  xml << BuildMjcf(world, robot, extrinsics, bin_name);
  if (!xml) {
    *error = "cannot write " + xml_path;
    return false;
  }
  const std::vector<char> bytes = HeightfieldFileBytes(world.terrain);
  std::ofstream bin(dir + bin_name, std::ios::binary);
  bin.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!bin) {
    *error = "cannot write " + dir + bin_name;
    return false;
  }
  return true;
}

}  // namespace sim
