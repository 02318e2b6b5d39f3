// Decoding of the ROS sensor messages shared by the ROS1 bag and ROS 2 MCAP readers.
#include "datasets/dataset_ros_decode.h"

#include <fmt/format.h>
#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "datasets/dataset_checks.h"
#include "datasets/dataset_internal.h"
#include "datasets/dataset_point_time.h"

namespace datasets::internal {

double FromRosTime(const ros::Time& t) {
  return static_cast<double>(t.sec) + static_cast<double>(t.nsec) * 1e-9;
}

double ExactStamps::Take(const ros::Time& stamp) {
  const std::size_t i = next++;
  if (i < stamps.size() && StampToNs(stamps[i]) == static_cast<std::int64_t>(stamp.toNSec())) {
    ++used;
    return stamps[i];
  }
  return FromRosTime(stamp);
}

namespace {

// Chooses the topic of one of `types`: the override, else the only one, else the default name,
// else the most messages. Empty when the bag has none.
std::string ChooseTopic(const std::map<std::string, TopicInfo>& topics,
                        const std::vector<std::string>& types,
                        const std::string& override_topic,
                        const std::string& default_topic,
                        const std::string& path,
                        const char* what) {
  const auto has_type = [&](const TopicInfo& info) {
    return std::find(types.begin(), types.end(), info.datatype) != types.end();
  };
  if (!override_topic.empty()) {
    auto it = topics.find(override_topic);
    if (it == topics.end() || !has_type(it->second)) {
      throw glio::InputError(fmt::format("{}: --{}-topic {}: no such topic of type {}", path, what,
                                         override_topic, types.front()));
    }
    return override_topic;
  }
  std::string best;
  std::size_t best_count = 0, matches = 0;
  for (const auto& [name, info] : topics) {
    if (!has_type(info)) continue;
    ++matches;
    if (name == default_topic) return name;
    if (best.empty() || info.count > best_count) {
      best = name;
      best_count = info.count;
    }
  }
  (void)matches;
  return best;
}

Eigen::Isometry3d FromTransform(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return T;
}

// Pose of `frame` in the root of its static tf tree.
std::optional<Eigen::Isometry3d> RootPose(
    const std::map<std::string, std::pair<std::string, Eigen::Isometry3d>>& parent_of,
    std::string frame,
    std::string* root) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int depth = 0; depth < 32; ++depth) {
    auto it = parent_of.find(frame);
    if (it == parent_of.end()) {
      *root = frame;
      return T;
    }
    T = it->second.second * T;
    frame = it->second.first;
  }
  return std::nullopt;  // a cycle
}

fusion::GnssStatus FromNavSatStatus(std::int8_t status) {
  switch (status) {
    case sensor_msgs::NavSatStatus::STATUS_FIX:
      return fusion::GnssStatus::kSingle;
    case sensor_msgs::NavSatStatus::STATUS_SBAS_FIX:
      return fusion::GnssStatus::kFloat;
    case sensor_msgs::NavSatStatus::STATUS_GBAS_FIX:
      return fusion::GnssStatus::kFixed;
    default:
      return fusion::GnssStatus::kNone;
  }
}

}  // namespace

// Extrinsics from /tf_static: each sensor frame relative to the body frame (or, when the tree
// has no body frame, to the IMU frame).
bool ExtrinsicsFromTf(const std::vector<geometry_msgs::TransformStamped>& transforms,
                      DatasetMetadata* m) {
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parent_of;
  for (const auto& ts : transforms) {
    const auto strip = [](std::string s) { return (!s.empty() && s[0] == '/') ? s.substr(1) : s; };
    parent_of[strip(ts.child_frame_id)] = {strip(ts.header.frame_id), FromTransform(ts.transform)};
  }
  const auto known = [&](const std::string& f) {
    if (parent_of.count(f)) return true;
    for (const auto& [child, parent] : parent_of) {
      if (parent.first == f) return true;
    }
    return false;
  };
  const std::string body = known(m->frames.body) ? m->frames.body : m->frames.imu;
  if (!known(body) || !known(m->frames.lidar)) return false;
  std::string root_body, root;
  const auto T_root_body = RootPose(parent_of, body, &root_body);
  if (!T_root_body) return false;
  const auto relative = [&](const std::string& f, Eigen::Isometry3d* T_body_f) {
    if (!known(f)) return;
    const auto T_root_f = RootPose(parent_of, f, &root);
    if (T_root_f && root == root_body) *T_body_f = T_root_body->inverse() * *T_root_f;
  };
  relative(m->frames.lidar, &m->extrinsics.T_body_lidar);
  relative(m->frames.imu, &m->extrinsics.T_body_imu);
  relative(m->frames.gnss, &m->extrinsics.T_body_antenna);
  return true;
}

