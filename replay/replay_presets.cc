// The dataset presets of `glio replay --preset`: published topic names and extrinsics of public
// datasets, each with its source.
#include "common/units.h"
#include "replay/replay.h"

using glio::units::kDegToRad;

namespace replay {
namespace {

fusion::Extrinsics Make(const Eigen::Isometry3d& T_body_lidar,
                        const Eigen::Isometry3d& T_body_imu,
                        const Eigen::Isometry3d& T_body_antenna) {
  fusion::Extrinsics e;
  e.T_body_lidar = T_body_lidar;
  e.T_body_imu = T_body_imu;
  e.T_body_antenna = T_body_antenna;
  return e;
}

}  // namespace

std::vector<DatasetPreset> DatasetPresets() {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  return {
      // NCLT (Carlevaris-Bianco et al., IJRR 2016): body frame x forward, y right, z down.
      // x_body_vel = [0.002, -0.004, -0.957 m, 0.807, 0.166, -90.703 deg] from the dataset's
      // sample script project_vel_to_cam.py; the MS25 IMU is taken at the body origin; the
      // GPS antenna offset is not published with the sample code (body origin). Topics: the
      // names of the usual NCLT-to-bag conversions.
      {"nclt", "/velodyne_points", "/imu/data", "/navsat/fix",
       Make(fusion::MakePose({0.002, -0.004, -0.957}, 0.807 * kDegToRad, 0.166 * kDegToRad,
                             -90.703 * kDegToRad),
            I, I),
       10.0, "NCLT project_vel_to_cam.py (x_body_vel); topics of NCLT bag conversions"},
      // UrbanNav HK (Hsu et al., NAVIGATION 2023), 2020-03-14-16-45-35.bag: body = Xsens IMU;
      // CENTER_LiDAR_T_IMU translation (0, 0, 0.28) and ANTENNA_T_IMU (0, 0.86, -0.31) from the
      // dataset's extrinsic.yaml (same vehicle, HK Medium-Urban-1 file); topics from its README
      // (the 2020-03-14 bag has no NavSatFix: GNSS is RINEX; /ublox_node/fix is the 2019 name).
      {"urbannav", "/velodyne_points", "/imu/data", "/ublox_node/fix",
       Make(fusion::MakePose({0.0, 0.0, 0.28}, 0, 0, 0), I,
            fusion::MakePose({0.0, 0.86, -0.31}, 0, 0, 0)),
       10.0, "IPNL-POLYU/UrbanNavDataset README and UrbanNav-HK-*/extrinsic.yaml"},
      // M2DGR (Yin et al., RA-L 2022), gate_01: body = Handsfree IMU; LiDAR (VLP-32C) at
      // (0.27255, -0.00053, 0.17954) with identity rotation (the authors' LIO-SAM params,
      // "lidar -> IMU"); u-blox antenna at T_lidar_gnss (-0.09825, 0.00582, 0.72673).
      {"m2dgr", "/velodyne_points", "/handsfree/imu", "/ublox/fix",
       Make(fusion::MakePose({0.27255, -0.00053, 0.17954}, 0, 0, 0), I,
            fusion::MakePose({0.27255 - 0.09825, -0.00053 + 0.00582, 0.17954 + 0.72673}, 0, 0, 0)),
       10.0, "SJTU-ViSYS/M2DGR calibration_results.txt, sjtuyinjie/toolkit liosam/params.yaml"},
      // The paper's OrchardSet robot (Table 1) and `glio record` defaults.
      {"orchard", "/points", "/imu/data", "/gnss/fix", fusion::Extrinsics{}, 10.0,
       "Sun et al., Remote Sensing 2024, Table 1"},
  };
}

bool FindDatasetPreset(const std::string& name, DatasetPreset* preset) {
  for (const DatasetPreset& p : DatasetPresets()) {
    if (name == p.name) {
      *preset = p;
      return true;
    }
  }
  return false;
}

}  // namespace replay
