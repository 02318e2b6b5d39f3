// Decoding of the ROS sensor messages shared by the ROS1 bag and ROS 2 MCAP readers: topic choice
// by type, /tf_static extrinsics, PointCloud2 point layouts, exact stamps, and the conversion of
// each message into the fusion core's types with the repairs of datasets/dataset.h (counted in the
// ReadReport). Messages are the ROS message structs (the MCAP reader decodes CDR into them).
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "reports/tum_io.h"

namespace datasets::internal {

// ROS message type names as the readers compare them (ROS 2's "pkg/msg/Type" is read as
// "pkg/Type").
inline constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
inline constexpr const char* kImuType = "sensor_msgs/Imu";
inline constexpr const char* kFixType = "sensor_msgs/NavSatFix";
inline constexpr const char* kOdomType = "nav_msgs/Odometry";
inline constexpr const char* kPoseType = "geometry_msgs/PoseStamped";
inline constexpr const char* kTfType = "tf2_msgs/TFMessage";
inline constexpr const char* kStringType = "std_msgs/String";
inline constexpr const char* kFloat64ArrayType = "std_msgs/Float64MultiArray";

double FromRosTime(const ros::Time& t);

// The exact stamps of one stream (kExactStampsTopic), matched to its messages by index.
struct ExactStamps {
  std::vector<double> stamps;
  std::size_t next = 0;
  std::size_t used = 0;

  // The exact stamp of the stream's next message if it rounds to `stamp`, else FromRosTime.
  double Take(const ros::Time& stamp);
};

struct TopicInfo {
  std::string datatype;
  std::size_t count = 0;
};

// Chooses the LiDAR, IMU, GNSS and truth topics by type (datasets/dataset.h, ReadOptions) into
// `report` and `metadata->topics`; throws glio::InputError when there is no LiDAR topic.
void ChooseTopics(const std::map<std::string, TopicInfo>& topics,
                  const ReadOptions& options,
                  const std::string& path,
                  DatasetMetadata* metadata,
                  ReadReport* report);

// Extrinsics from /tf_static: each sensor frame relative to the body frame (or, when the tree
// has no body frame, to the IMU frame). False when the transforms do not give them.
bool ExtrinsicsFromTf(const std::vector<geometry_msgs::TransformStamped>& transforms,
                      DatasetMetadata* m);

// Counters of the message stream: the last stamp per stream, the message number.
struct StreamState {
  double last_imu = -1e300, last_gnss = -1e300, last_scan = -1e300;
  std::size_t index = 0;  // sensor messages seen, for error messages
  std::size_t scans_total = 0;
};

// Each converts one message and applies the repairs; false when the message is dropped.
bool ImuFromRos(const sensor_msgs::Imu& msg,
                ExactStamps* exact,
                StreamState* state,
                ReadReport* report,
                fusion::ImuSample* out);
bool FixFromRos(const sensor_msgs::NavSatFix& msg,
                ExactStamps* exact,
                StreamState* state,
                const std::string& where,
                ReadReport* report,
                fusion::GnssFix* out);
bool CloudFromRos(const sensor_msgs::PointCloud2& msg,
                  ExactStamps* exact,
                  StreamState* state,
                  const std::string& where,
                  double period_s,
                  const ReadOptions& options,
                  ReadReport* report,
                  fusion::PointCloud* out);
// Appends a finite truth pose (the stored quaternion, normalised by Trajectory::Push).
void TruthFromRos(const geometry_msgs::Pose& pose, double t_s, reports::Trajectory* truth);

}  // namespace datasets::internal
