// KITTI-style folder reader (the files: dataset_kitti.cc): the phases of ReadInPhases
// (dataset_internal.h) over calib.yaml, times.txt, imu.csv, gnss.csv, the truth and
// feed_order.csv. IMU and GNSS are small and held in memory; scans are loaded one at a time while
// the three streams merge by feed_order.csv, or without it by publish time (MessageArrival; ties
// IMU < GNSS < scan).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "common/input_error.h"
#include "datasets/dataset_checks.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_kitti_files.h"

namespace datasets::internal {
namespace {

namespace fs = std::filesystem;

// The IMU/GNSS counts published before each scan (feed_order.csv).
using FeedOrder = std::vector<std::pair<std::size_t, std::size_t>>;

std::vector<fusion::ImuSample> ReadImu(const fs::path& imu_file, ReadReport* report) {
  std::vector<fusion::ImuSample> imu;
  ForEachRow(imu_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() < 7) {
      throw glio::InputError(
          fmt::format("{}:{}: expected 7 columns, got {}", imu_file.string(), line, c.size()));
    }
    fusion::ImuSample s;
    s.t_s = Stamp(imu_file, line, c[0]);
    if (!imu.empty() && s.t_s <= imu.back().t_s) {
      ++report->non_monotonic_dropped;
      return;
    }
    const char* names[] = {"ax_mps2", "ay_mps2", "az_mps2", "gx_radps", "gy_radps", "gz_radps"};
    for (int k = 0; k < 3; ++k) s.accel_mps2[k] = Number(imu_file, line, c[1 + k], names[k]);
    for (int k = 0; k < 3; ++k) s.gyro_radps[k] = Number(imu_file, line, c[4 + k], names[3 + k]);
    if (!ImpossibleImu(s).empty()) {
      ++report->impossible_imu_dropped;  // a repair: dropped and counted (dataset_checks.h)
      return;
    }
    imu.push_back(s);
  });
  return imu;
}

fusion::GnssFix ParseFix(const fs::path& gnss_file, int line, const std::vector<std::string>& c) {
  fusion::GnssFix f;
  f.lat_deg = Number(gnss_file, line, c[1], "lat_deg");
  f.lon_deg = Number(gnss_file, line, c[2], "lon_deg");
  f.alt_m = Number(gnss_file, line, c[3], "alt_m");
  const double status = Number(gnss_file, line, c[4], "status");
  if (!(status == 0.0 || status == 1.0 || status == 2.0 || status == 3.0)) {
    throw glio::InputError(
        fmt::format("{}:{}: status must be 0..3 (none, single, float, fixed), got {}",
                    gnss_file.string(), line, c[4]));
  }
  f.status = static_cast<fusion::GnssStatus>(static_cast<int>(status));
  // Checked as a double first: casting 1e30 to int is undefined.
  const double sats = Number(gnss_file, line, c[5], "num_sats");
  if (!(sats >= 0.0 && sats <= kMaxSatellites && sats == std::floor(sats))) {
    throw glio::InputError(fmt::format("{}:{}: num_sats: expected an integer in [0, {}], got '{}'",
                                       gnss_file.string(), line, kMaxSatellites, c[5]));
  }
  f.num_sats = static_cast<int>(sats);
  for (int i = 0; i < 9; ++i)
    f.position_cov_enu_m2(i / 3, i % 3) = Number(gnss_file, line, c[6 + i], "cov");
  const std::string impossible = ImpossibleGnss(f);
  if (!impossible.empty()) {
    throw glio::InputError(fmt::format("{}:{}: {}", gnss_file.string(), line, impossible));
  }
  return f;
}

std::vector<fusion::GnssFix> ReadGnss(const fs::path& gnss_file, ReadReport* report) {
  std::vector<fusion::GnssFix> gnss;
  ForEachRow(gnss_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() < 15) {
      throw glio::InputError(
          fmt::format("{}:{}: expected 15 columns, got {}", gnss_file.string(), line, c.size()));
    }
    const double t_s = Stamp(gnss_file, line, c[0]);
    if (!gnss.empty() && t_s <= gnss.back().t_s) {
      ++report->non_monotonic_dropped;
      return;
    }
    fusion::GnssFix f = ParseFix(gnss_file, line, c);
    f.t_s = t_s;
    gnss.push_back(f);
  });
  return gnss;
}

