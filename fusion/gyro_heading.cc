// The gyro-only heading (fusion/gyro_heading.h).
#include "fusion/gyro_heading.h"

#include <algorithm>
#include <cmath>

#include "common/heading.h"
#include "common/units.h"

namespace fusion {
namespace {

// History long enough for a sweep processed after the IMU has run on by a sweep and more.
constexpr double kGyroHistoryS = 1.0;

}  // namespace

void GyroHeading::Start(double t_s, const Eigen::Quaterniond& q_world_body) {
  started_ = true;
  t_s_ = t_s;
  q_ = q_world_body.normalized();
  heading_ = glio::HeadingRad(q_.toRotationMatrix());
  omega_.setZero();
  yaw_ = 0.0;
  yaw_rate_ = 0.0;
  history_.clear();
  history_.emplace_back(t_s, 0.0);
}

void GyroHeading::Add(double t_s, const Eigen::Vector3d& omega_body_radps) {
  if (!started_ || !(t_s > t_s_) || !omega_body_radps.allFinite()) return;
  const double dt = t_s - t_s_;
  // The mean of the interval's end rates (trapezoidal): holding the previous one would lag the
  // heading by rate x dt / 2 in a turn (0.05 deg at 20 deg/s and 200 Hz).
  const Eigen::Vector3d dtheta = 0.5 * (omega_ + omega_body_radps) * dt;
  const double angle = dtheta.norm();
  if (angle > 0.0)
    q_ = (q_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle))).normalized();
  const double heading = glio::HeadingRad(q_.toRotationMatrix());
  yaw_ += std::remainder(heading - heading_, 2.0 * glio::units::kPi);
  heading_ = heading;
  t_s_ = t_s;
  omega_ = omega_body_radps;
  yaw_rate_ = (q_ * omega_).z();
  history_.emplace_back(t_s, yaw_);
  while (history_.size() > 2 && history_.front().x() < t_s - kGyroHistoryS) history_.pop_front();
}

double GyroHeading::YawAt(double t_s) const {
  if (history_.empty()) return 0.0;
  if (t_s >= t_s_) return yaw_ + yaw_rate_ * (t_s - t_s_);
  if (t_s <= history_.front().x()) return history_.front().y();
  // The first sample after t_s, and the one before it.
  const auto b = std::upper_bound(history_.begin(), history_.end(), t_s,
                                  [](double t, const Eigen::Vector2d& h) { return t < h.x(); });
  const Eigen::Vector2d& a = *(b - 1);
  const double w = (b->x() > a.x()) ? (t_s - a.x()) / (b->x() - a.x()) : 1.0;
  return a.y() + w * (b->y() - a.y());
}

}  // namespace fusion
