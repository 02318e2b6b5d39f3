// The fusion core's messages as ROS message structs, for the ROS1 bag and ROS 2 MCAP writers.
#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/PointField.h>

#include <cmath>
#include <cstring>

#include "datasets/dataset_ros_write.h"

namespace datasets::internal {
namespace {

ros::Time ToRosTime(double t_s) { return RosTimeFromNs(StampToNs(t_s)); }

std::uint8_t NavSatStatus(fusion::GnssStatus status) {
  switch (status) {
    case fusion::GnssStatus::kNone:
      return static_cast<std::uint8_t>(-1);
    case fusion::GnssStatus::kSingle:
      return sensor_msgs::NavSatStatus::STATUS_FIX;
    case fusion::GnssStatus::kFloat:
      return sensor_msgs::NavSatStatus::STATUS_SBAS_FIX;
    case fusion::GnssStatus::kFixed:
      return sensor_msgs::NavSatStatus::STATUS_GBAS_FIX;
  }
  return static_cast<std::uint8_t>(-1);
}

void AddField(sensor_msgs::PointCloud2* msg,
              const char* name,
              std::uint32_t offset,
              std::uint8_t datatype) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  msg->fields.push_back(f);
}

template <class T>
void Put(std::uint8_t* p, std::uint32_t offset, T value) {
  std::memcpy(p + offset, &value, sizeof(T));
}

// PointCloud -> PointCloud2 in one of the driver layouts of dataset.h.
void FillCloud(const fusion::PointCloud& cloud, CloudLayout layout, sensor_msgs::PointCloud2* msg) {
  using sensor_msgs::PointField;
  AddField(msg, "x", 0, PointField::FLOAT32);
  AddField(msg, "y", 4, PointField::FLOAT32);
  AddField(msg, "z", 8, PointField::FLOAT32);
  AddField(msg, "intensity", 12, PointField::FLOAT32);
  switch (layout) {
    case CloudLayout::kVelodyne:
      AddField(msg, "ring", 16, PointField::UINT16);
      AddField(msg, "time", 20, PointField::FLOAT32);
      msg->point_step = 24;
      break;
    case CloudLayout::kRobosense:
      AddField(msg, "ring", 16, PointField::UINT16);
      AddField(msg, "timestamp", 24, PointField::FLOAT64);
      msg->point_step = 32;
      break;
    case CloudLayout::kOuster:
      AddField(msg, "t", 16, PointField::UINT32);
      AddField(msg, "ring", 20, PointField::UINT16);
      msg->point_step = 24;
      break;
    case CloudLayout::kXyzi:
      msg->point_step = 16;
      break;
  }
  const std::size_t n = cloud.size();
  msg->height = 1;
  msg->width = static_cast<std::uint32_t>(n);
  msg->is_bigendian = false;
  msg->is_dense = true;
  msg->row_step = msg->point_step * msg->width;
  msg->data.assign(static_cast<std::size_t>(msg->row_step), 0);
  const double stamp_s = msg->header.stamp.toSec();
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = msg->data.data() + i * msg->point_step;
    Put(p, 0, cloud.points_lidar[i].x());
    Put(p, 4, cloud.points_lidar[i].y());
    Put(p, 8, cloud.points_lidar[i].z());
    Put(p, 12, cloud.intensity.size() == n ? cloud.intensity[i] : 0.0f);
    const std::uint16_t ring = cloud.ring.size() == n ? cloud.ring[i] : 0;
    const float t = cloud.time_offset_s.size() == n ? cloud.time_offset_s[i] : 0.0f;
    switch (layout) {
      case CloudLayout::kVelodyne:
        Put(p, 16, ring);
        Put(p, 20, t);
        break;
      case CloudLayout::kRobosense:
        Put(p, 16, ring);
        Put(p, 24, stamp_s + static_cast<double>(t));
        break;
      case CloudLayout::kOuster:
        Put(p, 16, static_cast<std::uint32_t>(std::llround(static_cast<double>(t) * 1e9)));
        Put(p, 20, ring);
        break;
      case CloudLayout::kXyzi:
        break;
    }
  }
}

