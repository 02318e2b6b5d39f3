// KITTI-style folder writer and reader. Files (all little-endian, text in C locale):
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
//   calib.yaml                 harness/dataset.h metadata (extrinsics as exact 3x4 matrices)
//   feed_order.csv             scan,imu_before,gnss_before: how many IMU and GNSS lines were
//                              published before each scan (the order the core was fed)
// Stamps are written as the shortest decimal that reads back as the same double (so a replay
// is bit-exact; other tools read them as plain decimals). Reading merges the three streams by
// feed_order.csv, or without it by publish time (MessageArrival; ties IMU < GNSS < scan).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "common/input_error.h"
#include "datasets/dataset_checks.h"
#include "datasets/dataset_internal.h"

namespace harness::internal {
namespace {

namespace fs = std::filesystem;

// The shortest decimal that reads back as the same double: the simulator's stamps k / rate are
// not whole nanoseconds, and a replay must feed the core exactly what the loop fed it.
std::string StampText(double t_s) { return fmt::format("{}", t_s); }

// Parses a decimal stamp in seconds ("12.5", "1339759140.123456789", "5e-05").
bool ParseStamp(const std::string& text, double* t_s) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *t_s = v;
  return true;
}

std::string ScanName(std::size_t index) { return fmt::format("{:06d}.bin", index); }

Eigen::Isometry3d Interpolate(const std::vector<fusion::StampedPose>& truth, double t_s) {
  if (truth.empty()) return Eigen::Isometry3d::Identity();
  if (t_s <= truth.front().t_s) return truth.front().T_world_body;
  if (t_s >= truth.back().t_s) return truth.back().T_world_body;
  auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                             [](const fusion::StampedPose& p, double t) { return p.t_s < t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double u = (t_s - a.t_s) / std::max(1e-12, b.t_s - a.t_s);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(a.T_world_body.linear())
                   .slerp(u, Eigen::Quaterniond(b.T_world_body.linear()))
                   .toRotationMatrix();
  T.translation() = (1.0 - u) * a.T_world_body.translation() + u * b.T_world_body.translation();
  return T;
}

class KittiWriter : public FormatWriter {
 public:
  KittiWriter(const std::string& path, const DatasetMetadata& metadata)
      : root_(path), metadata_(metadata) {
    std::error_code ec;
    fs::create_directories(root_ / "velodyne", ec);
    fs::create_directories(root_ / "velodyne_times", ec);
    if (ec) throw DatasetError(fmt::format("{}: cannot create folder: {}", path, ec.message()));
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

  void Write(const SensorMessage& message) override {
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
      throw DatasetError(fmt::format("{}: write failed", root_.string()));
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
    if (!poses || !tum) throw DatasetError(fmt::format("{}: write failed", root_.string()));
  }

 private:
  std::ofstream Open(const std::string& name) {
    std::ofstream f(root_ / name, std::ios::binary);
    if (!f) throw DatasetError(fmt::format("{}: cannot create {}", root_.string(), name));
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
      throw DatasetError(fmt::format("{}: cannot write scan {}", root_.string(), name));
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

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// True for the header row of a CSV file: the first line, starting with a letter (a column name)
// and not a number ("nan", "inf" and "+1" are data, and rejected or read as such).
bool IsHeader(const std::string& line, bool first) {
  if (!first || line.empty() || !std::isalpha(static_cast<unsigned char>(line[0]))) return false;
  char* end = nullptr;
  std::strtod(line.c_str(), &end);
  return end == line.c_str();
}

// Lines of a text file: blank lines and '#' comments skipped, a header row only as the first
// line of a CSV or TUM file (times.txt and poses.txt have none, so every other line is data and a
// malformed one is an error, never silently skipped); calls fn(line_number, cells). Missing
// optional files give no lines; anything but a regular file is an error (a FIFO would block).
template <class Fn>
void ForEachRow(const fs::path& file, char separator, Fn&& fn) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return;
  if (!fs::is_regular_file(file, ec)) {
    throw DatasetError(fmt::format("{}: not a regular file", file.string()));
  }
  std::ifstream in(file);
  if (!in) throw DatasetError(fmt::format("{}: cannot open", file.string()));
  // times.txt and poses.txt are numbers only (KITTI odometry format); the CSV files and a TUM
  // truth may start with a row of column names.
  const bool allow_header = file.filename() != "times.txt" && file.filename() != "poses.txt";
  std::string line;
  int number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Blank means only whitespace as std::isspace and operator>> see it (\v and \f too), so a
    // line that passes this test always yields at least one cell below.
    const std::size_t begin = line.find_first_not_of(" \t\v\f\r\n");
    if (begin == std::string::npos || line[begin] == '#') continue;
    const bool header = allow_header && IsHeader(line, first);
    first = false;
    if (header) continue;
    if (separator == ' ') {
      std::stringstream ss(line);
      std::vector<std::string> cells;
      std::string cell;
      while (ss >> cell) cells.push_back(cell);
      fn(number, cells);
    } else {
      fn(number, SplitCsv(line));
    }
  }
}

// A FIFO, device or folder in place of a data file would block or fail obscurely: refuse it.
void RequireRegularFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw DatasetError(fmt::format("{}: missing (listed in times.txt)", file.string()));
  }
  if (!fs::is_regular_file(file, ec)) {
    throw DatasetError(
        fmt::format("{}: not a regular file (a FIFO, device or folder?)", file.string()));
  }
}

double Number(const fs::path& file, int line, const std::string& cell, const char* column) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
  if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw DatasetError(fmt::format("{}:{}: column {}: expected a finite number, got '{}'",
                                   file.string(), line, column, glio::OneLine(cell, 80)));
  }
  return v;
}