// Ground truth: ground_truth.tum, else poses.txt (world = the body frame at the first scan).
void ReadTruth(const fs::path& root,
               const std::vector<double>& stamps,
               const Eigen::Isometry3d& T_body_lidar,
               reports::Trajectory* truth,
               ReadReport* report) {
  const fs::path tum = root / "ground_truth.tum";
  const fs::path poses = root / "poses.txt";
  if (fs::exists(tum)) {
    report->truth_topic = "ground_truth.tum";
    ForEachRow(tum, ' ', [&](int line, const std::vector<std::string>& c) {
      if (c.size() != 8)
        throw glio::InputError(fmt::format("{}:{}: expected 8 columns (TUM)", tum.string(), line));
      const double t_s = Stamp(tum, line, c[0]);
      double v[7];
      for (int k = 0; k < 7; ++k) v[k] = Number(tum, line, c[1 + k], "tum");
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (!(q.norm() > 0.0)) {
        throw glio::InputError(
            fmt::format("{}:{}: quaternion must be non-zero", tum.string(), line));
      }
      truth->Push(t_s, Eigen::Vector3d(v[0], v[1], v[2]), q);
    });
  } else if (fs::exists(poses)) {
    report->truth_topic = "poses.txt";
    std::size_t i = 0;
    ForEachRow(poses, ' ', [&](int line, const std::vector<std::string>& c) {
      if (c.size() != 12)
        throw glio::InputError(
            fmt::format("{}:{}: expected 12 numbers (KITTI 3x4)", poses.string(), line));
      if (i >= stamps.size()) return;
      Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
      for (int k = 0; k < 12; ++k) P.matrix()(k / 4, k % 4) = Number(poses, line, c[k], "pose");
      const Eigen::Isometry3d T_world_body = T_body_lidar * P * T_body_lidar.inverse();
      truth->Push(stamps[i++], T_world_body.translation(),
                  Eigen::Quaterniond(T_world_body.linear()));
    });
  }
  report->num_truth = truth->size();
}

FeedOrder ReadFeedOrder(const fs::path& order_file) {
  FeedOrder order;
  ForEachRow(order_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() != 3) {
      throw glio::InputError(fmt::format("{}:{}: expected 3 columns (scan,imu_before,gnss_before)",
                                         order_file.string(), line));
    }
    order.emplace_back(Count(order_file, line, c[1], "imu_before"),
                       Count(order_file, line, c[2], "gnss_before"));
  });
  return order;
}

// The scans of times.txt, loaded one at a time in order: non-increasing stamps and scans left
// empty by SanitizeCloud are skipped and counted.
class ScanQueue {
 public:
  ScanQueue(const fs::path& root,
            const std::vector<double>& stamps,
            double period_s,
            const ReadOptions& options,
            ReadReport* report)
      : root_(root), stamps_(stamps), period_s_(period_s), options_(options), report_(report) {
    LoadNext();
  }

  // The next scan, its index in times.txt and when it was published (its last point's time).
  std::optional<fusion::PointCloud>& scan() { return scan_; }
  std::size_t index() const { return index_; }
  double arrival() const { return arrival_; }

  void LoadNext() {
    scan_.reset();
    while (next_ < stamps_.size() && !scan_) {
      const std::size_t index = next_++;
      if (options_.on_scan) options_.on_scan(index + 1, stamps_.size());
      if (stamps_[index] <= last_stamp_) {
        ++report_->non_monotonic_dropped;
        continue;
      }
      last_stamp_ = stamps_[index];
      bool has_time = false;
      fusion::PointCloud c = LoadScan(root_, index, stamps_[index], &has_time);
      if (!SanitizeCloud(&c, has_time, period_s_, report_)) continue;
      float last_offset = 0.0f;
      for (float t : c.time_offset_s) last_offset = std::max(last_offset, t);
      arrival_ = c.t_start_s + static_cast<double>(last_offset);
      index_ = index;
      scan_ = std::move(c);
    }
  }

 private:
  fs::path root_;
  const std::vector<double>& stamps_;
  double period_s_;
  const ReadOptions& options_;
  ReadReport* report_;
  std::size_t next_ = 0;
  std::optional<fusion::PointCloud> scan_;
  std::size_t index_ = 0;
  double arrival_ = 0.0;
  double last_stamp_ = -std::numeric_limits<double>::infinity();
};

// Merges the streams by feed order (`by_order`), else by publish time; ties IMU < GNSS < scan.
void Merge(const std::vector<fusion::ImuSample>& imu,
           const std::vector<fusion::GnssFix>& gnss,
           const FeedOrder& order,
           bool by_order,
           ScanQueue* scans,
           const MessageSink& sink,
           ReadReport* report) {
  std::size_t next_imu = 0, next_gnss = 0;
  const double kInf = std::numeric_limits<double>::infinity();
  while (next_imu < imu.size() || next_gnss < gnss.size() || scans->scan()) {
    bool imu_first = false, gnss_first = false;
    if (by_order && scans->scan()) {
      const std::size_t scan_index = scans->index();
      imu_first = next_imu < std::min(order[scan_index].first, imu.size());
      gnss_first = !imu_first && next_gnss < std::min(order[scan_index].second, gnss.size());
      // Within one scan's batch the IMU/GNSS lines merge by stamp (IMU first on ties).
      if (imu_first && next_gnss < std::min(order[scan_index].second, gnss.size()) &&
          gnss[next_gnss].t_s < imu[next_imu].t_s) {
        imu_first = false;
        gnss_first = true;
      }
    } else {
      const double t_imu = next_imu < imu.size() ? imu[next_imu].t_s : kInf;
      const double t_gnss = next_gnss < gnss.size() ? gnss[next_gnss].t_s : kInf;
      const double t_scan = scans->scan() ? scans->arrival() : kInf;
      imu_first = t_imu <= t_gnss && t_imu <= t_scan && next_imu < imu.size();
      gnss_first = !imu_first && t_gnss <= t_scan && next_gnss < gnss.size();
    }
    if (imu_first) {
      sink(imu[next_imu++]);
      ++report->num_imu;
    } else if (gnss_first) {
      sink(gnss[next_gnss++]);
      ++report->num_gnss;
    } else {
      sink(*scans->scan());
      ++report->num_scans;
      scans->LoadNext();
    }
  }
}

