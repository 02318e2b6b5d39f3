// The heading of the gyro alone, the reference of the GNSS filter's heading update
// (fusion/gnss_filter.h, UpdateHeading; beyond the paper).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>

namespace fusion {

// The body attitude integrated from the static calibration's (gravity-levelled, yaw 0: the
// odometry frame W at the start) with the calibration's gyro bias and nothing else, so that its
// error is the gyro's own (angle random walk, residual bias, scale error) and not the
// registration's. Its heading is kept unwrapped, with a short history for the sweep ends that
// lie between samples.
class GyroHeading {
 public:
  // The calibration's end: attitude q_world_body, heading 0 at t_s.
  void Start(double t_s, const Eigen::Quaterniond& q_world_body);
  bool started() const { return started_; }
  // A body rate sample (bias removed, rad/s) at t_s; the interval since the previous one turns
  // by their mean rate.
  void Add(double t_s, const Eigen::Vector3d& omega_body_radps);
  // The unwrapped heading (rad) at t_s: interpolated in the history, carried on by the last
  // rate past its end (a sweep end between two samples).
  double YawAt(double t_s) const;
  // The heading rate of the last sample (rad/s, about W's vertical).
  double yaw_rate_radps() const { return yaw_rate_; }

 private:
  bool started_ = false;
  double t_s_ = 0.0;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  double heading_ = 0.0;  // of q_, wrapped
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;                     // unwrapped
  double yaw_rate_ = 0.0;                // of the last sample, about W's z
  std::deque<Eigen::Vector2d> history_;  // (t, unwrapped yaw) over the last second
};

}  // namespace fusion