// A message count: a whole number in [0, 2^53) (a negative or fractional count, cast to size_t,
// was undefined behaviour; found by tests/fuzz/fuzz_kitti).
std::size_t Count(const fs::path& file, int line, const std::string& cell, const char* column) {
  const double v = Number(file, line, cell, column);
  if (!(v >= 0.0 && v < 0x1p53 && v == std::floor(v))) {
    throw DatasetError(
        fmt::format("{}:{}: column {}: expected a count (a whole number >= 0), got '{}'",
                    file.string(), line, column, glio::OneLine(cell, 80)));
  }
  return static_cast<std::size_t>(v);
}

double Stamp(const fs::path& file, int line, const std::string& cell) {
  double t = 0.0;
  if (!ParseStamp(cell, &t)) {
    throw DatasetError(
        fmt::format("{}:{}: expected a stamp in seconds, got '{}'", file.string(), line, cell));
  }
  return t;
}

fusion::PointCloud LoadScan(const fs::path& root,
                            std::size_t index,
                            double stamp_s,
                            bool* has_time) {
  const fs::path bin = root / "velodyne" / ScanName(index);
  RequireRegularFile(bin);
  std::ifstream in(bin, std::ios::binary | std::ios::ate);
  if (!in) throw DatasetError(fmt::format("{}: missing (listed in times.txt)", bin.string()));
  const auto bytes = static_cast<std::size_t>(in.tellg());
  if (bytes % 16 != 0) {
    throw DatasetError(
        fmt::format("{}: size {} is not a multiple of 16 (float32 x, y, z, "
                    "intensity): truncated?",
                    bin.string(), bytes));
  }
  const std::size_t n = bytes / 16;
  std::vector<float> xyzi(4 * n);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(xyzi.data()), static_cast<std::streamsize>(bytes));
  fusion::PointCloud cloud;
  cloud.t_start_s = stamp_s;
  cloud.points_lidar.resize(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points_lidar[i] = Eigen::Vector3f(xyzi[4 * i], xyzi[4 * i + 1], xyzi[4 * i + 2]);
    cloud.intensity[i] = xyzi[4 * i + 3];
  }
  const fs::path side = root / "velodyne_times" / ScanName(index);
  std::error_code ec;
  if (fs::exists(side, ec)) RequireRegularFile(side);
  std::ifstream st(side, std::ios::binary | std::ios::ate);
  *has_time = false;
  if (st) {
    const auto side_bytes = static_cast<std::size_t>(st.tellg());
    if (side_bytes != n * 6) {
      throw DatasetError(
          fmt::format("{}: size {} but {} points need {} bytes (float32 times, "
                      "uint16 rings)",
                      side.string(), side_bytes, n, n * 6));
    }
    st.seekg(0);
    cloud.time_offset_s.resize(n);
    cloud.ring.resize(n);
    st.read(reinterpret_cast<char*>(cloud.time_offset_s.data()),
            static_cast<std::streamsize>(n * 4));
    st.read(reinterpret_cast<char*>(cloud.ring.data()), static_cast<std::streamsize>(n * 2));
    *has_time = true;
  }
  return cloud;
}

}  // namespace

