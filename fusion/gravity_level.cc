// The accelerometer's tilt of the odometry frame over a window (fusion/gravity_level.h).
#include "fusion/gravity_level.h"

#include <cmath>

#include "common/units.h"

namespace fusion {

void LevelWindow::Start(double t_s, const Eigen::Vector3d& p_odom_m, double heading_rad) {
  started_ = true;
  heading0_rad_ = heading_rad;
  have_middle_ = false;
  t0_s_ = t_s;
  p0_ = p_odom_m;
  sum_ = Integrals{};
}

void LevelWindow::Add(double t_s,
                      double dt_s,
                      const Eigen::Matrix3d& R_odom_body,
                      const Eigen::Vector3d& f_body_mps2) {
  if (!started_ || !(dt_s > 0.0) || !f_body_mps2.allFinite() || !R_odom_body.allFinite()) return;
  const double tau = t_s - 0.5 * dt_s - t0_s_;  // the interval's midpoint, from t0
  const Eigen::Vector3d f = R_odom_body * f_body_mps2;
  sum_.f += dt_s * f;
  sum_.tf += dt_s * tau * f;
  sum_.R += dt_s * R_odom_body;
  sum_.tR += dt_s * tau * R_odom_body;
}

bool LevelWindow::Finish(double t_s,
                         const Eigen::Vector3d& p_odom_m,
                         double heading_rad,
                         const LevelWindowConfig& config,
                         LevelSample* sample) {
  const double turn = std::remainder(heading_rad - heading0_rad_, 2.0 * glio::units::kPi);
  if (!started_ || !p_odom_m.allFinite() || !(std::abs(turn) <= config.max_turn_rad)) {
    Start(t_s, p_odom_m, heading_rad);
    return false;
  }
  const double window_s = config.window_s;
  const double T = t_s - t0_s_;
  if (!have_middle_) {
    if (T >= 0.5 * window_s) {
      have_middle_ = true;
      tm_s_ = t_s;
      pm_ = p_odom_m;
      at_middle_ = sum_;
    }
    return false;
  }
  if (T < window_s) return false;
  const double h1 = tm_s_ - t0_s_;
  const double h2 = t_s - tm_s_;
  if (!(h1 > 0.0) || !(h2 > 0.0)) {
    Start(t_s, p_odom_m, heading_rad);
    return false;
  }
  // int K x dt over the tent: the rise (tau / h1) to tm, the fall ((T - tau) / h2) after.
  const Eigen::Vector3d Kf =
      at_middle_.tf / h1 + (T * (sum_.f - at_middle_.f) - (sum_.tf - at_middle_.tf)) / h2;
  const Eigen::Matrix3d KR =
      at_middle_.tR / h1 + (T * (sum_.R - at_middle_.R) - (sum_.tR - at_middle_.tR)) / h2;
  const Eigen::Vector3d second_difference = (p_odom_m - pm_) / h2 - (pm_ - p0_) / h1;
  const double half = 0.5 * T;  // int K dt
  const Eigen::Vector3d residual = (Kf - second_difference) / half;
  const double g = config.gravity_mps2;
  sample->z = Eigen::Vector2d(residual.x(), residual.y()) / g;
  const double n = config.accel_noise_density_mps2_rthz;
  const double n2 = n * n * T / 3.0;
  const double p2 = config.position_sigma_m * config.position_sigma_m *
                    (1.0 / (h1 * h1) + std::pow(1.0 / h1 + 1.0 / h2, 2) + 1.0 / (h2 * h2));
  sample->r = (n2 + p2) / std::pow(g * half, 2);
  sample->R_mean = KR / half;
  sample->duration_s = T;
  Start(t_s, p_odom_m, heading_rad);
  return true;
}

}  // namespace fusion