geometry_msgs::Transform ToTransform(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform out;
  out.translation.x = T.translation().x();
  out.translation.y = T.translation().y();
  out.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  out.rotation.x = q.x();
  out.rotation.y = q.y();
  out.rotation.z = q.z();
  out.rotation.w = q.w();
  return out;
}

}  // namespace

ros::Time RosTimeFromNs(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(0, ns)));
  return t;
}

sensor_msgs::Imu ImuToRos(const fusion::ImuSample& imu, const DatasetMetadata& metadata) {
  sensor_msgs::Imu msg;
  msg.header.stamp = ToRosTime(imu.t_s);
  msg.header.frame_id = metadata.frames.imu;
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;  // no orientation estimate
  msg.angular_velocity.x = imu.gyro_radps.x();
  msg.angular_velocity.y = imu.gyro_radps.y();
  msg.angular_velocity.z = imu.gyro_radps.z();
  msg.linear_acceleration.x = imu.accel_mps2.x();
  msg.linear_acceleration.y = imu.accel_mps2.y();
  msg.linear_acceleration.z = imu.accel_mps2.z();
  return msg;
}

sensor_msgs::NavSatFix FixToRos(const fusion::GnssFix& gnss, const DatasetMetadata& metadata) {
  sensor_msgs::NavSatFix msg;
  msg.header.seq = static_cast<std::uint32_t>(std::max(0, gnss.num_sats));
  msg.header.stamp = ToRosTime(gnss.t_s);
  msg.header.frame_id = metadata.frames.gnss;
  msg.status.status = static_cast<std::int8_t>(NavSatStatus(gnss.status));
  msg.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  msg.latitude = gnss.lat_deg;
  msg.longitude = gnss.lon_deg;
  msg.altitude = gnss.alt_m;
  for (int i = 0; i < 9; ++i) msg.position_covariance[i] = gnss.position_cov_enu_m2(i / 3, i % 3);
  msg.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return msg;
}

sensor_msgs::PointCloud2 CloudToRos(const fusion::PointCloud& cloud,
                                    const DatasetMetadata& metadata) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ToRosTime(cloud.t_start_s);
  msg.header.frame_id = metadata.frames.lidar;
  FillCloud(cloud, metadata.cloud_layout, &msg);
  return msg;
}

nav_msgs::Odometry TruthToRos(const fusion::StampedPose& pose, const DatasetMetadata& metadata) {
  nav_msgs::Odometry msg;
  msg.header.stamp = ToRosTime(pose.t_s);
  msg.header.frame_id = metadata.frames.world;
  msg.child_frame_id = metadata.frames.body;
  const Eigen::Quaterniond q(pose.T_world_body.linear());
  msg.pose.pose.position.x = pose.T_world_body.translation().x();
  msg.pose.pose.position.y = pose.T_world_body.translation().y();
  msg.pose.pose.position.z = pose.T_world_body.translation().z();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  msg.pose.pose.orientation.w = q.w();
  return msg;
}

tf2_msgs::TFMessage ExtrinsicsToTf(const DatasetMetadata& metadata, const ros::Time& stamp) {
  tf2_msgs::TFMessage tf;
  const auto add = [&](const std::string& child, const Eigen::Isometry3d& T_body_child) {
    geometry_msgs::TransformStamped ts;
    ts.header.stamp = stamp;
    ts.header.frame_id = metadata.frames.body;
    ts.child_frame_id = child;
    ts.transform = ToTransform(T_body_child);
    tf.transforms.push_back(ts);
  };
  add(metadata.frames.lidar, metadata.extrinsics.T_body_lidar);
  add(metadata.frames.imu, metadata.extrinsics.T_body_imu);
  add(metadata.frames.gnss, metadata.extrinsics.T_body_antenna);
  return tf;
}

std_msgs::Float64MultiArray ExactStampsToRos(const std::string& topic,
                                             const std::vector<double>& stamps) {
  std_msgs::Float64MultiArray msg;
  std_msgs::MultiArrayDimension dim;
  dim.label = topic;
  dim.size = static_cast<std::uint32_t>(stamps.size());
  dim.stride = dim.size;
  msg.layout.dim.push_back(dim);
  msg.data = stamps;
  return msg;
}

}  // namespace datasets::internal
