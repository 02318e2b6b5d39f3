// KITTI-style folder writer (the reader: dataset_kitti_reader.cc). Files (all little-endian,
// text in C locale):
//   velodyne/NNNNNN.bin        float32 x, y, z, intensity per point (KITTI odometry layout)
//   velodyne_times/NNNNNN.bin  N float32 per-point offsets (s since the scan stamp), then N
//                              uint16 rings, N = size of velodyne/NNNNNN.bin / 16
//   times.txt                  scan stamp per line in seconds (absolute, not from 0)
//   poses.txt                  per scan, 12 numbers: 3x4 row-major T_lidar0_lidar at the scan
//                              stamp (truth interpolated), the LiDAR pose in the first scan's
//                              LiDAR frame (KITTI convention without the camera)
//   ground_truth.tum           "t x y z qx qy qz qw": T_world_body at the full truth rate
//   imu.csv                    t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps (IMU frame)
//   gnss.csv                   t_s,lat_deg,lon_deg,alt_m,status,num_sats,cov_ee,...,cov_uu (9,
//                              ENU row major, m^2); status 0 none, 1 single, 2 float, 3 fixed
//   calib.yaml                 datasets/dataset.h metadata (extrinsics as exact 3x4 matrices)
//   feed_order.csv             scan,imu_before,gnss_before: how many IMU and GNSS lines were
//                              published before each scan (the order the core was fed)
// Stamps are written as the shortest decimal that reads back as the same double (so a replay
// is bit-exact; other tools read them as plain decimals). Reading merges the three streams by
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "common/input_error.h"
#include "common/pose_interpolation.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_kitti_files.h"