// A KITTI-style folder as the Format of ReadInPhases.
class KittiFolder {
 public:
  KittiFolder(const std::string& path, const ReadOptions& options)
      : path_(path), root_(path), options_(options) {}

  void Open(ReadReport* report) { report->lidar_topic = "velodyne/"; }

  // calib.yaml: extrinsics and lidar model.
  bool ReadMetadata(DatasetMetadata* metadata, ReadReport* report) {
    const fs::path calib_file = root_ / "calib.yaml";
    {
      std::error_code ec;
      if (fs::exists(calib_file, ec) && !fs::is_regular_file(calib_file, ec)) {
        throw glio::InputError(fmt::format("{}: not a regular file", calib_file.string()));
      }
    }
    std::ifstream calib(calib_file);
    bool have_extrinsics = false;
    if (calib) {
      std::stringstream text;
      text << calib.rdbuf();
      have_extrinsics = MetadataFromYaml(text.str(), calib_file.string(), metadata);
    }
    if (have_extrinsics) report->extrinsics_source = "calib.yaml";
    return have_extrinsics;
  }
  std::string MissingExtrinsics(const ReadReport&) const { return "no calib.yaml extrinsics"; }

  void Stream(const DatasetMetadata& metadata,
              double period_s,
              const MessageSink& sink,
              reports::Trajectory* truth,
              ReadReport* report) {
    const std::vector<double> stamps = ReadScanStamps();
    const std::vector<fusion::ImuSample> imu = ReadImu(root_ / "imu.csv", report);
    const std::vector<fusion::GnssFix> gnss = ReadGnss(root_ / "gnss.csv", report);
    if (!imu.empty()) report->imu_topic = "imu.csv";
    if (!gnss.empty()) report->gnss_topic = "gnss.csv";
    if (truth != nullptr) ReadTruth(root_, stamps, metadata.extrinsics.T_body_lidar, truth, report);
    const fs::path order_file = root_ / "feed_order.csv";
    const FeedOrder order = ReadFeedOrder(order_file);
    const bool by_order =
        !order.empty() && order.size() == stamps.size() && report->non_monotonic_dropped == 0;
    if (!order.empty() && !by_order) {
      report->warnings.push_back(
          fmt::format("{} does not match times.txt/imu.csv/gnss.csv: merging by publish time",
                      order_file.string()));
    }
    ScanQueue scans(root_, stamps, period_s, options_, report);
    Merge(imu, gnss, order, by_order, &scans, sink, report);
    report->point_time_convention = "velodyne_times/ float32 seconds relative to the scan stamp";
    if (report->scans_without_point_time > 0)
      report->point_time_convention += " (some scans from azimuth)";
  }

  std::string NoScansError(const ReadReport&) const {
    return fmt::format("{}: no usable scans", path_);
  }

 private:
  std::vector<double> ReadScanStamps() const {
    std::vector<double> stamps;
    const fs::path times = root_ / "times.txt";
    if (!fs::exists(times) || !fs::is_directory(root_ / "velodyne")) {
      throw glio::InputError(
          fmt::format("{}: not a KITTI-style folder (expected times.txt and velodyne/)", path_));
    }
    ForEachRow(times, ' ', [&](int line, const std::vector<std::string>& cells) {
      stamps.push_back(Stamp(times, line, cells.at(0)));
    });
    if (stamps.empty())
      throw glio::InputError(fmt::format("{}: no scans (no LiDAR data)", times.string()));
    return stamps;
  }

  std::string path_;
  fs::path root_;
  const ReadOptions& options_;
};

}  // namespace

ReadReport ReadKitti(const std::string& path,
                     const ReadOptions& options,
                     const MessageSink& sink,
                     DatasetMetadata* metadata,
                     reports::Trajectory* truth) {
  KittiFolder folder(path, options);
  return ReadInPhases(folder, DatasetFormat::kKitti, options, sink, metadata, truth);
}

}  // namespace datasets::internal
