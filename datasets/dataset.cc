#include "datasets/dataset.h"

#include <fmt/format.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "datasets/dataset_checks.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_point_time.h"

namespace datasets {

const char* ToString(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::kBag:
      return "bag";
    case DatasetFormat::kKitti:
      return "kitti";
    case DatasetFormat::kMcap:
      return "mcap";
  }
  return "bag";
}

const char* ToString(CloudLayout layout) {
  switch (layout) {
    case CloudLayout::kVelodyne:
      return "velodyne";
    case CloudLayout::kRobosense:
      return "robosense";
    case CloudLayout::kOuster:
      return "ouster";
    case CloudLayout::kXyzi:
      return "xyzi";
  }
  return "velodyne";
}

bool ParseDatasetFormat(const std::string& name, DatasetFormat* format) {
  if (name == "bag")
    *format = DatasetFormat::kBag;
  else if (name == "kitti")
    *format = DatasetFormat::kKitti;
  else if (name == "mcap")
    *format = DatasetFormat::kMcap;
  else
    return false;
  return true;
}

bool ParseCloudLayout(const std::string& name, CloudLayout* layout) {
  if (name == "velodyne")
    *layout = CloudLayout::kVelodyne;
  else if (name == "robosense")
    *layout = CloudLayout::kRobosense;
  else if (name == "ouster")
    *layout = CloudLayout::kOuster;
  else if (name == "xyzi")
    *layout = CloudLayout::kXyzi;
  else
    return false;
  return true;
}

double QuantizeStamp(double t_s) {
  // Same split as ros::Time: whole seconds plus rounded nanoseconds.
  double sec = std::floor(t_s);
  double nsec = std::round((t_s - sec) * 1e9);
  if (nsec >= 1e9) {
    sec += 1.0;
    nsec -= 1e9;
  }
  return sec + nsec * 1e-9;
}

namespace internal {

std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find_first_of("\r\n"));
  // rosbag's "... at /path/file.cpp:123" and roscpp's "[file.cpp:123]" suffixes.
  const std::size_t at = line.rfind(" at /");
  if (at != std::string::npos) line.erase(at);
  while (!line.empty() && (line.back() == ' ' || line.back() == ':')) line.pop_back();
  return line.empty() ? std::string("(no message)") : line;
}

std::int64_t StampToNs(double t_s) {
  const double sec = std::floor(t_s);
  return static_cast<std::int64_t>(sec) * 1000000000LL +
         static_cast<std::int64_t>(std::round((t_s - sec) * 1e9));
}

}  // namespace internal

double MessageStamp(const feed::SensorMessage& message) {
  if (const auto* imu = std::get_if<fusion::ImuSample>(&message)) return imu->t_s;
  if (const auto* gnss = std::get_if<fusion::GnssFix>(&message)) return gnss->t_s;
  return std::get<fusion::PointCloud>(message).t_start_s;
}

double MessageArrival(const feed::SensorMessage& message) {
  const auto* cloud = std::get_if<fusion::PointCloud>(&message);
  if (cloud == nullptr) return MessageStamp(message);
  float last_s = 0.0f;
  for (float t : cloud->time_offset_s) last_s = std::max(last_s, t);
  return cloud->t_start_s + static_cast<double>(last_s);
}

int MessageRank(const feed::SensorMessage& message) { return static_cast<int>(message.index()); }

// ---- DatasetWriter ----

struct DatasetWriter::Impl {
  std::unique_ptr<internal::FormatWriter> backend;
  std::size_t num_messages = 0;
  bool closed = false;
};

DatasetWriter::DatasetWriter(const std::string& path,
                             const DatasetMetadata& metadata,
                             const WriteOptions& options)
    : impl_(std::make_unique<Impl>()) {
  switch (options.format) {
    case DatasetFormat::kBag:
      impl_->backend = internal::OpenBagWriter(path, metadata, options);
      break;
    case DatasetFormat::kMcap:
      impl_->backend = internal::OpenMcapWriter(path, metadata, options);
      break;
    case DatasetFormat::kKitti:
      impl_->backend = internal::OpenKittiWriter(path, metadata);
      break;
  }
}

DatasetWriter::~DatasetWriter() {
  if (impl_ && !impl_->closed) {
    try {
      Close();
    } catch (const glio::InputError&) {
      // A destructor must not throw; callers that care call Close() themselves.
    }
  }
}

