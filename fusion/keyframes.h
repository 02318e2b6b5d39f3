// Keyframes (Algorithm 1, lines 14-15): the sparse global map M^W of the GLIO core.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace fusion {

struct Keyframe {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> points_world;  // deskewed, registered, voxel-subsampled
  bool in_local_map = true;                   // its points are (still) in the local voxel map
};

class KeyframeMap {
 public:
  // DLIO-style test against the nearest keyframe: a new keyframe when it is farther than
  // `distance_m` (the paper: d_G = 5 m), or within it but rotated by more than `rotation_rad`.
  bool IsKeyframe(const Eigen::Isometry3d& T_world_body,
                  double distance_m,
                  double rotation_rad) const;
  void Add(Keyframe keyframe) {
    point_bytes_ += keyframe.points_world.capacity() * sizeof(Eigen::Vector3f);
    keyframes_.push_back(std::move(keyframe));
  }
  std::vector<Keyframe>& keyframes() { return keyframes_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  std::size_t NumPoints() const;
  // Bytes held by the keyframes and their point arrays (kept as keyframes are added: the core
  // reads it after every scan).
  std::size_t MemoryBytes() const {
    return keyframes_.capacity() * sizeof(Keyframe) + point_bytes_;
  }

 private:
  std::vector<Keyframe> keyframes_;
  std::size_t point_bytes_ = 0;
};

}  // namespace fusion