void ChooseTopics(const std::map<std::string, TopicInfo>& topics,
                  const ReadOptions& options,
                  const std::string& path,
                  DatasetMetadata* metadata,
                  ReadReport* report) {
  const DatasetTopics defaults = metadata->topics;
  report->lidar_topic =
      ChooseTopic(topics, {kCloudType}, options.lidar_topic, defaults.lidar, path, "lidar");
  if (report->lidar_topic.empty()) {
    std::string found;
    for (const auto& [name, info] : topics) found += fmt::format(" {} ({})", name, info.datatype);
    throw glio::InputError(
        fmt::format("{}: no LiDAR topic (sensor_msgs/PointCloud2) in the {}; topics:{}", path,
                    ToString(report->format), found.empty() ? " none" : found));
  }
  report->imu_topic = ChooseTopic(topics, {kImuType}, options.imu_topic, defaults.imu, path, "imu");
  report->gnss_topic =
      ChooseTopic(topics, {kFixType}, options.gnss_topic, defaults.gnss, path, "gnss");
  report->truth_topic = ChooseTopic(topics, {kOdomType, kPoseType}, options.truth_topic,
                                    defaults.truth, path, "truth");
  metadata->topics.lidar = report->lidar_topic;
  metadata->topics.imu = report->imu_topic;
  metadata->topics.gnss = report->gnss_topic;
  metadata->topics.truth = report->truth_topic;
}

bool ImuFromRos(const sensor_msgs::Imu& msg,
                ExactStamps* exact,
                StreamState* state,
                ReadReport* report,
                fusion::ImuSample* s) {
  s->t_s = exact->Take(msg.header.stamp);
  if (s->t_s <= state->last_imu) {
    ++report->non_monotonic_dropped;
    return false;
  }
  state->last_imu = s->t_s;
  s->accel_mps2 = Eigen::Vector3d(msg.linear_acceleration.x, msg.linear_acceleration.y,
                                  msg.linear_acceleration.z);
  s->gyro_radps =
      Eigen::Vector3d(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  if (!ImpossibleImu(*s).empty()) {
    ++report->impossible_imu_dropped;  // a repair: dropped and counted (dataset_checks.h)
    return false;
  }
  ++report->num_imu;
  return true;
}

bool FixFromRos(const sensor_msgs::NavSatFix& msg,
                ExactStamps* exact,
                StreamState* state,
                const std::string& where,
                ReadReport* report,
                fusion::GnssFix* f) {
  f->t_s = exact->Take(msg.header.stamp);
  if (f->t_s <= state->last_gnss) {
    ++report->non_monotonic_dropped;
    return false;
  }
  state->last_gnss = f->t_s;
  f->lat_deg = msg.latitude;
  f->lon_deg = msg.longitude;
  f->alt_m = msg.altitude;
  f->status = FromNavSatStatus(msg.status.status);
  // header.seq carries the satellites (dataset.h); a bag of another tool counts messages there
  // (unknown satellites: the count is capped, not cast to a negative int).
  f->num_sats = static_cast<int>(
      std::min<std::uint32_t>(msg.header.seq, static_cast<std::uint32_t>(kMaxSatellites)));
  for (int i = 0; i < 9; ++i) f->position_cov_enu_m2(i / 3, i % 3) = msg.position_covariance[i];
  const std::string impossible = ImpossibleGnss(*f);
  if (!impossible.empty()) {
    throw glio::InputError(fmt::format("{} (stamp {:.9f} s): {}", where, f->t_s, impossible));
  }
  ++report->num_gnss;
  return true;
}

void TruthFromRos(const geometry_msgs::Pose& p, double t_s, reports::Trajectory* truth) {
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (!(q.norm() > 0.0) || !std::isfinite(q.norm()) || !std::isfinite(p.position.x) ||
      !std::isfinite(p.position.y) || !std::isfinite(p.position.z)) {
    return;
  }
  // Trajectory::Push normalises: the stored quaternion gives back the recorded one.
  truth->Push(t_s, Eigen::Vector3d(p.position.x, p.position.y, p.position.z), q);
}

}  // namespace datasets::internal
