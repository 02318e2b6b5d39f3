// The ros2msg schemas of the MCAP datasets' messages (the ROS 2 Humble definitions, without
// comments), written with each type they use, as rosbag2 writes them.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "datasets/dataset_mcap_cdr.h"

namespace datasets::internal::mcap {
namespace {

struct Definition {
  const char* text;
  std::vector<const char*> uses;  // types named in the text, "pkg/Type"
};

const std::map<std::string, Definition>& Definitions() {
  static const std::map<std::string, Definition> kDefinitions = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseWithCovariance",
       {"geometry_msgs/Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/Pose"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
        {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/TwistWithCovariance",
       {"geometry_msgs/Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/Twist"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n",
        {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"sensor_msgs/PointField",
       {"uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\nuint8 INT32 = 5\n"
        "uint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
        "string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
        {}}},
      {"sensor_msgs/PointCloud2",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\n"
        "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        {"std_msgs/Header", "sensor_msgs/PointField"}}},
      {"sensor_msgs/Imu",
       {"std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n"
        "float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n"
        "float64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\n"
        "float64[9] linear_acceleration_covariance\n",
        {"std_msgs/Header", "geometry_msgs/Quaternion", "geometry_msgs/Vector3"}}},
      {"sensor_msgs/NavSatStatus",
       {"int8 STATUS_NO_FIX = -1\nint8 STATUS_FIX = 0\nint8 STATUS_SBAS_FIX = 1\n"
        "int8 STATUS_GBAS_FIX = 2\nint8 status\nuint16 SERVICE_GPS = 1\n"
        "uint16 SERVICE_GLONASS = 2\nuint16 SERVICE_COMPASS = 4\nuint16 SERVICE_GALILEO = 8\n"
        "uint16 service\n",
        {}}},
      {"sensor_msgs/NavSatFix",
       {"uint8 COVARIANCE_TYPE_UNKNOWN = 0\nuint8 COVARIANCE_TYPE_APPROXIMATED = 1\n"
        "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN = 2\nuint8 COVARIANCE_TYPE_KNOWN = 3\n"
        "std_msgs/Header header\nsensor_msgs/NavSatStatus status\nfloat64 latitude\n"
        "float64 longitude\nfloat64 altitude\nfloat64[9] position_covariance\n"
        "uint8 position_covariance_type\n",
        {"std_msgs/Header", "sensor_msgs/NavSatStatus"}}},
      {"nav_msgs/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/Header", "geometry_msgs/PoseWithCovariance",
         "geometry_msgs/TwistWithCovariance"}}},
      {"tf2_msgs/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"std_msgs/String", {"string data\n", {}}},
      {"std_msgs/MultiArrayDimension", {"string label\nuint32 size\nuint32 stride\n", {}}},
      {"std_msgs/MultiArrayLayout",
       {"std_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n",
        {"std_msgs/MultiArrayDimension"}}},
      {"std_msgs/Float64MultiArray",
       {"std_msgs/MultiArrayLayout layout\nfloat64[] data\n", {"std_msgs/MultiArrayLayout"}}},
  };
  return kDefinitions;
}

// The types `type` uses, depth first, each once.
void CollectUses(const std::string& type,
                 std::set<std::string>* seen,
                 std::vector<std::string>* order) {
  const auto it = Definitions().find(type);
  if (it == Definitions().end()) return;
  for (const char* used : it->second.uses) {
    if (!seen->insert(used).second) continue;
    order->push_back(used);
    CollectUses(used, seen, order);
  }
}

}  // namespace

std::string Ros2TypeName(const std::string& type) {
  const std::string ros1 = RosTypeName(type);
  const std::size_t slash = ros1.find('/');
  if (slash == std::string::npos) return ros1;
  return ros1.substr(0, slash) + "/msg" + ros1.substr(slash);
}

std::string RosTypeName(const std::string& ros2_type) {
  const std::size_t at = ros2_type.find("/msg/");
  if (at == std::string::npos) return ros2_type;
  return ros2_type.substr(0, at) + ros2_type.substr(at + 4);
}

std::string Ros2MsgSchema(const std::string& type) {
  const auto it = Definitions().find(RosTypeName(type));
  if (it == Definitions().end()) return "";
  std::string text = it->second.text;
  std::set<std::string> seen;
  std::vector<std::string> uses;
  CollectUses(it->first, &seen, &uses);
  for (const std::string& used : uses) {
    text += std::string(80, '=') + "\nMSG: " + used + "\n" + Definitions().at(used).text;
  }
  return text;
}

}  // namespace datasets::internal::mcap