std::unique_ptr<FormatWriter> OpenKittiWriter(const std::string& path,
                                              const DatasetMetadata& metadata) {
  return std::make_unique<KittiWriter>(path, metadata);
}

ReadReport ReadKitti(const std::string& path,
                     const ReadOptions& options,
                     const MessageSink& sink,
                     DatasetMetadata* metadata,
                     reports::Trajectory* truth) {
  ReadReport report;
  report.format = DatasetFormat::kKitti;
  report.lidar_topic = "velodyne/";
  const fs::path root(path);
  // calib.yaml: extrinsics and lidar model.
  {
    std::error_code ec;
    if (fs::exists(root / "calib.yaml", ec) && !fs::is_regular_file(root / "calib.yaml", ec)) {
      throw DatasetError(fmt::format("{}: not a regular file", (root / "calib.yaml").string()));
    }
  }
  std::ifstream calib(root / "calib.yaml");
  bool have_extrinsics = false;
  if (calib) {
    std::stringstream text;
    text << calib.rdbuf();
    have_extrinsics = MetadataFromYaml(text.str(), (root / "calib.yaml").string(), metadata);
  }
  if (have_extrinsics) {
    report.extrinsics_source = "calib.yaml";
  } else {
    UseFallbackExtrinsics(options, "no calib.yaml extrinsics", metadata, &report);
  }
  const double period_s =
      metadata->lidar_rate_hz > 0.0 ? 1.0 / metadata->lidar_rate_hz : options.default_scan_period_s;

  // Scan stamps.
  std::vector<double> stamps;
  const fs::path times = root / "times.txt";
  if (!fs::exists(times) || !fs::is_directory(root / "velodyne")) {
    throw DatasetError(
        fmt::format("{}: not a KITTI-style folder (expected times.txt and velodyne/)", path));
  }
  ForEachRow(times, ' ', [&](int line, const std::vector<std::string>& cells) {
    stamps.push_back(Stamp(times, line, cells.at(0)));
  });
  if (stamps.empty())
    throw DatasetError(fmt::format("{}: no scans (no LiDAR data)", times.string()));

  // IMU and GNSS (small: held in memory), dropping non-increasing stamps.
  std::vector<fusion::ImuSample> imu;
  const fs::path imu_file = root / "imu.csv";
  ForEachRow(imu_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() < 7) {
      throw DatasetError(
          fmt::format("{}:{}: expected 7 columns, got {}", imu_file.string(), line, c.size()));
    }
    fusion::ImuSample s;
    s.t_s = Stamp(imu_file, line, c[0]);
    if (!imu.empty() && s.t_s <= imu.back().t_s) {
      ++report.non_monotonic_dropped;
      return;
    }
    const char* names[] = {"ax_mps2", "ay_mps2", "az_mps2", "gx_radps", "gy_radps", "gz_radps"};
    for (int k = 0; k < 3; ++k) s.accel_mps2[k] = Number(imu_file, line, c[1 + k], names[k]);
    for (int k = 0; k < 3; ++k) s.gyro_radps[k] = Number(imu_file, line, c[4 + k], names[3 + k]);
    if (!ImpossibleImu(s).empty()) {
      ++report.impossible_imu_dropped;  // a repair: dropped and counted (dataset_checks.h)
      return;
    }
    imu.push_back(s);
  });
  std::vector<fusion::GnssFix> gnss;
  const fs::path gnss_file = root / "gnss.csv";
  ForEachRow(gnss_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() < 15) {
      throw DatasetError(
          fmt::format("{}:{}: expected 15 columns, got {}", gnss_file.string(), line, c.size()));
    }
    fusion::GnssFix f;
    f.t_s = Stamp(gnss_file, line, c[0]);
    if (!gnss.empty() && f.t_s <= gnss.back().t_s) {
      ++report.non_monotonic_dropped;
      return;
    }
    f.lat_deg = Number(gnss_file, line, c[1], "lat_deg");
    f.lon_deg = Number(gnss_file, line, c[2], "lon_deg");
    f.alt_m = Number(gnss_file, line, c[3], "alt_m");
    const double status = Number(gnss_file, line, c[4], "status");
    if (!(status == 0.0 || status == 1.0 || status == 2.0 || status == 3.0)) {
      throw DatasetError(
          fmt::format("{}:{}: status must be 0..3 (none, single, float, fixed), got {}",
                      gnss_file.string(), line, c[4]));
    }
    f.status = static_cast<fusion::GnssStatus>(static_cast<int>(status));
    // Checked as a double first: casting 1e30 to int is undefined.
    const double sats = Number(gnss_file, line, c[5], "num_sats");
    if (!(sats >= 0.0 && sats <= kMaxSatellites && sats == std::floor(sats))) {
      throw DatasetError(fmt::format("{}:{}: num_sats: expected an integer in [0, {}], got '{}'",
                                     gnss_file.string(), line, kMaxSatellites, c[5]));
    }
    f.num_sats = static_cast<int>(sats);
    for (int i = 0; i < 9; ++i)
      f.position_cov_enu_m2(i / 3, i % 3) = Number(gnss_file, line, c[6 + i], "cov");
    const std::string impossible = ImpossibleGnss(f);
    if (!impossible.empty()) {
      throw DatasetError(fmt::format("{}:{}: {}", gnss_file.string(), line, impossible));
    }
    gnss.push_back(f);
  });
  if (!imu.empty()) report.imu_topic = "imu.csv";
  if (!gnss.empty()) report.gnss_topic = "gnss.csv";

  // Ground truth: ground_truth.tum, else poses.txt (world = the body frame at the first scan).
  if (truth != nullptr) {
    const fs::path tum = root / "ground_truth.tum";
    const fs::path poses = root / "poses.txt";
    if (fs::exists(tum)) {
      report.truth_topic = "ground_truth.tum";
      ForEachRow(tum, ' ', [&](int line, const std::vector<std::string>& c) {
        if (c.size() != 8)
          throw DatasetError(fmt::format("{}:{}: expected 8 columns (TUM)", tum.string(), line));
        const double t_s = Stamp(tum, line, c[0]);
        double v[7];
        for (int k = 0; k < 7; ++k) v[k] = Number(tum, line, c[1 + k], "tum");
        const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
        if (!(q.norm() > 0.0)) {
          throw DatasetError(fmt::format("{}:{}: quaternion must be non-zero", tum.string(), line));
        }
        truth->Push(t_s, Eigen::Vector3d(v[0], v[1], v[2]), q);
      });
    } else if (fs::exists(poses)) {
      report.truth_topic = "poses.txt";
      const Eigen::Isometry3d& T_body_lidar = metadata->extrinsics.T_body_lidar;
      std::size_t i = 0;
      ForEachRow(poses, ' ', [&](int line, const std::vector<std::string>& c) {
        if (c.size() != 12)
          throw DatasetError(
              fmt::format("{}:{}: expected 12 numbers (KITTI 3x4)", poses.string(), line));
        if (i >= stamps.size()) return;
        Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
        for (int k = 0; k < 12; ++k) P.matrix()(k / 4, k % 4) = Number(poses, line, c[k], "pose");
        const Eigen::Isometry3d T_world_body = T_body_lidar * P * T_body_lidar.inverse();
        truth->Push(stamps[i++], T_world_body.translation(),
                    Eigen::Quaterniond(T_world_body.linear()));
      });
    }
    report.num_truth = truth->size();
  }

  // feed_order.csv: the IMU/GNSS counts published before each scan.
  std::vector<std::pair<std::size_t, std::size_t>> order;
  const fs::path order_file = root / "feed_order.csv";
  ForEachRow(order_file, ',', [&](int line, const std::vector<std::string>& c) {
    if (c.size() != 3) {
      throw DatasetError(fmt::format("{}:{}: expected 3 columns (scan,imu_before,gnss_before)",
                                     order_file.string(), line));
    }
    order.emplace_back(Count(order_file, line, c[1], "imu_before"),
                       Count(order_file, line, c[2], "gnss_before"));
  });
  const bool by_order =
      !order.empty() && order.size() == stamps.size() && report.non_monotonic_dropped == 0;
  if (!order.empty() && !by_order) {
    report.warnings.push_back(
        fmt::format("{} does not match times.txt/imu.csv/gnss.csv: merging by publish time",
                    order_file.string()));
  }

  // Merge by feed order, else by publish time; ties IMU < GNSS < scan.
  std::size_t next_imu = 0, next_gnss = 0, next_scan = 0;
  std::optional<fusion::PointCloud> scan;
  std::size_t scan_index = 0;
  bool scan_has_time = false;
  double scan_arrival = 0.0;
  double last_scan = -std::numeric_limits<double>::infinity();
  const auto load_next_scan = [&] {
    scan.reset();
    while (next_scan < stamps.size() && !scan) {
      const std::size_t index = next_scan++;
      if (options.on_scan) options.on_scan(index + 1, stamps.size());
      if (stamps[index] <= last_scan) {
        ++report.non_monotonic_dropped;
        continue;
      }
      last_scan = stamps[index];
      fusion::PointCloud c = LoadScan(root, index, stamps[index], &scan_has_time);
      if (!SanitizeCloud(&c, scan_has_time, period_s, &report)) continue;
      float last_offset = 0.0f;
      for (float t : c.time_offset_s) last_offset = std::max(last_offset, t);
      scan_arrival = c.t_start_s + static_cast<double>(last_offset);
      scan_index = index;
      scan = std::move(c);
    }
  };
  load_next_scan();
  const double kInf = std::numeric_limits<double>::infinity();
  while (next_imu < imu.size() || next_gnss < gnss.size() || scan) {
    bool imu_first = false, gnss_first = false;
    if (by_order && scan) {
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
      const double t_scan = scan ? scan_arrival : kInf;
      imu_first = t_imu <= t_gnss && t_imu <= t_scan && next_imu < imu.size();
      gnss_first = !imu_first && t_gnss <= t_scan && next_gnss < gnss.size();
    }
    if (imu_first) {
      sink(imu[next_imu++]);
      ++report.num_imu;
    } else if (gnss_first) {
      sink(gnss[next_gnss++]);
      ++report.num_gnss;
    } else {
      sink(*scan);
      ++report.num_scans;
      load_next_scan();
    }
  }
  report.point_time_convention = "velodyne_times/ float32 seconds relative to the scan stamp";
  if (report.scans_without_point_time > 0)
    report.point_time_convention += " (some scans from azimuth)";
  if (report.num_scans == 0) throw DatasetError(fmt::format("{}: no usable scans", path));
  SummarizeWarnings(&report);
  return report;
}

}  // namespace harness::internal