namespace {

// A failure while a run writes is an I/O failure mid-run (exit code 1), not bad input.
template <typename Write>
void WriteMidRun(const Write& write) {
  try {
    write();
  } catch (const glio::InputError& e) {
    throw glio::InputError(e.what(), 1);
  }
}

}  // namespace

void DatasetWriter::Write(const feed::SensorMessage& message) {
  WriteMidRun([&] { impl_->backend->Write(message); });
  ++impl_->num_messages;
}

void DatasetWriter::WriteTruth(const fusion::StampedPose& pose) {
  WriteMidRun([&] { impl_->backend->WriteTruth(pose); });
}

void DatasetWriter::Close() {
  if (impl_->closed) return;
  impl_->closed = true;
  WriteMidRun([&] { impl_->backend->Close(); });
}

std::size_t DatasetWriter::num_messages() const { return impl_->num_messages; }

void WriteDataset(const std::string& path, const SensorLog& log, const WriteOptions& options) {
  DatasetWriter writer(path, log.metadata, options);
  for (const auto& pose : log.truth) writer.WriteTruth(pose);
  for (const auto& message : log.messages) writer.Write(message);
  writer.Close();
}

// ---- Reading ----

ReadReport ReadDatasetTrajectory(const std::string& path,
                                 const ReadOptions& options,
                                 const MessageSink& sink,
                                 DatasetMetadata* metadata,
                                 reports::Trajectory* truth) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw glio::InputError(
        fmt::format("{}: no such file or directory (expected a ROS1 bag, a ROS 2 MCAP file or "
                    "a KITTI-style folder)",
                    path));
  }
  DatasetMetadata local_metadata;
  DatasetMetadata* meta = metadata != nullptr ? metadata : &local_metadata;
  if (S_ISDIR(info.st_mode)) return internal::ReadKitti(path, options, sink, meta, truth);
  const bool mcap_name = path.size() >= 5 && path.compare(path.size() - 5, 5, ".mcap") == 0;
  if (mcap_name || internal::HasMcapMagic(path)) {
    return internal::ReadMcap(path, options, sink, meta, truth);
  }
  return internal::ReadBag(path, options, sink, meta, truth);
}

ReadReport ReadDataset(const std::string& path,
                       const ReadOptions& options,
                       const MessageSink& sink,
                       DatasetMetadata* metadata,
                       std::vector<fusion::StampedPose>* truth) {
  reports::Trajectory trajectory;
  ReadReport report = ReadDatasetTrajectory(path, options, sink, metadata,
                                            truth != nullptr ? &trajectory : nullptr);
  if (truth != nullptr) {
    for (std::size_t i = 0; i < trajectory.size(); ++i) {
      truth->push_back({trajectory.t_s[i], trajectory.Pose(i)});
    }
  }
  return report;
}

SensorLog ReadSensorLog(const std::string& path, const ReadOptions& options, ReadReport* report) {
  SensorLog log;
  ReadReport r = ReadDataset(
      path, options, [&log](const feed::SensorMessage& m) { log.messages.push_back(m); },
      &log.metadata, &log.truth);
  if (report != nullptr) *report = std::move(r);
  return log;
}

namespace internal {
namespace {

std::string PoseRow(const Eigen::Isometry3d& T) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      s += fmt::format("{:.17g}{}", T.matrix()(r, c), (r == 2 && c == 3) ? "]" : ", ");
    }
  }
  return s;
}

Eigen::Isometry3d PoseFromNode(const YAML::Node& node,
                               const std::string& where,
                               const std::string& key) {
  if (!node.IsSequence() || node.size() != 12) {
    throw glio::InputError(
        fmt::format("{}: {} must be a list of 12 numbers (3x4 row major)", where, key));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 12; ++i) T.matrix()(i / 4, i % 4) = node[i].as<double>();
  return T;
}

}  // namespace

