// Ground points of one scan and their surface normals, for the ground residuals of the
// registration (beyond the paper; fusion/registration.h explains why point-to-point ICP needs
// them). The scan is classified in W, after the prior placed it, with W's z axis as up
// (gravity-aligned in glio/lio, the first body frame's z in lo):
//  - a point is ground if it lies within `band_m` above the lowest point of its `cell_m` x `cell_m`
//    column, that lowest point is at least `min_depth_m` below the LiDAR along the body's up axis
//    (the robot stands on the ground and tilts with it; canopy columns with no ground return do
//    not count), and one of the 8 neighbouring columns has its lowest point within `step_m` of it
//    (ground continues, even as a single ring; the foot of a lone trunk does not);
//  - its normal is the least-squares plane of its `normal_cell_m` cell when the cell's ground
//    points (20 at least) spread over an area: fitted first to the points within 5 cm of their
//    column's lowest point, then to the ground points within 5 cm of that plane. Otherwise it is
//    the plane of all ground points of the scan (single LiDAR rings far away are lines, which do
//    not fix a plane). Planes steeper than `max_tilt_deg` are not ground.
// Everything is in flat arrays around the LiDAR reused across scans (no allocation per point).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace fusion {

struct GroundConfig {
  double cell_m = 1.0;         // column size for the lowest point
  double band_m = 0.15;        // ground: within this height above the column's lowest point
  double min_depth_m = 0.3;    // the column's lowest point is this far below the LiDAR at least
  double step_m = 0.25;        // neighbouring ground columns' lowest points differ by less
  double normal_cell_m = 4.0;  // cell of the local plane fit
  double max_tilt_deg = 30.0;  // steeper planes are not ground
};

class GroundClassifier {
 public:
  explicit GroundClassifier(const GroundConfig& config = {});

  // Classifies one scan: `points_world` seen from `lidar_world`, within `max_range_m`, with the
  // body's z axis `body_up_world` (unit, in W).
  void Estimate(const std::vector<Eigen::Vector3f>& points_world,
                const Eigen::Vector3f& lidar_world,
                const Eigen::Vector3f& body_up_world,
                float max_range_m);

  // Unit normal (pointing up) of a point of the classified scan if it is ground, else zero.
  // Points outside the classified area are not ground.
  Eigen::Vector3f NormalAt(const Eigen::Vector3f& p_world) const;
  // NormalAt of point i of the last Estimate's `points_world` (= p_world), from the
  // classification Estimate already made instead of classifying the point again.
  Eigen::Vector3f NormalOf(std::size_t i, const Eigen::Vector3f& p_world) const {
    if (is_ground_[i] == 0) return Eigen::Vector3f::Zero();
    return normals_[static_cast<std::size_t>(CoarseIndex(p_world))];
  }

  std::size_t NumGroundPoints() const { return num_ground_; }
  // Normal of the whole scan's ground plane: up if its ground points fix none, zero if steeper
  // than `max_tilt_deg`.
  const Eigen::Vector3f& ScanNormal() const { return scan_normal_; }

 private:
  // Plane sums of the points of one cell, relative to the LiDAR position.
  struct PlaneSums {
    double n = 0.0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
    void Add(const Eigen::Vector3d& d) {
      n += 1.0;
      s += d;
      ss.noalias() += d * d.transpose();
    }
  };
  // Fitted normal, or zero if the points do not spread over an area.
  Eigen::Vector3f FitNormal(const PlaneSums& sums) const;
  int FineIndex(const Eigen::Vector3f& p) const;
  int CoarseIndex(const Eigen::Vector3f& p) const;
  bool IsGround(const Eigen::Vector3f& p, int fine) const;

  GroundConfig config_;
  float min_cos_tilt_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f up_ = Eigen::Vector3f::UnitZ();
  int fine_side_ = 0, coarse_side_ = 0;
  float inv_fine_ = 1.0f, inv_coarse_ = 1.0f, half_extent_ = 0.0f;
  std::vector<float> lowest_;             // per fine cell
  std::vector<std::uint8_t> supported_;   // per fine cell: ground continues into neighbours
  std::vector<PlaneSums> coarse_sums_;    // per coarse cell
  std::vector<Eigen::Vector4f> planes_;   // per coarse cell: first fit (n, -n . centroid), or zero
  std::vector<std::uint8_t> is_ground_;   // per point of the last Estimate
  std::vector<Eigen::Vector3f> normals_;  // per coarse cell (zero: not ground)
  Eigen::Vector3f scan_normal_ = Eigen::Vector3f::UnitZ();
  std::size_t num_ground_ = 0;
};

}  // namespace fusion
