// The accelerometer's tilt of the odometry frame over a window (fusion/gravity_level.h).
#include "fusion/gravity_level.h"

#include <cmath>

namespace fusion {

void LevelWindow::Start(double t_s, const Eigen::Vector3d& v_odom_mps) {
  started_ = true;
  t0_s_ = t_s;
  integrated_s_ = 0.0;
  v0_ = v_odom_mps;
  force_sum_.setZero();
  R_sum_.setZero();
}

void LevelWindow::Add(double dt_s, const Eigen::Matrix3d& R_odom_body, const Eigen::Vector3d& f_body_mps2) {
  if (!started_ || !(dt_s > 0.0) || !f_body_mps2.allFinite()) return;
  force_sum_ += dt_s * (R_odom_body * f_body_mps2);
  R_sum_ += dt_s * R_odom_body;
  integrated_s_ += dt_s;
}

bool LevelWindow::Finish(double t_s,
                         const Eigen::Vector3d& v_odom_mps,
                         double window_s,
                         double gravity_mps2,
                         double accel_noise_density_mps2_rthz,
                         double velocity_sigma_mps,
                         LevelSample* sample) {
  if (!started_ || !v_odom_mps.allFinite()) {
    Start(t_s, v_odom_mps);
    return false;
  }
  if (t_s - t0_s_ < window_s || !(integrated_s_ > 0.0)) return false;
  const double T = integrated_s_;
  const Eigen::Vector3d residual = (force_sum_ - (v_odom_mps - v0_)) / T;
  sample->z = Eigen::Vector2d(residual.x(), residual.y()) / gravity_mps2;
  const double n2 = accel_noise_density_mps2_rthz * accel_noise_density_mps2_rthz / T;
  const double v2 = 2.0 * velocity_sigma_mps * velocity_sigma_mps / (T * T);
  sample->r = (n2 + v2) / (gravity_mps2 * gravity_mps2);
  sample->R_mean = R_sum_ / T;
  sample->duration_s = T;
  Start(t_s, v_odom_mps);
  return true;
}

}  // namespace fusion