std::string MetadataToYaml(const DatasetMetadata& m) {
  std::ostringstream out;
  out << "# GLIO-sim dataset metadata; T_a_b maps frame b into frame a (3x4 row major, metres)\n";
  out << fmt::format("lidar_model: \"{}\"\n", m.lidar_model);
  out << fmt::format("lidar_rate_hz: {:.17g}\n", m.lidar_rate_hz);
  out << fmt::format("cloud_layout: {}\n", ToString(m.cloud_layout));
  out << fmt::format("source: \"{}\"\n", m.source);
  out << "frames:\n";
  out << fmt::format(
      "  world: \"{}\"\n  body: \"{}\"\n  lidar: \"{}\"\n  imu: \"{}\"\n"
      "  gnss: \"{}\"\n",
      m.frames.world, m.frames.body, m.frames.lidar, m.frames.imu, m.frames.gnss);
  out << fmt::format("T_body_lidar: {}\n", PoseRow(m.extrinsics.T_body_lidar));
  out << fmt::format("T_body_imu: {}\n", PoseRow(m.extrinsics.T_body_imu));
  out << fmt::format("T_body_antenna: {}\n", PoseRow(m.extrinsics.T_body_antenna));
  if (m.truth_origin) {
    out << fmt::format("truth_origin: [{:.17g}, {:.17g}, {:.17g}]  # lat deg, lon deg, alt m\n",
                       m.truth_origin->lat_deg, m.truth_origin->lon_deg, m.truth_origin->alt_m);
  }
  return out.str();
}

bool MetadataFromYaml(const std::string& text, const std::string& where, DatasetMetadata* m) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw glio::InputError(fmt::format("{}:{}: invalid YAML: {}", where, e.mark.line + 1, e.msg));
  }
  try {
    if (root["lidar_model"]) m->lidar_model = root["lidar_model"].as<std::string>();
    if (root["lidar_rate_hz"]) {
      m->lidar_rate_hz = root["lidar_rate_hz"].as<double>();
      const std::string error = ImpossibleLidarRate(m->lidar_rate_hz);
      if (!error.empty()) {
        throw glio::InputError(
            fmt::format("{}:{}: {}", where, root["lidar_rate_hz"].Mark().line + 1, error));
      }
    }
    if (root["cloud_layout"] &&
        !ParseCloudLayout(root["cloud_layout"].as<std::string>(), &m->cloud_layout)) {
      throw glio::InputError(
          fmt::format("{}: cloud_layout must be velodyne, robosense, ouster or xyzi", where));
    }
    if (root["source"]) m->source = root["source"].as<std::string>();
    if (const YAML::Node o = root["truth_origin"]) {
      const int line = o.Mark().line + 1;
      if (!o.IsSequence() || o.size() != 3) {
        throw glio::InputError(fmt::format(
            "{}:{}: truth_origin must be [lat_deg, lon_deg, alt_m] (WGS84, ellipsoidal height)",
            where, line));
      }
      const fusion::Geodetic g{o[0].as<double>(), o[1].as<double>(), o[2].as<double>()};
      const std::string error = ImpossibleTruthOrigin(g);
      if (!error.empty()) throw glio::InputError(fmt::format("{}:{}: {}", where, line, error));
      m->truth_origin = g;
    }
    if (const YAML::Node f = root["frames"]) {
      if (f["world"]) m->frames.world = f["world"].as<std::string>();
      if (f["body"]) m->frames.body = f["body"].as<std::string>();
      if (f["lidar"]) m->frames.lidar = f["lidar"].as<std::string>();
      if (f["imu"]) m->frames.imu = f["imu"].as<std::string>();
      if (f["gnss"]) m->frames.gnss = f["gnss"].as<std::string>();
    }
    if (!root["T_body_lidar"] || !root["T_body_imu"] || !root["T_body_antenna"]) return false;
    m->extrinsics.T_body_lidar = PoseFromNode(root["T_body_lidar"], where, "T_body_lidar");
    m->extrinsics.T_body_imu = PoseFromNode(root["T_body_imu"], where, "T_body_imu");
    m->extrinsics.T_body_antenna = PoseFromNode(root["T_body_antenna"], where, "T_body_antenna");
  } catch (const YAML::Exception& e) {
    throw glio::InputError(fmt::format("{}:{}: {}", where, e.mark.line + 1, e.msg));
  }
  CheckExtrinsics(m->extrinsics, where);
  return true;
}

void CheckExtrinsics(const fusion::Extrinsics& e, const std::string& where) {
  const std::pair<const char*, const Eigen::Isometry3d*> poses[] = {
      {"T_body_lidar", &e.T_body_lidar},
      {"T_body_imu", &e.T_body_imu},
      {"T_body_antenna", &e.T_body_antenna}};
  for (const auto& [name, T] : poses) {
    const std::string error = ImpossiblePose(*T);
    if (!error.empty()) throw glio::InputError(fmt::format("{}: {}: {}", where, name, error));
  }
}

}  // namespace internal
}  // namespace datasets