namespace datasets::internal {
namespace {

namespace fs = std::filesystem;

// The shortest decimal that reads back as the same double: the simulator's stamps k / rate are
// not whole nanoseconds, and a replay must feed the core exactly what the loop fed it.
std::string StampText(double t_s) { return fmt::format("{}", t_s); }

Eigen::Isometry3d Interpolate(const std::vector<fusion::StampedPose>& truth, double t_s) {
  if (truth.empty()) return Eigen::Isometry3d::Identity();
  if (t_s <= truth.front().t_s) return truth.front().T_world_body;
  if (t_s >= truth.back().t_s) return truth.back().T_world_body;
  auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                             [](const fusion::StampedPose& p, double t) { return p.t_s < t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double u = (t_s - a.t_s) / std::max(1e-12, b.t_s - a.t_s);
  return glio::InterpolatePose(
      a.T_world_body.translation(), Eigen::Quaterniond(a.T_world_body.linear()),
      b.T_world_body.translation(), Eigen::Quaterniond(b.T_world_body.linear()), u);
}

class KittiWriter : public FormatWriter {
 public:
  KittiWriter(const std::string& path, const DatasetMetadata& metadata)
      : root_(path), metadata_(metadata) {
    std::error_code ec;
    fs::create_directories(root_ / "velodyne", ec);
    fs::create_directories(root_ / "velodyne_times", ec);
    if (ec) throw glio::InputError(fmt::format("{}: cannot create folder: {}", path, ec.message()));
    times_ = Open("times.txt");
    imu_ = Open("imu.csv");
    gnss_ = Open("gnss.csv");
    order_ = Open("feed_order.csv");
    order_ << "scan,imu_before,gnss_before\n";
    imu_ << "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n";
    gnss_ << "t_s,lat_deg,lon_deg,alt_m,status,num_sats,cov_ee_m2,cov_en_m2,cov_eu_m2,cov_ne_m2,"
             "cov_nn_m2,cov_nu_m2,cov_ue_m2,cov_un_m2,cov_uu_m2\n";
    std::ofstream calib = Open("calib.yaml");
    calib << MetadataToYaml(metadata_);
  }

  void Write(const feed::SensorMessage& message) override {
    if (const auto* imu = std::get_if<fusion::ImuSample>(&message)) {
      imu_ << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                          StampText(imu->t_s), imu->accel_mps2.x(), imu->accel_mps2.y(),
                          imu->accel_mps2.z(), imu->gyro_radps.x(), imu->gyro_radps.y(),
                          imu->gyro_radps.z());
      ++imu_written_;
    } else if (const auto* g = std::get_if<fusion::GnssFix>(&message)) {
      gnss_ << fmt::format("{},{:.17g},{:.17g},{:.17g},{},{}", StampText(g->t_s), g->lat_deg,
                           g->lon_deg, g->alt_m, static_cast<int>(g->status), g->num_sats);
      for (int i = 0; i < 9; ++i)
        gnss_ << fmt::format(",{:.17g}", g->position_cov_enu_m2(i / 3, i % 3));
      gnss_ << "\n";
      ++gnss_written_;
    } else {
      WriteScan(std::get<fusion::PointCloud>(message));
    }
    if (!imu_ || !gnss_ || !times_)
      throw glio::InputError(fmt::format("{}: write failed", root_.string()));
  }

  void WriteTruth(const fusion::StampedPose& pose) override { truth_.push_back(pose); }

  void Close() override {
    std::stable_sort(truth_.begin(), truth_.end(),
                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    std::ofstream tum = Open("ground_truth.tum");
    for (const auto& p : truth_) {
      const Eigen::Quaterniond q(p.T_world_body.linear());
      const Eigen::Vector3d t = p.T_world_body.translation();
      tum << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                         StampText(p.t_s), t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    }
    std::ofstream poses = Open("poses.txt");
    const Eigen::Isometry3d& T_body_lidar = metadata_.extrinsics.T_body_lidar;
    Eigen::Isometry3d T_world_lidar0 = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < scan_stamps_.size(); ++i) {
      const Eigen::Isometry3d T_world_lidar = Interpolate(truth_, scan_stamps_[i]) * T_body_lidar;
      if (i == 0) T_world_lidar0 = T_world_lidar;
      const Eigen::Matrix4d P = (T_world_lidar0.inverse() * T_world_lidar).matrix();
      for (int k = 0; k < 12; ++k)
        poses << fmt::format("{:.17g}{}", P(k / 4, k % 4), k == 11 ? "\n" : " ");
    }
    for (std::ofstream* f : {&times_, &imu_, &gnss_, &order_}) f->close();
    if (!poses || !tum) throw glio::InputError(fmt::format("{}: write failed", root_.string()));
  }

 private:
  std::ofstream Open(const std::string& name) {
    std::ofstream f(root_ / name, std::ios::binary);
    if (!f) throw glio::InputError(fmt::format("{}: cannot create {}", root_.string(), name));
    return f;
  }

  void WriteScan(const fusion::PointCloud& cloud) {
    const std::size_t n = cloud.size();
    std::vector<float> xyzi(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      xyzi[4 * i + 0] = cloud.points_lidar[i].x();
      xyzi[4 * i + 1] = cloud.points_lidar[i].y();
      xyzi[4 * i + 2] = cloud.points_lidar[i].z();
      xyzi[4 * i + 3] = cloud.intensity.size() == n ? cloud.intensity[i] : 0.0f;
    }
    std::vector<float> times(n, 0.0f);
    std::vector<std::uint16_t> rings(n, 0);
    if (cloud.time_offset_s.size() == n) times = cloud.time_offset_s;
    if (cloud.ring.size() == n) rings = cloud.ring;
    const std::string name = ScanName(scan_stamps_.size());
    std::ofstream bin(root_ / "velodyne" / name, std::ios::binary);
    bin.write(reinterpret_cast<const char*>(xyzi.data()),
              static_cast<std::streamsize>(xyzi.size() * 4));
    std::ofstream side(root_ / "velodyne_times" / name, std::ios::binary);
    side.write(reinterpret_cast<const char*>(times.data()), static_cast<std::streamsize>(n * 4));
    side.write(reinterpret_cast<const char*>(rings.data()), static_cast<std::streamsize>(n * 2));
    if (!bin || !side)
      throw glio::InputError(fmt::format("{}: cannot write scan {}", root_.string(), name));
    times_ << StampText(cloud.t_start_s) << "\n";
    order_ << fmt::format("{},{},{}\n", scan_stamps_.size(), imu_written_, gnss_written_);
    scan_stamps_.push_back(cloud.t_start_s);
  }

  fs::path root_;
  DatasetMetadata metadata_;
  std::ofstream times_, imu_, gnss_, order_;
  std::size_t imu_written_ = 0, gnss_written_ = 0;
  std::vector<double> scan_stamps_;
  std::vector<fusion::StampedPose> truth_;
};

}  // namespace

std::unique_ptr<FormatWriter> OpenKittiWriter(const std::string& path,
                                              const DatasetMetadata& metadata) {
  return std::make_unique<KittiWriter>(path, metadata);
}

}  // namespace datasets::internal
